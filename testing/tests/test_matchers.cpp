// The matchers of nhdiff::testing: they accept the library's correct
// objects and reject plausible mistakes (a transposed Christoffel index, a
// missing ½, torsion, the wrong order, an estimate outside its error bar).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/stochastic/convergence.hpp"
#include "nhdiff/stochastic/sde.hpp"
#include "nhdiff/testing/matchers.hpp"

using namespace nhdiff;
using namespace nhdiff::testing;
using ::testing::Not;

namespace {

geometry::RandomMetric metric3() {
  std::mt19937_64 rng(11);
  return geometry::RandomMetric::sample(3, rng);
}

auto metric_fn(const geometry::RandomMetric& g) {
  return [g](const VecX& q) { return MatX(g(q)); };
}

struct GbmDrift {
  template <class S>
  Vec<S> operator()(const S&, const Vec<S>& x) const {
    return Vec<S>(x * 0.6);
  }
};
struct GbmNoise {
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& x) const {
    Mat<S> B(1, 1);
    B(0, 0) = 0.7 * x(0);
    return B;
  }
};

stochastic::System gbm() {
  return stochastic::erase(stochastic::make_sde(1, 1, stochastic::NoiseClass::scalar,
                                                stochastic::Calculus::ito, GbmDrift{}, GbmNoise{}),
                           "gbm");
}

VecX gbm_exact(const stochastic::BrownianPath& p) {
  return VecX::Constant(1, std::exp((0.6 - 0.5 * 0.49) * 1.0 + 0.7 * p.total(0)(0)));
}

}  // namespace

TEST(Matchers, LeviCivitaIsTorsionFreeAndMetricCompatible) {
  const auto g = metric3();
  const auto pts = random_points(3, 12, 5);
  auto lc = [&](const VecX& q) { return geometry::christoffel(g, q); };
  EXPECT_THAT(lc, IsTorsionFree(pts));
  EXPECT_THAT(lc, IsMetricCompatibleWith(metric_fn(g), pts));
}

TEST(Matchers, RejectPlausibleConnectionMistakes) {
  const auto g = metric3();
  const auto pts = random_points(3, 6, 6);
  auto lc = [&](const VecX& q) { return geometry::christoffel(g, q); };
  // Upper index swapped with the first lower one: Γ^j_ik for Γ^i_jk.
  auto transposed = [&](const VecX& q) {
    auto G = lc(q), T = G;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) T(i, j, k) = G(j, i, k);
    return T;
  };
  // A missing ½ (Γ = g⁻¹ (∂g − …) without the factor ½ doubles Γ).
  auto doubled = [&](const VecX& q) {
    auto G = lc(q);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) G(i, j, k) *= 2.0;
    return G;
  };
  // Torsion: add an antisymmetric part in the lower indices.
  auto twisted = [&](const VecX& q) {
    auto G = lc(q);
    G(0, 1, 2) += 0.1;
    G(0, 2, 1) -= 0.1;
    return G;
  };
  EXPECT_THAT(transposed, Not(IsMetricCompatibleWith(metric_fn(g), pts)));
  EXPECT_THAT(doubled, Not(IsMetricCompatibleWith(metric_fn(g), pts)));
  EXPECT_THAT(twisted, Not(IsTorsionFree(pts)));
  // A metric-compatible connection with torsion passes compatibility only if
  // the torsion is compensated; this one is not: it fails both.
  EXPECT_THAT(twisted, Not(IsMetricCompatibleWith(metric_fn(g), pts)));
}

TEST(Matchers, NaNFails) {
  const auto g = metric3();
  const auto pts = random_points(3, 3, 7);
  auto nan_conn = [&](const VecX& q) {
    auto G = geometry::christoffel(g, q);
    G(1, 1, 1) = std::numeric_limits<double>::quiet_NaN();
    return G;
  };
  EXPECT_THAT(nan_conn, Not(IsTorsionFree(pts)));
  EXPECT_THAT(nan_conn, Not(IsMetricCompatibleWith(metric_fn(g), pts)));
  EXPECT_THAT((Estimate{std::numeric_limits<double>::quiet_NaN(), 0.1}),
              Not(IsWithinKSigmaOf(0.0)));
  EXPECT_THAT((Estimate{0.0, std::numeric_limits<double>::quiet_NaN()}),
              Not(IsWithinKSigmaOf(0.0)));
}

TEST(Matchers, StrongOrderOfGbm) {
  // GBM with its exact solution on the path; 1000 paths make the 99.9%
  // bootstrap interval ≈ 0.2 wide (bench/orders' quick study), below the cap.
  stochastic::StrongOrderOptions o;
  o.paths = 1000;
  o.bootstrap = 2000;
  o.seed = 3;
  const auto sys = gbm();
  const VecX x0 = VecX::Constant(1, 1.0);
  const auto mil =
      stochastic::strong_order(sys, *stochastic::make_scheme("milstein"), x0, gbm_exact, o);
  EXPECT_THAT(mil, HasStrongOrder(1.0));
  EXPECT_THAT(mil, Not(HasStrongOrder(0.5)));
  const auto em =
      stochastic::strong_order(sys, *stochastic::make_scheme("euler-maruyama"), x0, gbm_exact, o);
  EXPECT_THAT(em, HasStrongOrder(0.5));
  EXPECT_THAT(em, Not(HasStrongOrder(1.0)));
  // An interval wider than the cap shows nothing, even if it holds the order.
  stochastic::OrderEstimate wide = mil;
  wide.lo = 0.6;
  wide.hi = 1.4;
  EXPECT_THAT(wide, Not(HasStrongOrder(1.0)));
  wide.lo = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(wide, Not(HasStrongOrder(1.0)));
}

TEST(Matchers, StrongOrderRefusesBadOptions) {
  stochastic::StrongOrderOptions o;
  o.paths = 1;
  EXPECT_THROW(stochastic::strong_order(gbm(), *stochastic::make_scheme("milstein"),
                                        VecX::Constant(1, 1.0), gbm_exact, o),
               InputError);
  o = {};
  o.t_end = 0.0;
  EXPECT_THROW(stochastic::strong_order(gbm(), *stochastic::make_scheme("milstein"),
                                        VecX::Constant(1, 1.0), gbm_exact, o),
               InputError);
}

TEST(Matchers, KSigma) {
  EXPECT_THAT((Estimate{1.03, 0.01}), IsWithinKSigmaOf(1.0, 4.0));
  EXPECT_THAT((Estimate{1.05, 0.01}), Not(IsWithinKSigmaOf(1.0, 4.0)));
  EXPECT_THAT((Estimate{1.05, 0.01}), IsWithinKSigmaOf(1.0, 4.0, 0.02));  // bias budget
  EXPECT_THAT((Estimate{1.0, 0.0}), Not(IsWithinKSigmaOf(1.0)));          // no error bar: no result
}
