// README "Check your own code with nhdiff's tools": a user's hand-written
// Christoffel symbols and a user's SDE, tested with the nhdiff::testing
// matchers (GoogleMock).  Built in-tree as the ctest `check_my_system` and
// against the installed package by the package_consumer test.
#include <gmock/gmock.h>

#include <cmath>

#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/stochastic/convergence.hpp"
#include "nhdiff/testing/matchers.hpp"

using namespace nhdiff;
using namespace nhdiff::testing;

// The metric dr² + cosh²r dθ² (the hyperbolic plane in geodesic polar form).
struct Warped {
  int dim() const { return 2; }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    using std::cosh;
    Mat<S> g = Mat<S>::Zero(2, 2);
    g(0, 0) = S(1.0);
    g(1, 1) = cosh(q(0)) * cosh(q(0));
    return g;
  }
};

// Christoffel symbols by hand: Γ^r_θθ = −cosh r sinh r, Γ^θ_rθ = Γ^θ_θr = tanh r.
Tensor3<double> my_christoffel(const VecX& q) {
  Tensor3<double> G(2);
  G(0, 1, 1) = -std::cosh(q(0)) * std::sinh(q(0));
  G(1, 0, 1) = G(1, 1, 0) = std::tanh(q(0));
  return G;
}

TEST(MySystem, HandChristoffelIsLeviCivita) {
  const auto pts = random_points(2, 20, /*seed*/ 1);
  EXPECT_THAT(my_christoffel, IsTorsionFree(pts));
  EXPECT_THAT(my_christoffel,
              IsMetricCompatibleWith([](const VecX& q) { return MatX(Warped{}(q)); }, pts));
}

// My SDE dX = X ∘ dW (Stratonovich; exact solution x0 e^W): Euler–Heun has strong order 1.
struct Zero {
  template <class S>
  Vec<S> operator()(const S&, const Vec<S>& x) const {
    return Vec<S>::Zero(x.size());
  }
};
struct Lin {
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& x) const {
    return Mat<S>(x);
  }
};

TEST(MySystem, EulerHeunHasStrongOrderOne) {
  auto sys = stochastic::erase(stochastic::make_sde(
      1, 1, stochastic::NoiseClass::scalar, stochastic::Calculus::stratonovich, Zero{}, Lin{}));
  auto exact = [](const stochastic::BrownianPath& p) {
    return VecX(VecX::Constant(1, std::exp(p.total(0)(0))));
  };
  auto e = stochastic::strong_order(sys, *stochastic::make_scheme("euler-heun"),
                                    VecX::Constant(1, 1.0), exact);
  EXPECT_THAT(e, HasStrongOrder(1.0));
}
