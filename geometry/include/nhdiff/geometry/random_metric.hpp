#pragma once
// A seeded random Riemannian metric for identity checks: non-constant,
// non-diagonal, symmetric positive definite everywhere on R^n,
//     μ(q) = B(q)ᵀ B(q) + c·I,   B_ij(q) = a_ij + b_ij sin(k_ij·q + φ_ij).
// The constant part a is a perturbed identity, the oscillating amplitudes b
// are O(0.3) and the frequencies k_ij ∈ R^n are O(1), so the metric and its
// first four derivatives are O(1) on the unit cube and its eigenvalues stay
// in [c, O(4)]: checks on it are well conditioned and exercise every
// Christoffel/curvature term.
#include <cmath>
#include <random>
#include <vector>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/types.hpp"

namespace nhdiff::geometry {

struct RandomMetric {
  int n = 0;
  MatX a, b, phi;       // n×n
  std::vector<VecX> k;  // k[i*n+j] ∈ R^n
  double c = 0.5;

  int dim() const { return n; }

  /// Draw a metric of dimension n from rng (deterministic given the state).
  static RandomMetric sample(int n, std::mt19937_64& rng) {
    if (n < 1) throw InputError("RandomMetric::sample: dimension n must be >= 1");
    std::normal_distribution<double> N01(0.0, 1.0);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    std::uniform_real_distribution<double> Uphase(0.0, 6.283185307179586);
    RandomMetric m;
    m.n = n;
    m.a = MatX::Identity(n, n);
    m.b.resize(n, n);
    m.phi.resize(n, n);
    m.k.assign(static_cast<size_t>(n) * n, VecX());
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        m.a(i, j) += 0.3 * N01(rng) / std::sqrt(double(n));
        m.b(i, j) = 0.3 * U(rng);
        m.phi(i, j) = Uphase(rng);
        VecX kk(n);
        for (int l = 0; l < n; ++l) kk(l) = N01(rng);
        m.k[static_cast<size_t>(i) * n + j] = kk;
      }
    m.c = 0.5;
    return m;
  }

  /// μ(q) for any scalar (defined below, out of class so that the common
  /// scalars can be instantiated once in the library).
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const;
};

template <class S>
Mat<S> RandomMetric::operator()(const Vec<S>& q) const {
  using std::sin;
  Mat<S> B(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const VecX& kk = k[static_cast<size_t>(i) * n + j];
      S arg = S(phi(i, j));
      for (int l = 0; l < n; ++l) arg += kk(l) * q(l);
      B(i, j) = S(a(i, j)) + b(i, j) * sin(arg);
    }
  Mat<S> mu = B.transpose() * B;
  for (int i = 0; i < n; ++i) mu(i, i) += S(c);
  return mu;
}

/// A seeded random smooth vector field on R^n,
///     X^i(q) = α_i + Σ_j β_ij sin(κ_ij·q + ψ_ij),
/// with O(1) coefficients: non-constant, all components coupled.
struct RandomVectorField {
  int n = 0;
  VecX alpha;
  MatX beta, psi;
  std::vector<VecX> kappa;  // kappa[i*n+j] ∈ R^n

  int dim() const { return n; }

  static RandomVectorField sample(int n, std::mt19937_64& rng) {
    if (n < 1) throw InputError("RandomVectorField::sample: dimension n must be >= 1");
    std::normal_distribution<double> N01(0.0, 1.0);
    std::uniform_real_distribution<double> Uphase(0.0, 6.283185307179586);
    RandomVectorField X;
    X.n = n;
    X.alpha.resize(n);
    X.beta.resize(n, n);
    X.psi.resize(n, n);
    X.kappa.assign(static_cast<size_t>(n) * n, VecX());
    for (int i = 0; i < n; ++i) {
      X.alpha(i) = N01(rng);
      for (int j = 0; j < n; ++j) {
        X.beta(i, j) = 0.5 * N01(rng);
        X.psi(i, j) = Uphase(rng);
        VecX kk(n);
        for (int l = 0; l < n; ++l) kk(l) = N01(rng);
        X.kappa[static_cast<size_t>(i) * n + j] = kk;
      }
    }
    return X;
  }

  template <class S>
  Vec<S> operator()(const Vec<S>& q) const {
    using std::sin;
    Vec<S> out(n);
    for (int i = 0; i < n; ++i) {
      S s = S(alpha(i));
      for (int j = 0; j < n; ++j) {
        const VecX& kk = kappa[static_cast<size_t>(i) * n + j];
        S arg = S(psi(i, j));
        for (int l = 0; l < n; ++l) arg += kk(l) * q(l);
        s += beta(i, j) * sin(arg);
      }
      out(i) = s;
    }
    return out;
  }
};

}  // namespace nhdiff::geometry

// The metric machinery for RandomMetric at the common scalars is compiled
// once in the library (src/random_metric_instances.cpp); translation units
// that use it link those instead of re-instantiating (compile time).
#include "nhdiff/geometry/metric.hpp"

namespace nhdiff::geometry {
#define NHDIFF_RM_OP(S) extern template Mat<S> RandomMetric::operator()<S>(const Vec<S>&) const;
#define NHDIFF_RM_METRIC(S)                                                                   \
  extern template Mat<S> metric_matrix<S, RandomMetric>(const RandomMetric&, const Vec<S>&);  \
  extern template Mat<S> metric_inverse<S, RandomMetric>(const RandomMetric&, const Vec<S>&); \
  extern template Tensor3<S> metric_derivatives<S, RandomMetric>(const RandomMetric&,         \
                                                                 const Vec<S>&);
#define NHDIFF_RM_CHRISTOFFEL(S) \
  extern template Tensor3<S> christoffel<S, RandomMetric>(const RandomMetric&, const Vec<S>&);
#include "nhdiff/geometry/detail/random_metric_instances.inc"
#undef NHDIFF_RM_OP
#undef NHDIFF_RM_METRIC
#undef NHDIFF_RM_CHRISTOFFEL
extern template Tensor4<double> riemann<double, RandomMetric>(const RandomMetric&, const VecX&);
}  // namespace nhdiff::geometry
