#pragma once
// The non-holonomic particle, generalised: Q = R³ ∋ q = (x, y, z) with the
// Euclidean metric μ = dx² + dy² + dz² and the constraint ż = f(y) ẋ,
//   f(y) = a·y + ε·sin y.
// G = R acts by translating z; the base M = Q/G has coordinates (x, y).  As
// a G-Chaplygin system the connection is A = dz − f(y) dx.
//
// Closed forms (derived by hand; the unit tests compare the general
// machinery with them):
//   hl ∂x = ∂x + f ∂z, hl ∂y = ∂y,   μ0 = (1 + f²) dx² + dy²,
//   β = −f f′/(1 + f²) dy (closed and exact: β = d(−½ log(1 + f²))),
//   b = μ0^{-1}β,  preserved density N = (1 + f²)^{−1/2}.
// With a = 0 nothing depends on x and f is 2π-periodic, so the system lives
// on T² × R; with a ≠ 0 the base is R² (y is not periodic).
#include <cmath>
#include <memory>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::mechanics {

class ChaplyginModel;

struct NonholonomicParticleSystem {
  /// metric and connection take SIMD batches (the batch engine runs it on lanes)
  static constexpr bool simd_lanes = true;
  double a = 1.0;    ///< linear part of f
  double eps = 0.0;  ///< amplitude of the periodic part of f
  int dim_q() const { return 3; }
  int dim_base() const { return 2; }
  int dim_group() const { return 1; }
  template <class S>
  S f(const S& y) const {
    using std::sin;
    return a * y + eps * sin(y);
  }
  template <class S>
  Mat<S> metric(const Vec<S>&) const {
    return Mat<S>::Identity(3, 3);
  }
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    Mat<S> A(1, 3);
    A << -f(q(1)), S(0.0), S(1.0);
    return A;
  }
  template <class S>
  Mat<S> generators(const Vec<S>&) const {
    Mat<S> Z = Mat<S>::Zero(3, 1);
    Z(2, 0) = S(1.0);
    return Z;
  }
};

std::unique_ptr<ChaplyginModel> make_nh_particle_model(double a = 1.0, double eps = 0.0);

}  // namespace nhdiff::mechanics
