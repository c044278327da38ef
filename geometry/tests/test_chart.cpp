// Charts and atlases (periodic coordinates, S² by two stereographic charts
// with switching along curves across both poles) and parallel transport by
// its ODE (holonomy on S², isometry on random metrics).
#include <gtest/gtest.h>

#include <cmath>

#include "nhdiff/geometry/chart.hpp"
#include "nhdiff/geometry/parallel_transport.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"

using namespace nhdiff;
using namespace nhdiff::geometry;

namespace {
constexpr double kPi = 3.141592653589793;
SphereStereographic chart_metric(int chart) { return SphereStereographic{chart == 0 ? +1 : -1}; }
}  // namespace

TEST(Chart, PeriodicCoordinatesAndDomain) {
  Chart c = euclidean_chart(3, {2 * kPi, 0.0, 1.0}, {"theta", "x", "s"}, "S1xRxS1");
  VecX q(3);
  q << 7.0, 5.0, -2.3;
  VecX w = c.wrap(q);
  EXPECT_NEAR(w(0), 7.0 - 2 * kPi, 1e-15);
  EXPECT_EQ(w(1), 5.0);
  EXPECT_NEAR(w(2), -0.3, 1e-15);
  VecX a(3), b(3);
  a << 3.1, 0, 0.45;
  b << -3.1, 1, -0.45;
  VecX d = c.difference(a, b);
  EXPECT_NEAR(d(0), 2 * kPi - 6.2, 1e-14);
  EXPECT_NEAR(d(2), 0.1, 1e-14);
  EXPECT_TRUE(c.contains(q));
  Chart h = euclidean_chart(2);
  h.name = "upper half-plane";
  h.domain = [](const VecX& p) { return p(1) > 0; };
  VecX bad(2);
  bad << 0.5, -1.0;
  EXPECT_FALSE(h.contains(bad));
  try {
    h.require(bad, "test");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(0.5, -1)"), std::string::npos) << e.what();
  }
}

TEST(Chart, SphereAtlasFollowsAGreatCircleAcrossBothPoles) {
  // X(t) = (sin t, 0, cos t) meets N at t = 0, 2π and S at t = π.  Chart
  // coordinates must stay within the threshold, map back to X(t), and
  // both charts must be used.
  auto atlas = sphere_atlas(1.5);
  auto X = [](double t) {
    VecX x(3);
    x << std::sin(t), 0.0, std::cos(t);
    return x;
  };
  AtlasPoint p{1, chart_metric(1).chart(VecX(X(0.0)))};  // N is the origin of chart 1
  int switches = 0;
  bool used[2] = {false, false};
  for (int k = 0; k <= 2000; ++k) {
    const double t = 2 * kPi * k / 2000.0;
    VecX target = X(t);
    // coordinates in the current chart, then switch if required
    p.q = chart_metric(p.chart).chart(target);
    if (atlas.normalize(p)) ++switches;
    used[p.chart] = true;
    EXPECT_LE(p.q.norm(), 1.5 + 1e-12);
    EXPECT_LT((chart_metric(p.chart).embed(p.q) - target).norm(), 1e-14);
  }
  EXPECT_TRUE(used[0] && used[1]);
  EXPECT_GE(switches, 2);
}

TEST(Chart, GeodesicAcrossPolesWithChartSwitching) {
  // Integrate the geodesic equation ü = −Γ(u̇, u̇) with RK4 (h = 2π/4000) in
  // the atlas, switching charts (and pushing the velocity by the AD
  // Jacobian of the transition) when |u| > 1.5.  A unit-speed geodesic from
  // the equator towards N is the great circle (cos t e1 + sin t e3); RK4
  // global error ≈ C h⁴ ≈ 1e-12, tolerance 1e-9.
  auto atlas = sphere_atlas(1.5);
  VecX u0(2);
  u0 << 1.0, 0.0;  // equator point (1, 0, 0) in chart 0 (|u| = 1)
  AtlasPoint p{0, u0};
  // velocity of X(t) = (cos t, 0, sin t) at t = 0 in chart 0: d/dt chart(X)
  SphereStereographic s0 = chart_metric(0);
  auto cx = [&](const auto& t) {
    using std::cos;
    using std::sin;
    using S = std::decay_t<decltype(t)>;
    Vec<S> x(3);
    x << cos(t), S(0.0) * t, sin(t);
    return s0.chart(x);
  };
  MatX V = curve_velocity(cx, 0.0);
  auto rhs = [&](int chart, const VecX& y) {
    SphereStereographic g = chart_metric(chart);
    VecX u = y.head(2), v = y.tail(2);
    VecX out(4);
    out << v, -contract(christoffel(g, u), v, v);
    return out;
  };
  const int steps = 4000;
  const double h = 2 * kPi / steps;
  int switches = 0;
  double worst = 0;
  for (int k = 0; k < steps; ++k) {
    VecX y(4);
    y << p.q, V.col(0);
    VecX k1 = rhs(p.chart, y), k2 = rhs(p.chart, y + 0.5 * h * k1),
         k3 = rhs(p.chart, y + 0.5 * h * k2), k4 = rhs(p.chart, y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    p.q = y.head(2);
    V = y.tail(2);
    if (atlas.normalize(p, &V)) ++switches;
    const double t = (k + 1) * h;
    VecX ref(3);
    ref << std::cos(t), 0.0, std::sin(t);
    worst = std::max(worst, (chart_metric(p.chart).embed(p.q) - ref).norm());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GE(switches, 2);
}

TEST(ParallelTransport, HolonomyOnTheSphereEqualsEnclosedArea) {
  // Transport around the circle |u| = r of chart 0 (a latitude circle around
  // its origin) rotates vectors by the enclosed area 2π(1 − cos α) (K = 1),
  // α the angular radius, cos α = (1 − r²)/(1 + r²).  ODE tolerance 1e-12,
  // the comparison allows 100 × that.
  SphereStereographic g{+1};
  for (double r : {0.3, 0.8, 1.4}) {
    auto c = [r](const auto& t) {
      using std::cos;
      using std::sin;
      using S = std::decay_t<decltype(t)>;
      Vec<S> u(2);
      u << r * cos(t), r * sin(t);
      return u;
    };
    MatX V0(2, 1);
    V0 << 1.0, 0.0;
    MatX V1 = parallel_transport(g, c, 0.0, 2 * kPi, V0);
    const double angle = std::atan2(V1(1, 0), V1(0, 0));
    const double cosa = (1 - r * r) / (1 + r * r);
    const double hol = 2 * kPi * (1 - cosa);
    // The sign of the rotation depends on the chart's orientation relative
    // to the traversal; its magnitude is the enclosed area.
    const double dev = std::min(std::abs(std::remainder(angle - hol, 2 * kPi)),
                                std::abs(std::remainder(angle + hol, 2 * kPi)));
    EXPECT_LT(dev, 1e-10) << r;
    EXPECT_NEAR(V1.col(0).norm(), 1.0, 1e-10);
  }
}

TEST(ParallelTransport, IsAnIsometryAndReversible) {
  std::mt19937_64 rng(61);
  for (int n = 2; n <= 5; ++n) {
    RandomMetric g = RandomMetric::sample(n, rng);
    VecX q = random_point(n, rng), A = random_vector(n, rng), Z = random_vector(n, rng);
    auto c = [&](const auto& t) {
      using S = std::decay_t<decltype(t)>;
      Vec<S> out(n);
      for (int i = 0; i < n; ++i) out(i) = q(i) + t * A(i) + 0.5 * t * t * Z(i);
      return out;
    };
    MatX V0 = MatX::Random(n, 3);
    MatX V1 = parallel_transport(g, c, 0.0, 1.0, V0);
    MatX back = parallel_transport(g, c, 1.0, 0.0, V1);
    MatX G0 = V0.transpose() * g(q) * V0, G1 = V1.transpose() * g(VecX(c(1.0))) * V1;
    // RKF78 at 1e-12 per step; 100× safety for the global error.
    EXPECT_LT((G1 - G0).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((back - V0).cwiseAbs().maxCoeff(), 1e-10);
  }
}
