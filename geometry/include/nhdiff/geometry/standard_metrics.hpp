#pragma once
// Metrics with known geometry, used as references in tests and examples:
//  * Euclidean R^n (flat);
//  * the round unit sphere S² in stereographic coordinates, from either pole
//    (μ = 4/(1+|u|²)² I, Gaussian curvature K = 1), with the embedding in R³;
//  * the hyperbolic upper half-plane (μ = I/y², y > 0, K = −1).
// And random_point, a seeded point in a box.
#include <cmath>
#include <random>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::geometry {

struct EuclideanMetric {
  int n = 2;
  int dim() const { return n; }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    Mat<S> mu = Mat<S>::Identity(q.size(), q.size());
    return mu;
  }
};

/// Round unit sphere in the stereographic chart projecting from the north
/// pole (pole = +1: chart covers S² \ {N}, u = 0 is the south pole) or from
/// the south pole (pole = −1: covers S² \ {S}, u = 0 is the north pole).
/// The metric has the same formula in both charts.
struct SphereStereographic {
  int pole = +1;
  int dim() const { return 2; }
  template <class S>
  Mat<S> operator()(const Vec<S>& u) const {
    S r2 = u(0) * u(0) + u(1) * u(1);
    S f = S(4.0) / ((S(1.0) + r2) * (S(1.0) + r2));
    Mat<S> mu = Mat<S>::Zero(2, 2);
    mu(0, 0) = f;
    mu(1, 1) = f;
    return mu;
  }
  /// The point of S² ⊂ R³ with chart coordinates u.
  template <class S>
  Vec<S> embed(const Vec<S>& u) const {
    S r2 = u(0) * u(0) + u(1) * u(1);
    Vec<S> X(3);
    X(0) = S(2.0) * u(0) / (S(1.0) + r2);
    X(1) = S(2.0) * u(1) / (S(1.0) + r2);
    X(2) = double(pole) * (r2 - S(1.0)) / (S(1.0) + r2);
    return X;
  }
  /// Chart coordinates of X ∈ S² (X ≠ the projection pole).
  template <class S>
  Vec<S> chart(const Vec<S>& X) const {
    Vec<S> u(2);
    S den = S(1.0) - double(pole) * X(2);
    u(0) = X(0) / den;
    u(1) = X(1) / den;
    return u;
  }
};

/// Hyperbolic upper half-plane {(x, y): y > 0}, μ = (dx² + dy²)/y², K = −1.
struct HyperbolicHalfPlane {
  int dim() const { return 2; }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    if (!(q(1) > 0.0)) throw InputError("HyperbolicHalfPlane: point must have y > 0");
    Mat<S> mu = Mat<S>::Zero(2, 2);
    S f = S(1.0) / (q(1) * q(1));
    mu(0, 0) = f;
    mu(1, 1) = f;
    return mu;
  }
};

/// A point uniform in the box center + [−radius, radius]^n.
inline VecX random_point(int n, std::mt19937_64& rng, double radius = 1.0,
                         const VecX& center = VecX()) {
  std::uniform_real_distribution<double> U(-radius, radius);
  VecX q(n);
  for (int i = 0; i < n; ++i) q(i) = U(rng) + (center.size() == n ? center(i) : 0.0);
  return q;
}

/// A standard-normal vector of size n.
inline VecX random_vector(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> N01(0.0, 1.0);
  VecX v(n);
  for (int i = 0; i < n; ++i) v(i) = N01(rng);
  return v;
}

}  // namespace nhdiff::geometry
