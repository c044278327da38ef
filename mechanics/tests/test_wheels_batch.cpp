// The one wheels model (systems/wheels_sde.hpp) against the robot's
// constraint fields, and `simulate wheels` on both engines.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "nhdiff/mechanics/simulate.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/wheels.hpp"
#include "nhdiff/mechanics/systems/wheels_sde.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;
using namespace nhdiff::stochastic;

// The one wheels model (WheelsSde) against the equation of Section 5.2 built
// here from the robot's constraint fields ξ1, ξ2 (robot_xi1/2 of the robot
// model, an independent route): drift −λ(t)((ρ+c)/R ξ1 + (ρ−c)/R ξ2), noise
// √D_k ξ_k, at random states and at times on every piece of λ, for
// non-default parameters (a mistake in ρ ± c, R/(2c) or √D would show).
// wheels_system, the erased view of the same type, agrees bitwise.
TEST(WheelsBatch, ModelIsTheRobotConstraintFieldsEquation) {
  WheelsParams p;
  p.rho = 1.7;
  p.D1 = 0.6;
  p.D2 = 1.9;
  p.R = 0.45;
  p.c = 0.23;
  RobotParams rp;
  rp.R = p.R;
  rp.c = p.c;
  const System sys = wheels_system(p);
  const WheelsSde m{p};
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  const double t1 = wheels_t1(), T = wheels_T();
  for (double t : {0.0, 0.3 * t1, t1, 0.5 * (t1 + T), T, T + 1.0}) {
    const double lam = t < t1 ? 2 * t : t <= T ? 2 * (t - T) / (t1 - T) : 0.0;
    for (int k = 0; k < 20; ++k) {
      Eigen::Matrix<double, 5, 1> x;
      for (int i = 0; i < 5; ++i) x(i) = U(g);
      const VecX xs = x;
      const VecX xi1 = robot_xi1(rp, xs), xi2 = robot_xi2(rp, xs);
      const VecX a = -lam * ((p.rho + p.c) / p.R * xi1 + (p.rho - p.c) / p.R * xi2);
      const auto c = m.coefficients(t, x);
      for (int i = 0; i < 5; ++i) {
        EXPECT_NEAR(c.drift(i), a(i), 1e-13 * (1 + std::abs(a(i)))) << "t " << t << " row " << i;
        EXPECT_NEAR(c.noise(i, 0), std::sqrt(p.D1) * xi1(i), 1e-14) << "t " << t;
        EXPECT_NEAR(c.noise(i, 1), std::sqrt(p.D2) * xi2(i), 1e-14) << "t " << t;
      }
      EXPECT_EQ(m.drift(t, x), c.drift);
      EXPECT_EQ(m.noise(t, x), c.noise);
      VecX ae;
      MatX Be;
      sys.drift(t, xs, ae);
      sys.noise(t, xs, Be);
      EXPECT_EQ(ae, VecX(m.drift(t, x)));
      EXPECT_EQ(Be, MatX(m.noise(t, x)));
    }
  }
  EXPECT_EQ(m.breakpoints(), sys.breakpoints);
  EXPECT_EQ(sys.name, "wheels");
}

// simulate wheels runs on the batch kernels by default; the type-erased
// engine (--engine ensemble) gives the same law: means within 5 combined
// standard errors (same scheme and grid: no bias term between them), and
// both within 5 se + the Euler–Heun bias budget of the exact mean
// (wheels_mean, e:A^u).  The budget 0.02: at 1000 steps the peers' mean
// (7 × 500000 paths, issue #12) misses the exact one by 0.0011, a first-order
// bias C·h with C ≈ 0.17 (h = T/1000); at h = T/200 that is ≈ 0.006, and the
// budget allows 3 times it.
TEST(WheelsBatch, SimulateRunsOnTheBatchKernelsWithTheSameLaw) {
  SimulateRequest q;
  q.system = "wheels";
  q.params = resolve_params(system_registry().at("wheels"), {});
  q.paths = 20000;
  q.steps = 200;
  q.seed = 9;
  q.threads = 2;
  const SimulateRun b = run_simulation(q);
  EXPECT_EQ(b.engine, "batch");
  EXPECT_EQ(b.scheme, "euler-heun");
  SimulateRequest qe = q;
  qe.engine = "ensemble";
  qe.paths = 4000;
  const SimulateRun e = run_simulation(qe);
  EXPECT_EQ(e.engine, "ensemble");
  ASSERT_EQ(b.result.grid, e.result.grid);
  const WheelsMean exact = wheels_mean(WheelsParams{}, wheels_T());
  for (int c : {2, 3}) {
    const double se = std::hypot(b.result.stderr_(0, c), e.result.stderr_(0, c));
    EXPECT_LT(std::abs(b.result.mean(0, c) - e.result.mean(0, c)), 5 * se) << "coord " << c;
    const double want = c == 2 ? exact.x : exact.y;
    EXPECT_LT(std::abs(b.result.mean(0, c) - want), 5 * b.result.stderr_(0, c) + 0.02)
        << "coord " << c;
  }
  // Thread count does not change the batch numbers.
  SimulateRequest q1 = q;
  q1.threads = 1;
  q1.paths = 3000;
  SimulateRequest q3 = q1;
  q3.threads = 3;
  EXPECT_EQ(run_simulation(q1).result.mean, run_simulation(q3).result.mean);
}

TEST(WheelsBatch, EngineChoiceIsRefusedWithTheReason) {
  SimulateRequest q;
  q.system = "wheels";
  q.params = resolve_params(system_registry().at("wheels"), {});
  q.paths = 10;
  q.steps = 4;
  // Every scheme of the kernels' list runs there (the Itô ones on the
  // converted drift); the exact mean (e:A^u) within 5 se + the budget of the
  // test above (Euler–Maruyama is weak order 1 like Euler–Heun; weak2's
  // bias is O(h²)).
  const WheelsMean exact = wheels_mean(WheelsParams{}, wheels_T());
  for (const char* sch : {"euler-maruyama", "weak2"}) {
    SimulateRequest r = q;
    r.scheme = sch;
    r.paths = 20000;
    r.steps = 200;
    const SimulateRun run = run_simulation(r);
    EXPECT_EQ(run.engine, "batch") << sch;
    for (int c : {2, 3}) {
      const double want = c == 2 ? exact.x : exact.y;
      EXPECT_LT(std::abs(run.result.mean(0, c) - want), 5 * run.result.stderr_(0, c) + 0.02)
          << sch << " coord " << c;
    }
  }
  q.scheme = "";
  q.engine = "batch";
  q.record_paths = 2;
  try {
    (void)run_simulation(q);
    ADD_FAILURE() << "sample paths on the batch kernels were accepted";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("keep no sample paths"), std::string::npos)
        << err.what();
  }
  q.engine = "auto";  // sample paths: the type-erased engine
  EXPECT_EQ(run_simulation(q).engine, "ensemble");
  q.engine = "fast";
  EXPECT_THROW((void)run_simulation(q), InputError);
}
