// Constrained Brownian motion as a lane-safe model
// (constrained_brownian_model.hpp) against the scalar route
// (constrained_brownian_sde, constrained_brownian.hpp): drift and noise
// point by point for the non-holonomic particle and the robot, each SIMD
// lane against its own scalar evaluation, a singular lane that stops alone,
// and the law of a batch-engine run against the type-erased engine's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cbm_closed_forms.hpp"
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/constrained_brownian_model.hpp"
#include "nhdiff/mechanics/simulate.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/stochastic/batch_engine.hpp"
#include "nhdiff/stochastic/schemes.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;
using nhdiff::simd::Batch;

namespace {

// The particle with the fibre coefficient g(x) = x: ż x = f(y) ẋ, so A_F = x
// vanishes on x = 0 (the horizontal lift does not exist there).
struct DegenerateParticle {
  NonholonomicParticleSystem base;
  int dim_q() const { return 3; }
  int dim_base() const { return 2; }
  int dim_group() const { return 1; }
  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    return base.metric<S>(q);
  }
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    Mat<S> A(1, 3);
    A << -base.f(q(1)), S(0.0), q(0);
    return A;
  }
};

template <class Sys>
void expect_model_equals_scalar_route(const Sys& sys, double box, std::uint64_t seed) {
  const auto sde = constrained_brownian_sde(sys);
  const ConstrainedBrownianModel<Sys> m{sys};
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-box, box);
  const int n = sys.dim_q();
  double worst_a = 0, worst_b = 0;
  for (int k = 0; k < 40; ++k) {
    VecX q(n);
    for (int i = 0; i < n; ++i) q(i) = U(g);
    const VecX a_ref = sde.drift(0.0, q);
    const MatX B_ref = sde.noise(0.0, q);
    const VecX a = m.drift(0.0, q);
    const MatX B = m.noise(0.0, q);
    worst_a =
        std::max(worst_a, (a - a_ref).cwiseAbs().maxCoeff() / (1 + a_ref.cwiseAbs().maxCoeff()));
    worst_b =
        std::max(worst_b, (B - B_ref).cwiseAbs().maxCoeff() / (1 + B_ref.cwiseAbs().maxCoeff()));
  }
  ASSERT_TRUE(std::isfinite(worst_a) && std::isfinite(worst_b));
  // Two routes through different elimination orders and the Koszul
  // formula instead of Christoffel symbols: rounding of O(100) operations
  // on O(1) entries, 1e-12.
  EXPECT_LT(worst_a, 1e-12);
  EXPECT_LT(worst_b, 1e-12);
}

}  // namespace

static_assert(stochastic::SdeModel<ConstrainedBrownianModel<RobotSystem>>);
static_assert(stochastic::BatchSdeModel<ConstrainedBrownianModel<RobotSystem, 5, 2>>);

TEST(ConstrainedBrownianModel, EqualsTheScalarRouteForTheParticleAndTheRobot) {
  NonholonomicParticleSystem particle;
  particle.a = 0.7;
  particle.eps = 0.4;
  expect_model_equals_scalar_route(particle, 2.0, 1);
  expect_model_equals_scalar_route(RobotSystem{RobotParams{}}, 3.0, 2);
  RobotParams p;
  p.l = 0.25;
  p.m0 = 1.3;
  p.c = 0.35;
  expect_model_equals_scalar_route(RobotSystem{p}, 3.0, 3);
}

// Lane l of a batch evaluation equals the double evaluation at lane l's
// point (the transcendental functions differ by an ulp between xsimd and
// libm: 1e-13).
TEST(ConstrainedBrownianModel, EachLaneIsItsOwnScalarEvaluation) {
  constexpr int W = simd::kWidth;
  const ConstrainedBrownianModel<RobotSystem, 5, 2> m{RobotSystem{RobotParams{}}};
  std::mt19937_64 g(4);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  double qs[5][W];
  for (int i = 0; i < 5; ++i)
    for (int l = 0; l < W; ++l) qs[i][l] = U(g);
  Eigen::Matrix<Batch, 5, 1> qb;
  for (int i = 0; i < 5; ++i) qb(i) = Batch::load_unaligned(qs[i]);
  const auto ab = m.drift(0.0, qb);
  const auto Bb = m.noise(0.0, qb);
  for (int l = 0; l < W; ++l) {
    Eigen::Matrix<double, 5, 1> q;
    for (int i = 0; i < 5; ++i) q(i) = qs[i][l];
    const auto a = m.drift(0.0, q);
    const auto B = m.noise(0.0, q);
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(ab(i).get(l), a(i), 1e-13 * (1 + std::abs(a(i)))) << "lane " << l;
      for (int j = 0; j < 2; ++j) EXPECT_NEAR(Bb(i, j).get(l), B(i, j), 1e-13) << "lane " << l;
    }
  }
}

// A lane at a point where the fibre block is singular turns non-finite;
// the others are unaffected.  On the engine that lane's path stops as
// non-finite (p_nonfinite) and the rest of its chunk runs on.
TEST(ConstrainedBrownianModel, ASingularLaneStopsAloneWithItsReason) {
  constexpr int W = simd::kWidth;
  const ConstrainedBrownianModel<DegenerateParticle, 3, 2> m{DegenerateParticle{}};
  double xs[W];
  for (int l = 0; l < W; ++l) xs[l] = l == 0 ? 0.0 : 0.5 + 0.1 * l;
  Eigen::Matrix<Batch, 3, 1> qb;
  qb(0) = Batch::load_unaligned(xs);
  qb(1) = Batch(0.3);
  qb(2) = Batch(0.1);
  const auto Bb = m.noise(0.0, qb);
  const auto ab = m.drift(0.0, qb);
  EXPECT_FALSE(std::isfinite(Bb(2, 0).get(0)) && std::isfinite(ab(2).get(0)));
  for (int l = 1; l < W; ++l) {
    EXPECT_TRUE(std::isfinite(Bb(2, 0).get(l)) && std::isfinite(ab(2).get(l))) << "lane " << l;
  }
  // Started on the singular set, every path stops at its first step, as
  // non-finite; started away from it, (almost) none does in a short run.
  stochastic::BatchOptions o;
  o.paths = 256;
  o.steps = 10;
  o.t_end = 0.01;
  o.block = 64;
  const stochastic::EnsembleResult bad = run_batch_ensemble(m, Eigen::Vector3d(0.0, 0.3, 0.1), o);
  EXPECT_EQ(bad.p_nonfinite(0), 1.0);
  const stochastic::EnsembleResult good = run_batch_ensemble(m, Eigen::Vector3d(2.0, 0.3, 0.1), o);
  EXPECT_EQ(good.p_stopped(0), 0.0);
}

// The batch engine (SIMD lanes) and the type-erased engine on the robot's
// constrained Brownian motion: the same scheme (Euler–Heun) and grid, so
// their means agree in law: within 5 combined standard errors per
// coordinate (independent random streams, no bias term between them).
TEST(ConstrainedBrownianModel, BatchEngineHasTheLawOfTheTypeErasedEngine) {
  const RobotSystem robot{RobotParams{}};
  const ConstrainedBrownianModel<RobotSystem, 5, 2> m{robot};
  stochastic::EnsembleOptions o;
  o.paths = 4000;
  o.steps = 20;
  o.t_end = 1.0;
  o.seed = 6;
  o.threads = 2;
  o.batch = 64;
  const Eigen::Matrix<double, 5, 1> q0 = Eigen::Matrix<double, 5, 1>::Zero();
  const auto b = run_batch_ensemble(m, q0, o, stochastic::BatchScheme::euler_heun);
  const stochastic::System sys = stochastic::erase<false>(constrained_brownian_sde(robot), "robot");
  stochastic::EnsembleOptions oe = o;
  oe.paths = 1000;
  const auto e =
      stochastic::run_ensemble(sys, *stochastic::make_scheme("euler-heun"), VecX(q0), oe);
  for (int c = 0; c < 5; ++c) {
    const double se = std::hypot(b.stderr_(0, c), e.stderr_(0, c));
    ASSERT_TRUE(std::isfinite(se) && se > 0) << c;
    EXPECT_LT(std::abs(b.mean(0, c) - e.mean(0, c)), 5 * se) << "coordinate " << c;
  }
  EXPECT_EQ(b.p_stopped(0), 0.0);
}

// `simulate robot` (and the other built-in Chaplygin systems) runs on the
// batch engine by default, with the law of the type-erased engine (means
// within 5 combined standard errors, same scheme and grid); weak2, which
// the type-erased Chaplygin systems refuse, runs there; results do not
// depend on the thread count.
TEST(ConstrainedBrownianModel, SimulateRunsTheChaplyginSystemsOnTheBatchEngine) {
  for (const char* name : {"robot", "rolling_disk", "random_chaplygin", "particle"}) {
    SimulateRequest q;
    q.system = name;
    q.params = resolve_params(system_registry().at(name), {});
    q.paths = 4000;
    q.steps = 40;
    q.seed = 3;
    q.threads = 2;
    const SimulateRun b = run_simulation(q);
    EXPECT_EQ(b.engine, "batch") << name;
    SimulateRequest qe = q;
    qe.engine = "ensemble";
    qe.paths = 1000;
    const SimulateRun e = run_simulation(qe);
    EXPECT_EQ(e.engine, "ensemble") << name;
    ASSERT_EQ(b.result.mean.cols(), e.result.mean.cols()) << name;
    for (int c = 0; c < b.result.mean.cols(); ++c) {
      const double se = std::hypot(b.result.stderr_(0, c), e.result.stderr_(0, c));
      ASSERT_TRUE(std::isfinite(se)) << name << " " << c;
      EXPECT_LT(std::abs(b.result.mean(0, c) - e.result.mean(0, c)), 5 * se)
          << name << " coordinate " << c;
    }
    SimulateRequest w = q;
    w.scheme = "weak2";
    w.paths = 512;
    EXPECT_EQ(run_simulation(w).engine, "batch") << name;
    SimulateRequest t1 = q, t3 = q;
    t1.paths = t3.paths = 640;
    t1.threads = 1;
    t3.threads = 3;
    EXPECT_EQ(run_simulation(t1).result.mean, run_simulation(t3).result.mean) << name;
  }
}

// bench_cbm's hand-written closed form of the particle's SDE (X_0 = 0,
// X_1 = (1, 0, f)/√(1 + f²), X_2 = e_y) equals the generic model at random
// points, drift and noise (1e-13: a few roundings), so the ratio that
// bench reports compares two codes of one equation.
TEST(ConstrainedBrownianModel, ParticleClosedFormOfTheBenchEqualsTheModel) {
  NonholonomicParticleSystem sys;
  sys.a = 1.0;
  sys.eps = 0.3;
  const ConstrainedBrownianModel<NonholonomicParticleSystem, 3, 2> m{sys};
  const nhdiff::bench::ParticleClosedForm c;
  std::mt19937_64 g(12);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector3d q(U(g), U(g), U(g));
    const auto a = m.drift(0.0, q), ac = c.drift(0.0, q);
    const auto B = m.noise(0.0, q), Bc = c.noise(0.0, q);
    EXPECT_LT((a - ac).cwiseAbs().maxCoeff(), 1e-13) << "drift at " << q.transpose();
    EXPECT_LT((B - Bc).cwiseAbs().maxCoeff(), 1e-13) << "noise at " << q.transpose();
  }
}

// The particle's registry entry: b and the measure from the general
// machinery equal the closed forms of nh_particle.hpp (b = μ0⁻¹β with
// β = −f f′/(1 + f²) dy, μ0 = diag(1 + f², 1); log N = −½ log(1 + f²)) at
// a point away from the axes, for non-default a and ε.
TEST(ConstrainedBrownianModel, ParticleEntryHasTheClosedFormDriftAndDensity) {
  const SystemInfo& info = system_registry().at("particle");
  const ParamMap params = resolve_params(info, {"a=0.7", "eps=0.4"});
  const ParamMap at = {{"x", 0.3}, {"y", -0.8}};
  const DriftResult d = info.drift(params, at);
  const double y = -0.8, f = 0.7 * y + 0.4 * std::sin(y), fp = 0.7 + 0.4 * std::cos(y);
  ASSERT_EQ(d.b.size(), 2);
  EXPECT_NEAR(d.b(0), 0.0, 1e-14);
  EXPECT_NEAR(d.b(1), -f * fp / (1 + f * f), 1e-13);
  EXPECT_NEAR(d.b_from_beta(1), -f * fp / (1 + f * f), 1e-13);
  const MeasureResult m = info.measure(params, {at});
  EXPECT_TRUE(m.preserved_measure);
  ASSERT_TRUE(m.log_density.has_value());
  ASSERT_EQ(m.log_density->size(), 1u);
  EXPECT_NEAR((*m.log_density)[0], -0.5 * std::log(1 + f * f), 1e-12);
}

// The model's coefficients (one frame for drift and noise) equal the
// separate calls bitwise, on lanes and for double.
TEST(ConstrainedBrownianModel, CoefficientsEqualTheSeparateCallsBitwise) {
  const ConstrainedBrownianModel<RobotSystem, 5, 2> m{RobotSystem{RobotParams{}}};
  static_assert(stochastic::HasCoefficients<ConstrainedBrownianModel<RobotSystem, 5, 2>>);
  const Eigen::Matrix<double, 5, 1> q =
      (Eigen::Matrix<double, 5, 1>() << 0.3, -1.2, 0.5, 0.7, 2.1).finished();
  const auto c = m.coefficients(0.0, q);
  EXPECT_EQ(c.drift, m.drift(0.0, q));
  EXPECT_EQ(c.noise, m.noise(0.0, q));
  Eigen::Matrix<Batch, 5, 1> qb;
  for (int i = 0; i < 5; ++i) qb(i) = Batch(q(i));
  const auto cb = m.coefficients(0.0, qb);
  const auto db = m.drift(0.0, qb);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(cb.drift(i).get(0), db(i).get(0));
}
