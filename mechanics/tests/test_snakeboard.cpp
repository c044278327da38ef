// The snakeboard's principal connection (nh_symmetry.hpp) and its SDEs
// (snakeboard_sde.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nhdiff/mechanics/simulate.hpp"
#include "nhdiff/mechanics/simulation.hpp"
#include "nhdiff/mechanics/snakeboard_sde.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/schemes.hpp"

namespace {

using namespace nhdiff;
using namespace nhdiff::mechanics;

struct Point {
  SnakeboardParams p;
  VecX q;
};

Point random_point(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-3.2, 3.2), F(0.5, 2.0);
  Point pt;
  pt.p.m *= F(rng);
  pt.p.Jpsi *= F(rng);
  pt.p.Jtheta *= F(rng);
  pt.p.r *= F(rng);
  pt.q.resize(5);
  do {
    for (int i = 0; i < 5; ++i) pt.q(i) = U(rng);
  } while (snakeboard_singular_distance(pt.q) < 0.1);
  return pt;
}

// The generic lift (minimum-norm KKT solve) is the paper's closed form
// hl(∂φ) = ∂φ, hl(∂ψ) = ∂ψ − Jψ (c/ε) s (Section 5.3, before e:sb_gamma_u).
TEST(SnakeboardConnection, GenericLiftIsThePrintedLift) {
  std::mt19937_64 rng(11);
  for (int k = 0; k < 50; ++k) {
    Point pt = random_point(rng);
    MatX H = nh_horizontal_lift_matrix<double>(SnakeboardSystem{pt.p}, pt.q);
    VecX s = snakeboard_s(pt.p, pt.q);
    const double eps = pt.p.m * (s(2) * s(2) + s(3) * s(3)) + pt.p.K() * s(4) * s(4);
    VecX e0 = VecX::Unit(5, 0), h1 = VecX::Unit(5, 1) - pt.p.Jpsi * s(4) / eps * s;
    EXPECT_LT((H.col(0) - e0).norm(), 1e-12);
    EXPECT_LT((H.col(1) - h1).norm(), 1e-12);
    // The lift is in D.
    EXPECT_LT((snakeboard_forms(pt.p, pt.q) * H).norm(), 1e-12);
  }
}

// A reproduces the generators (A(ξ_Q) = ξ) and kills the horizontal frame.
TEST(SnakeboardConnection, ConnectionFormReproducesGeneratorsAndKillsHorizontalFields) {
  std::mt19937_64 rng(12);
  for (int k = 0; k < 50; ++k) {
    Point pt = random_point(rng);
    SnakeboardSystem sys{pt.p};
    MatX A = nh_connection_matrix<double>(sys, pt.q);
    MatX V = sys.action_generators<double>(pt.q);
    EXPECT_LT((A * V - MatX::Identity(3, 3)).norm(), 1e-12);
    MatX U = snakeboard_frame_printed(pt.p, pt.q);
    EXPECT_LT((A * U.leftCols(2)).norm(), 1e-12);
    // u3 is vertical: (A u3)_Q = u3.
    EXPECT_LT((V * (A * U.col(2)) - U.col(2)).norm(), 1e-12);
  }
}

// The mean generator has the derived closed form σ²/(2ε)[[−c², 0, −c(b − xc)],
// [0, −c², c(a + yc)], [0, 0, 0]] (a mutant with the printed 1/√ε, or without
// the rotation block, fails).
TEST(SnakeboardConnection, MeanGeneratorClosedForm) {
  std::mt19937_64 rng(13);
  for (int k = 0; k < 50; ++k) {
    Point pt = random_point(rng);
    pt.p.sigma = 0.7;
    MatX M = snakeboard_mean_generator(pt.p, 0.3, pt.q);
    VecX s = snakeboard_s(pt.p, pt.q);
    const double a = s(2), b = s(3), c = s(4), x = pt.q(2), y = pt.q(3);
    const double eps = pt.p.m * (a * a + b * b) + pt.p.K() * c * c;
    MatX Mc = MatX::Zero(3, 3);
    Mc(0, 0) = Mc(1, 1) = -c * c;
    Mc(0, 2) = -c * (b - x * c);
    Mc(1, 2) = c * (a + y * c);
    Mc *= 0.49 / (2.0 * eps);
    EXPECT_LT((M - Mc).norm(), 1e-11 * (1.0 + Mc.norm()));
  }
}

// The batch engine's joint state (SnakeboardJointSde, run by e:Z) is the
// erased snakeboard_joint_system: drift, noise and stopping rule at random
// states and times, in double and on SIMD lanes.
TEST(SnakeboardSde, JointStaticSdeEqualsTheErasedJointSystem) {
  SnakeboardParams p;
  p.sigma = 0.4;
  const auto sys = snakeboard_joint_system(p);
  const SnakeboardJointSde m{p};
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    stochastic::StateOf<SnakeboardJointSde, double> x;
    for (int i = 0; i < kSnakeboardJointDim; ++i) x(i) = U(gen);
    const double t = 0.1 * trial;
    VecX a;
    MatX B;
    sys.drift(t, VecX(x), a);
    sys.noise(t, VecX(x), B);
    EXPECT_LT((VecX(m.drift(t, x)) - a).cwiseAbs().maxCoeff(),
              1e-14 * (1 + a.cwiseAbs().maxCoeff()));
    EXPECT_LT((MatX(m.noise(t, x)) - B).cwiseAbs().maxCoeff(),
              1e-14 * (1 + B.cwiseAbs().maxCoeff()));
    EXPECT_EQ(static_cast<bool>(m.in_domain(x)), sys.in_domain(t, VecX(x)));
    stochastic::StateOf<SnakeboardJointSde, simd::Batch> xb;
    for (int i = 0; i < kSnakeboardJointDim; ++i) xb(i) = simd::Batch(x(i));
    const auto ab = m.drift(t, xb);
    for (int i = 0; i < kSnakeboardJointDim; ++i)
      EXPECT_NEAR(ab(i).get(0), a(i), 1e-13 * (1 + std::abs(a(i)))) << "row " << i;
  }
}

// simulate snakeboard runs Γ^u on the batch kernels (SnakeboardGammaSde, the
// functors of snakeboard_gamma_system) for euler-heun, euler-maruyama and
// weak2; the type-erased engine gives the same law for the same scheme and
// grid: means within 5 combined standard errors (no bias term between them).
TEST(SnakeboardSde, SimulateRunsGammaOnTheBatchKernelsWithTheSameLaw) {
  SnakeboardParams p;
  const auto sys = snakeboard_gamma_system(p);
  const SnakeboardGammaSde m{p};
  std::mt19937_64 gen(4);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  for (int trial = 0; trial < 10; ++trial) {
    stochastic::StateOf<SnakeboardGammaSde, double> x;
    for (int i = 0; i < 5; ++i) x(i) = U(gen);
    VecX a;
    MatX B;
    sys.drift(0.2 * trial, VecX(x), a);
    sys.noise(0.2 * trial, VecX(x), B);
    EXPECT_LT((VecX(m.drift(0.2 * trial, x)) - a).cwiseAbs().maxCoeff(),
              1e-14 * (1 + a.cwiseAbs().maxCoeff()));
    EXPECT_LT((MatX(m.noise(0.2 * trial, x)) - B).cwiseAbs().maxCoeff(),
              1e-14 * (1 + B.cwiseAbs().maxCoeff()));
  }
  SimulateRequest q;
  q.system = "snakeboard";
  q.params = resolve_params(system_registry().at("snakeboard"), {});
  q.paths = 8000;
  q.steps = 100;
  q.seed = 3;
  q.threads = 2;
  for (const char* sch : {"euler-heun", "euler-maruyama"}) {
    q.scheme = sch;
    q.engine = "auto";
    const SimulateRun b = run_simulation(q);
    EXPECT_EQ(b.engine, "batch") << sch;
    q.engine = "ensemble";
    const SimulateRun e = run_simulation(q);
    for (int c = 0; c < 5; ++c) {
      const double se = std::hypot(b.result.stderr_(0, c), e.result.stderr_(0, c));
      EXPECT_LT(std::abs(b.result.mean(0, c) - e.result.mean(0, c)), 5 * se)
          << sch << " coord " << c;
    }
  }
  q.scheme = "weak2";  // the erased snakeboard has no AD weak-2 terms; the kernels need none
  q.engine = "auto";
  EXPECT_EQ(run_simulation(q).engine, "batch");
}

// Γ^u and X^h share φ and ψ (same W¹, W²) and Γ^u starts on X^h.
TEST(SnakeboardSde, JointStateSharesTheBaseAndStopsAtTheSingularSet) {
  SnakeboardParams p;
  p.sigma = 0.5;
  auto sys = snakeboard_joint_system(p);
  auto scheme = stochastic::make_scheme("euler-heun");
  stochastic::EnsembleOptions o;
  o.paths = 200;
  o.steps = 40;
  o.t_end = 2.0;
  o.seed = 5;
  o.observe_dim = 3;
  o.observe = [](double, const VecX& x, VecX& y) {
    y.resize(3);
    y << std::abs(x(0) - x(5)) + std::abs(x(1) - x(6)), std::abs(std::cos(x(0))),
        x.allFinite() ? 0.0 : 1.0;
  };
  auto r =
      stochastic::run_ensemble(sys, *scheme, snakeboard_joint_start(snakeboard_default_start()), o);
  // Equal up to the rounding of the two KKT solves (φ-, ψ-rows of hl(U) are
  // 1 to ~1e-16 at different points), accumulated over 40 steps.
  EXPECT_LT(r.mean(0, 0), 1e-13);
  EXPECT_EQ(r.mean(0, 2), 0.0);
  EXPECT_GE(r.mean(0, 1), p.delta);  // survivors are away from cos φ = 0
  // At σ = 0.5 the axle angle reaches the singular set on some paths.
  EXPECT_GT(r.p_stopped(0), 0.0);
  EXPECT_TRUE(std::isfinite(r.p_stopped_stderr(0)));
}

TEST(SnakeboardSde, BadInputIsNamed) {
  SnakeboardParams p;
  p.delta = -0.1;
  try {
    snakeboard_gamma_system(p);
    FAIL() << "delta < 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("delta"), std::string::npos) << e.what();
  }
  try {
    snakeboard_simulation(SnakeboardParams{}, {{"phi", M_PI / 2}});
    FAIL() << "start on the singular set accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("phi"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {
// u3 = s/√ε changes sign across cos φ = 0 while sign(cos φ)·u3 is continuous
// (the statement papers/snakeboard.md makes about the singular set).
TEST(SnakeboardSde, ThirdFrameFieldFlipsSignAcrossTheSingularSet) {
  nhdiff::mechanics::SnakeboardParams p;
  nhdiff::VecX qm(5), qp(5);
  const double d = 1e-6;
  qm << M_PI / 2 - d, 0.2, 0.3, -0.4, 0.7;
  qp = qm;
  qp(0) = M_PI / 2 + d;
  nhdiff::MatX Um = nhdiff::mechanics::snakeboard_frame_printed(p, qm);
  nhdiff::MatX Up = nhdiff::mechanics::snakeboard_frame_printed(p, qp);
  EXPECT_GT((Um.col(2) - Up.col(2)).norm(), 1.0);   // jump of u3
  EXPECT_LT((Um.col(2) + Up.col(2)).norm(), 1e-4);  // sign(cos φ) u3 continuous
  EXPECT_LT((Um.col(1) - Up.col(1)).norm(), 1e-4);  // u2 continuous
}
}  // namespace

namespace {
using namespace nhdiff;
using namespace nhdiff::mechanics;

// The smooth frame and lift equal the printed frame (u3 up to the sign of
// cos φ) and the generic lift off the singular set; the smooth mean
// generator equals the generic one (prop:mean-re with the KKT connection).
TEST(SnakeboardSmooth, SmoothFormsAgreeWithPrintedAndGenericOffTheSingularSet) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> T(0.0, 10.0);
  for (int k = 0; k < 50; ++k) {
    Point pt = random_point(rng);
    pt.p.sigma = 0.4;
    MatX Us = snakeboard_frame_smooth(pt.p, pt.q), Up = snakeboard_frame_printed(pt.p, pt.q);
    const double sg = std::cos(pt.q(0)) > 0 ? 1.0 : -1.0;
    EXPECT_LT((Us.leftCols(2) - Up.leftCols(2)).norm(), 1e-12);
    EXPECT_LT((Us.col(2) - sg * Up.col(2)).norm(), 1e-12);
    const double t = T(rng);
    VecX U = snakeboard_gait_velocity(pt.p, t);
    EXPECT_LT((snakeboard_lift_smooth(pt.p, pt.q, U) -
               nh_horizontal_lift<double>(SnakeboardSystem{pt.p}, pt.q, U))
                  .norm(),
              1e-11);
    EXPECT_LT(
        (snakeboard_mean_generator_smooth(pt.p, pt.q) - snakeboard_mean_generator(pt.p, t, pt.q))
            .norm(),
        1e-11);
  }
}

// delta = 0: the process crosses cos φ = 0 on the smooth frame, no path is
// lost, and the state stays finite; with delta > 0 paths stop.
TEST(SnakeboardSmooth, CrossesTheSingularSetWhenDeltaIsZero) {
  SnakeboardParams p;
  p.sigma = 0.6;
  p.delta = 0.0;
  auto scheme = stochastic::make_scheme("euler-heun");
  stochastic::EnsembleOptions o;
  o.paths = 200;
  o.steps = 100;
  o.t_end = 4.0;
  o.seed = 9;
  o.observe_dim = 2;
  o.observe = [](double, const VecX& x, VecX& y) {
    y.resize(2);
    y << (std::cos(x(0)) < 0 ? 1.0 : 0.0), x.norm();
  };
  auto r =
      stochastic::run_ensemble(snakeboard_gamma_system(p), *scheme, snakeboard_default_start(), o);
  EXPECT_EQ(r.p_stopped(0), 0.0);
  EXPECT_GT(r.mean(0, 0), 0.02);  // a fraction of paths is beyond the set at T
  EXPECT_TRUE(std::isfinite(r.mean(0, 1)));
  p.delta = 0.05;
  auto s =
      stochastic::run_ensemble(snakeboard_gamma_system(p), *scheme, snakeboard_default_start(), o);
  EXPECT_GT(s.p_stopped(0), 0.0);
}
}  // namespace
