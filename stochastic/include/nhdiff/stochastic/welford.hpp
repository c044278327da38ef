#pragma once
// Welford's running mean and co-moment, and Chan's merge: the one
// implementation behind every mergeable statistic of the library —
// stochastic::RunningStats (the ensemble runner), the batch engine's Moments
// and verify::Welford (claims).  State: count n, mean (m values) and the
// co-moment C (m × m, column-major), C_ij = Σ_samples d_i (y_j − mean_j),
// whose value / (n − 1) is the sample covariance.
//
//   add:   n ← n + 1;  d = y − mean;  mean ← mean + d / n;
//          C_ij ← C_ij + d_i (y_j − mean_j)             (new mean)
//   merge: (a ∪ b, b the later samples)  δ = mean_b − mean_a,
//          C ← C_a + C_b + δ_i δ_j (n_a n_b / n);  mean ← mean_a + δ n_b / n
//
// Division by n (not multiplication by 1/n) and the order of the terms are
// part of the contract: results are bitwise reproducible across thread counts
// because every block is accumulated and merged in the same fixed order.
// Non-finite samples propagate (a NaN in y makes mean and C NaN); callers
// that must report them (verify) check before adding.
#include <cstdint>

namespace nhdiff::stochastic::welford {

/// One sample y[0..m).  `d` is scratch of length m (no allocation here).
inline void add(std::int64_t& n, double* mean, double* C, const double* y, int m, double* d) {
  ++n;
  const double nn = static_cast<double>(n);
  for (int i = 0; i < m; ++i) {
    d[i] = y[i] - mean[i];
    mean[i] += d[i] / nn;
  }
  for (int j = 0; j < m; ++j) {
    const double e = y[j] - mean[j];
    for (int i = 0; i < m; ++i) C[i + j * m] += d[i] * e;
  }
}

/// (n, mean, C) ← (n, mean, C) ∪ (nb, mean_b, C_b).  Merging into an empty
/// side copies the other exactly.  `d` is scratch of length m.
inline void merge(std::int64_t& n, double* mean, double* C, std::int64_t nb, const double* mean_b,
                  const double* C_b, int m, double* d) {
  if (nb == 0) return;
  if (n == 0) {
    n = nb;
    for (int i = 0; i < m; ++i) mean[i] = mean_b[i];
    for (int i = 0; i < m * m; ++i) C[i] = C_b[i];
    return;
  }
  const double na = static_cast<double>(n), nbd = static_cast<double>(nb), nt = na + nbd;
  for (int i = 0; i < m; ++i) d[i] = mean_b[i] - mean[i];
  const double w = na * nbd / nt;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) C[i + j * m] += C_b[i + j * m] + d[i] * d[j] * w;
  for (int i = 0; i < m; ++i) mean[i] += d[i] * (nbd / nt);
  n += nb;
}

}  // namespace nhdiff::stochastic::welford
