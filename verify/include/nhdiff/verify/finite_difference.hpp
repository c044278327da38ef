#pragma once
// Finite differences of a metric, the route independent of automatic
// differentiation that claims, the GoogleTest matchers (nhdiff::testing) and
// users share: ∂_k μ by central differences, their measured truncation by
// step doubling, and the Christoffel symbols by the Koszul formula.
//
//   auto mu = [&](const VecX& q) { return MatX(my_metric(q)); };
//   const auto D = verify::metric_derivatives_fd(mu, q, 1e-4);   // D.at_h[k] = ∂_k μ
//   const auto G = verify::christoffel_fd(mu, q, 1e-4);          // G[i](j, k) = Γ^i_jk
//
// Central differences have error c h² + O(|μ| ε / h): D_h − D_2h ≈ −3c h², so
// max |D_h − D_2h| / 3 estimates the truncation of D_h (MetricDerivatives::
// truncation); the rounding part is the caller's (tolerance.hpp,
// finite_difference).
#include <algorithm>
#include <cmath>
#include <vector>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::verify {

/// ∂_k μ(q) by central differences of step h, k = 0 … n−1.
template <class MetricFn>
std::vector<MatX> metric_derivatives_central(const MetricFn& mu, const VecX& q, double h) {
  const int n = static_cast<int>(q.size());
  std::vector<MatX> d(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    VecX qp = q, qm = q;
    qp(k) += h;
    qm(k) -= h;
    d[static_cast<std::size_t>(k)] = (MatX(mu(qp)) - MatX(mu(qm))) / (2 * h);
  }
  return d;
}

/// Central differences at h and at 2h, and the measured truncation of the
/// h-differences, max_k max |D_h − D_2h| / 3 (NaN-propagating).
struct MetricDerivatives {
  std::vector<MatX> at_h, at_2h;
  double truncation = 0.0;
};
template <class MetricFn>
MetricDerivatives metric_derivatives_fd(const MetricFn& mu, const VecX& q, double h) {
  MetricDerivatives r;
  r.at_h = metric_derivatives_central(mu, q, h);
  r.at_2h = metric_derivatives_central(mu, q, 2 * h);
  for (std::size_t k = 0; k < r.at_h.size(); ++k) {
    const double c = (r.at_h[k] - r.at_2h[k]).cwiseAbs().maxCoeff() / 3.0;
    if (!(c <= r.truncation)) r.truncation = c;  // a NaN is kept
  }
  return r;
}

/// Γ^i_jk = ½ μ^{il}(∂_j μ_lk + ∂_k μ_lj − ∂_l μ_jk) from central differences
/// of step h (not the library's AD christoffel): G[i](j, k) = Γ^i_jk.
template <class MetricFn>
std::vector<MatX> christoffel_fd(const MetricFn& mu, const VecX& q, double h) {
  const int n = static_cast<int>(q.size());
  const std::vector<MatX> d = metric_derivatives_central(mu, q, h);
  const MatX mi = MatX(mu(q)).inverse();
  std::vector<MatX> G(static_cast<std::size_t>(n), MatX::Zero(n, n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (int l = 0; l < n; ++l)
          G[i](j, k) += 0.5 * mi(i, l) * (d[j](l, k) + d[k](l, j) - d[l](j, k));
  return G;
}

}  // namespace nhdiff::verify
