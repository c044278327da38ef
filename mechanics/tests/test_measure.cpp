// The preserved-measure verdict on bases T^k × R^j (measure_verdict).
// The non-holonomic particle (systems/nh_particle.hpp) has the closed forms
// β = −f f′/(1 + f²) dy and N = (1 + f²)^{−1/2}, f = a y + ε sin y; its base
// is R² for a ≠ 0 (y not periodic) and T² for a = 0.
#include <gtest/gtest.h>

#include <cmath>

#include "nhdiff/mechanics/measure.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

namespace {

VecX v2(double a, double b) { return (VecX(2) << a, b).finished(); }

// log N at a point: −½ log(1 + f(y)²).
double log_n(double a, double eps, double y) {
  const double f = a * y + eps * std::sin(y);
  return -0.5 * std::log(1 + f * f);
}

TEST(MeasureVerdict, ParticleOnThePlaneHasItsDensity) {
  auto m = make_nh_particle_model(1.0, 0.0);
  const MeasureResult r =
      measure_verdict(*m, BaseTopology::plane(2), {v2(0.3, 0.5), v2(0.0, -2.0)});
  EXPECT_TRUE(r.beta_closed);
  EXPECT_TRUE(r.beta_exact);
  EXPECT_TRUE(r.preserved_measure);
  EXPECT_TRUE(r.periods.empty());  // H₁(R²) = 0
  ASSERT_TRUE(r.log_density.has_value());
  // F is the 20-point Gauss line integral of the analytic β from 0: ~1e-15.
  EXPECT_NEAR((*r.log_density)[0], log_n(1.0, 0.0, 0.5), 1e-12);
  EXPECT_NEAR((*r.log_density)[1], log_n(1.0, 0.0, -2.0), 1e-12);
  ASSERT_TRUE(r.div_residual.has_value());
  EXPECT_LT(*r.div_residual, 1e-10);
}

TEST(MeasureVerdict, PeriodicParticleOnTheTorusAndOnACylinder) {
  auto m = make_nh_particle_model(0.0, 0.8);
  const MeasureResult r = measure_verdict(*m, BaseTopology::torus(2), {v2(1.0, 2.0)});
  EXPECT_TRUE(r.preserved_measure);
  ASSERT_EQ(r.periods.size(), 2u);
  // ∮β over both cycles vanishes: the x-cycle because β_x = 0, the y-cycle
  // because β = d(log N) with N periodic; trapezoidal rule, spectral: 1e-12.
  EXPECT_NEAR(r.periods[0], 0.0, 1e-12);
  EXPECT_NEAR(r.periods[1], 0.0, 1e-12);
  EXPECT_NEAR((*r.log_density)[0], log_n(0.0, 0.8, 2.0), 1e-12);
  // a = 1: x is still an angle (nothing depends on x), y is a line.
  auto p = make_nh_particle_model(1.0, 0.0);
  const MeasureResult c = measure_verdict(*p, BaseTopology{{2.0 * M_PI, 0.0}}, {});
  EXPECT_TRUE(c.preserved_measure);
  ASSERT_EQ(c.periods.size(), 1u);
  EXPECT_NEAR(c.periods[0], 0.0, 1e-12);
}

TEST(MeasureVerdict, AWrongPeriodIsRefusedNotBelieved) {
  // With f(y) = y, y is not an angle: declaring it 2π-periodic used to give
  // "no preserved measure" from a period that does not exist.
  auto m = make_nh_particle_model(1.0, 0.0);
  try {
    measure_verdict(*m, BaseTopology::torus(2), {});
    FAIL() << "a wrong period was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("base coordinate 1 is declared periodic"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(measure_verdict(*m, BaseTopology{{1.0}}, {}), InputError);        // wrong length
  EXPECT_THROW(measure_verdict(*m, BaseTopology{{-1.0, 0.0}}, {}), InputError);  // negative period
}

TEST(MeasureVerdict, TorusSystemsKeepTheirVerdicts) {
  // The robot with l ≠ 0: β closed, a non-zero period, no measure; l = 0:
  // β = 0; a random Chaplygin system: β not closed.
  RobotParams p;
  ASSERT_NE(p.l, 0.0);
  const MeasureResult r1 = measure_verdict(*make_robot_model(p), BaseTopology::torus(2), {});
  EXPECT_TRUE(r1.beta_closed);
  EXPECT_FALSE(r1.preserved_measure);
  EXPECT_GT(std::abs(r1.periods[0]) + std::abs(r1.periods[1]), 1e-6);
  p.l = 0.0;
  EXPECT_TRUE(measure_verdict(*make_robot_model(p), BaseTopology::torus(2), {}).preserved_measure);
  const MeasureResult r3 = measure_on_torus(*make_random_chaplygin_model(7), {});
  EXPECT_FALSE(r3.beta_closed);
  EXPECT_FALSE(r3.preserved_measure);
}

}  // namespace
