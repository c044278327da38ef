#pragma once
// Helpers shared by the geometry claim checks (claims_geometry*.cpp).
#include <fmt/format.h>

#include <algorithm>
#include <random>
#include <vector>

#include "eigen_reduce.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/finite_difference.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::verify::geo {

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

/// Max-abs scale of a matrix plus one (so that residuals are relative for
/// large entries and absolute for small ones).
inline double scale_of(const MatX& A) { return 1.0 + max_abs(A); }

/// Christoffel symbols of the second kind contracted with two vectors,
/// Γ̃(v, a)^k = Γ^k_ij v^i a^j, from the Koszul formula
/// Γ^k_ij = ½ μ^{kl}(∂_i μ_jl + ∂_j μ_il − ∂_l μ_ij) with ∂μ by central
/// differences of the metric's values (step h): a route independent of the
/// library's christoffel() (automatic differentiation).  `dmu_change`
/// receives max |∂μ(h) − ∂μ(2h)| / 3, the measured truncation error of the
/// h-differences (central differences: error ≈ c h², so D_h − D_2h ≈ −3c h²).
template <class M>
VecX koszul_fd_contract(const M& g, const VecX& q, const VecX& v, const VecX& a, double h,
                        double& dmu_change) {
  const int n = static_cast<int>(q.size());
  const MetricDerivatives D =
      metric_derivatives_fd([&](const VecX& p) { return MatX(g(p)); }, q, h);
  const std::vector<MatX>& d = D.at_h;
  dmu_change = D.truncation;
  MatX dv = MatX::Zero(n, n), da = MatX::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    dv += v(i) * d[i];
    da += a(i) * d[i];
  }
  VecX c = dv * a + da * v;
  for (int l = 0; l < n; ++l) c(l) -= v.dot(d[l] * a);
  return 0.5 * g(q).ldlt().solve(c);
}

/// Amplification of an error δ in the entries of ∂μ into Γ̃(v, a) by the
/// Koszul formula: ½ · 3 terms · ‖μ⁻¹‖_∞ · n² |v|_∞ |a|_∞.
inline double koszul_amplification(const MatX& mu, const VecX& v, const VecX& a) {
  const MatX mi = mu.inverse();
  const int n = static_cast<int>(mu.rows());
  return 1.5 * max_coeff(mi.cwiseAbs().rowwise().sum()) * n * n * max_abs(v) * max_abs(a);
}

/// The checks' RKF78 runs (abs = rel tolerance per step) and the factor that
/// turns counted right-hand-side evaluations into an upper bound of the
/// accepted steps (RKF78 evaluates 13 stages per attempted step).
inline constexpr double kOdeStepTol = 1e-12;
inline constexpr double kRkf78Stages = 13.0;

}  // namespace nhdiff::verify::geo
