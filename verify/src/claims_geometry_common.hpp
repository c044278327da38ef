#pragma once
// Helpers shared by the geometry claim checks (claims_geometry*.cpp).
#include <fmt/format.h>

#include <algorithm>
#include <random>

#include "eigen_reduce.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify::geo {

inline constexpr double kEps = 2.220446049250313e-16;
inline constexpr int kMinDim = 2;
inline constexpr int kMaxDim = 6;

/// Dimension of the i-th sample: cycles through 2..6.
inline int sample_dim(int i) { return kMinDim + i % (kMaxDim - kMinDim + 1); }

/// Points per claim: 100 in quick mode (ctest/CI), 2000 in full mode.
inline int n_points(const Context& ctx) { return ctx.quick ? 100 : 2000; }

/// A random base point and velocity of TQ for metric dimension n: q in
/// [−1, 1]^n, v standard normal.
struct TQPoint {
  geometry::RandomMetric g;
  VecX q, v;
};
inline TQPoint sample_tq(int n, std::mt19937_64& rng) {
  TQPoint p;
  p.g = geometry::RandomMetric::sample(n, rng);
  p.q = geometry::random_point(n, rng);
  p.v = geometry::random_vector(n, rng);
  return p;
}

/// Spectral condition number of an SPD matrix.
inline double cond(const MatX& mu) {
  Eigen::SelfAdjointEigenSolver<MatX> es(mu, Eigen::EigenvaluesOnly);
  return max_coeff(es.eigenvalues()) / min_coeff(es.eigenvalues());
}

/// The algebraic tolerances assume κ(μ) ≤ kCondBound (n³κε ≤ 1e-12); each
/// claim reports the largest κ met as a sub-check against this bound.
inline constexpr double kCondBound = 20.0;

/// Max-abs scale of a matrix plus one (so that residuals are relative for
/// large entries and absolute for small ones).
inline double scale_of(const MatX& A) { return 1.0 + max_abs(A); }

}  // namespace nhdiff::verify::geo

namespace nhdiff::verify::geo {

/// One sub-check of a claim: its worst residual and its tolerance.
struct SubCheck {
  std::string name;
  double residual = 0.0;
  double tol = 0.0;
  /// A guard (e.g. "κ(μ) within the bound the tolerance assumes") is listed
  /// but reported only when violated.
  bool guard = false;
};

/// Combine sub-checks: the reported residual/tolerance is that of the
/// sub-check closest to (or furthest beyond) its tolerance; the detail lists
/// them all.
inline Result combine(const std::vector<SubCheck>& subs, const std::string& head,
                      const std::string& tail) {
  std::string d = head + " Sub-checks (residual / tolerance):";
  size_t worst = 0;
  double wr = -1.0;
  for (size_t i = 0; i < subs.size(); ++i) {
    const double ratio = subs[i].residual / subs[i].tol;
    d += fmt::format(" [{}] {:.3g} / {:.3g};", subs[i].name, subs[i].residual, subs[i].tol);
    // Guards compete only when violated (ratio > 1 or NaN).
    const double eff = subs[i].guard && ratio <= 1.0 ? -0.5 : ratio;
    if (!(eff <= wr)) {
      wr = eff;
      worst = i;
    }
  }
  d += fmt::format(" Reported: [{}]. ", subs[worst].name) + tail;
  return identity_result(subs[worst].residual, subs[worst].tol, d);
}

}  // namespace nhdiff::verify::geo
