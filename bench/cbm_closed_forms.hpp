#pragma once
// Hand-written fixed-size closed forms of constrained Brownian motion, kept
// in bench/ only: the baseline bench_cbm reports beside the generic model
// (mechanics/constrained_brownian_model.hpp).
// mechanics/tests/test_cbm_model.cpp checks each against the generic model.
#include <cmath>

#include "nhdiff/stochastic/model.hpp"

namespace nhdiff::bench {

using stochastic::Calculus;
using stochastic::NoiseClass;

/// The particle's constrained Brownian motion written out by hand (bench
/// only; mechanics/tests/test_cbm_model.cpp checks it against the generic
/// model): μ Euclidean, A = dz − f(y) dx, so hl ∂x = ∂x + f ∂z, hl ∂y = ∂y,
/// μ0 = diag(1 + f², 1), X_1 = (1, 0, f)/√(1 + f²), X_2 = (0, 1, 0); both
/// fields are parallel along themselves in the flat metric (X_1 does not
/// depend on x or z and has no y-component), so X_0 = 0.
struct ParticleClosedForm {
  static constexpr int dim = 3;
  static constexpr int noise_dim = 2;
  static constexpr NoiseClass noise_class = NoiseClass::general;
  static constexpr Calculus calculus = Calculus::stratonovich;
  double a = 1.0, eps = 0.3;
  template <class S, class T>
  Eigen::Matrix<S, 3, 1> drift(const T&, const Eigen::Matrix<S, 3, 1>&) const {
    return Eigen::Matrix<S, 3, 1>(S(0.0), S(0.0), S(0.0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 3, 2> noise(const T&, const Eigen::Matrix<S, 3, 1>& q) const {
    using std::sin;
    using std::sqrt;
    const S f = a * q(1) + eps * sin(q(1));
    const S r = S(1.0) / sqrt(S(1.0) + f * f);
    Eigen::Matrix<S, 3, 2> B;
    B(0, 0) = r;
    B(1, 0) = S(0.0);
    B(2, 0) = f * r;
    B(0, 1) = S(0.0);
    B(1, 1) = S(1.0);
    B(2, 1) = S(0.0);
    return B;
  }
};

}  // namespace nhdiff::bench
