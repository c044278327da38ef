#pragma once
// Small systems shared by the stochastic tests.
#include <cmath>

#include "nhdiff/stochastic/sde.hpp"

namespace test_systems {
using nhdiff::Mat;
using nhdiff::Vec;
using namespace nhdiff::stochastic;

/// Stratonovich, R², two non-commuting trigonometric noise fields.
inline auto trig2() {
  return make_sde(
      2, 2, NoiseClass::general, Calculus::stratonovich,
      [](const auto& t, const auto& x) {
        using S = typename std::decay_t<decltype(x)>::Scalar;
        using std::cos;
        using std::sin;
        Vec<S> v(2);
        v(0) = sin(x(1)) + 0.1 * t;
        v(1) = -0.5 * x(0) + cos(x(0));
        return v;
      },
      [](const auto& t, const auto& x) {
        using S = typename std::decay_t<decltype(x)>::Scalar;
        using std::cos;
        using std::sin;
        (void)t;
        Mat<S> B(2, 2);
        B(0, 0) = 0.5 * cos(x(1));
        B(1, 0) = S(0.3);
        B(0, 1) = 0.2 * x(0) + 0.1;
        B(1, 1) = 0.4 * sin(x(0)) + 0.2;
        return B;
      });
}

/// Geometric Brownian motion dX = mu X dt + sig X dW (Itô).
inline auto gbm(double mu, double sig) {
  auto s = make_sde(
      1, 1, NoiseClass::scalar, Calculus::ito,
      [mu](const auto& t, const auto& x) {
        (void)t;
        using S = typename std::decay_t<decltype(x)>::Scalar;
        Vec<S> v = mu * x;
        return v;
      },
      [sig](const auto& t, const auto& x) {
        (void)t;
        using S = typename std::decay_t<decltype(x)>::Scalar;
        Mat<S> B(1, 1);
        B(0, 0) = sig * x(0);
        return B;
      });
  return s;
}

/// Linear Itô SDE in R² with commuting matrices A, B1 = b1 I + c J, B2 = b2 I
/// (J rotation generator): exact solution exp((A − ½ΣB_i²)t + ΣB_iW_i) x0.
inline auto commuting_linear() {
  return make_sde(
      2, 2, NoiseClass::commutative, Calculus::ito,
      [](const auto& t, const auto& x) {
        (void)t;
        using S = typename std::decay_t<decltype(x)>::Scalar;
        Vec<S> v(2);
        v(0) = -0.2 * x(0) - 0.5 * x(1);
        v(1) = 0.5 * x(0) - 0.2 * x(1);
        return v;
      },
      [](const auto& t, const auto& x) {
        (void)t;
        using S = typename std::decay_t<decltype(x)>::Scalar;
        Mat<S> B(2, 2);
        B(0, 0) = 0.3 * x(0) - 0.4 * x(1);
        B(1, 0) = 0.4 * x(0) + 0.3 * x(1);
        B(0, 1) = 0.5 * x(0);
        B(1, 1) = 0.5 * x(1);
        return B;
      });
}

/// dX = dW in R (additive).
inline auto bm1() {
  return make_sde(
      1, 1, NoiseClass::additive, Calculus::ito,
      [](const auto& t, const auto& x) {
        (void)t;
        using S = typename std::decay_t<decltype(x)>::Scalar;
        Vec<S> v = Vec<S>::Zero(1);
        (void)x;
        return v;
      },
      [](const auto& t, const auto& x) {
        (void)t;
        (void)x;
        using S = typename std::decay_t<decltype(x)>::Scalar;
        Mat<S> B(1, 1);
        B(0, 0) = S(1.0);
        return B;
      });
}

/// dX = X³ dt + 0.5 dW: explodes in finite time from 1.
inline auto blowup() {
  return make_sde(
      1, 1, NoiseClass::additive, Calculus::ito,
      [](const auto& t, const auto& x) {
        (void)t;
        using S = typename std::decay_t<decltype(x)>::Scalar;
        Vec<S> v(1);
        v(0) = x(0) * x(0) * x(0);
        return v;
      },
      [](const auto& t, const auto& x) {
        (void)t;
        (void)x;
        using S = typename std::decay_t<decltype(x)>::Scalar;
        Mat<S> B(1, 1);
        B(0, 0) = S(0.5);
        return B;
      });
}

}  // namespace test_systems
