// The Chaplygin diffusion on M, the horizontal lift of a base SDE and the
// controlled constrained Brownian motion as Sde values (chaplygin_sde.hpp).
#include <gtest/gtest.h>

#include <random>

#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/mechanics/chaplygin_sde.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/reduction.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

namespace {
RobotSystem robot() {
  RobotParams p;
  p.l = 0.3;  // l ≠ 0: curvature, β and b are non-zero
  return RobotSystem{p};
}
// Generator of a Stratonovich Sde at x on a test function f, by AD:
// A f = X_0 f + ½ Σ X_a X_a f.
template <class Sde, class F>
double generator(const Sde& sde, const F& f, const VecX& x) {
  auto fields = [&](const auto& y) {
    using S = typename std::decay_t<decltype(y)>::Scalar;
    const S t(0.0);
    Mat<S> M(sde.dim, sde.noise_dim + 1);
    M.col(0) = sde.drift(t, Vec<S>(y));
    M.rightCols(sde.noise_dim) = sde.noise(t, Vec<S>(y));
    return M;
  };
  return stochastic::generator_apply(fields, sde.noise_dim, f, x);
}
}  // namespace

TEST(ChaplyginSde, DiffusionOnMHasGeneratorHalfLaplacianPlusHalfB) {
  // ½Δ^{μ0} f + ½ b·df (Laplace–Beltrami by AD of μ0) against the Sde's
  // generator at random points and test functions, on the particle
  // ż = f(y)ẋ (μ0 = (1 + f²)dx² + dy² is not flat, b ≠ 0; the robot's μ0 is
  // constant, where the frame correction vanishes).  Kills: the frame
  // correction −½Σ∇u_a u_a dropped (its size is checked to be visible).
  const NonholonomicParticleSystem sys{1.0, 0.5};
  const VecX f0 = VecX::Zero(1);
  const auto sde = chaplygin_diffusion_sde(sys);
  ReducedMetric<NonholonomicParticleSystem> g0{sys, f0};
  std::mt19937_64 rng(11);
  for (int r = 0; r < 5; ++r) {
    const VecX x = geometry::random_point(2, rng, 1.5);
    const VecX w = geometry::random_vector(2, rng);
    auto f = [&](const auto& p) {
      using std::sin;
      using S = typename std::decay_t<decltype(p)>::Scalar;
      return S(sin(p(0) * w(0) + 0.3) + p(1) * p(1) * w(1) + p(0) * p(1));
    };
    const VecX b = reduced_drift<double>(sys, f0, x, ReducedDrift::from_beta);
    const double expect =
        0.5 * geometry::laplace_beltrami(g0, f, x) + 0.5 * b.dot(ad::gradient(f, x));
    const double got = generator(sde, f, x);
    EXPECT_NEAR(got, expect, 1e-10 * (1 + std::abs(expect))) << r;
    const VecX corr = sde.drift(0.0, x) - 0.5 * b;
    EXPECT_GT(corr.norm(), 1e-3) << "the frame correction must be visible at x";
  }
}

TEST(ChaplyginSde, LiftOfTheChaplyginDiffusionIsConstrainedBrownianMotion) {
  // thm:chap-diff read on Q: constrained Brownian motion (drift −½ΣΠ∇_{X_a}X_a
  // from Π and the Levi-Civita connection of μ) is the horizontal lift of the
  // diffusion ½Δ^{μ0} + ½b with b = μ0⁻¹β from the curvature (e:beta2).  The
  // noise fields agree by construction (hl of the same frame); the drifts
  // come from independent formulas.  Power: with −b the drifts differ.
  const RobotSystem sys = robot();
  const auto lifted = horizontal_lift_sde(sys, chaplygin_diffusion_sde(sys));
  const auto cbm = constrained_brownian_sde(sys);
  std::mt19937_64 rng(5);
  for (int r = 0; r < 6; ++r) {
    const VecX q = geometry::random_point(5, rng, 1.5);
    const VecX d_lift = lifted.drift(0.0, q), d_cbm = cbm.drift(0.0, q);
    EXPECT_LT((d_lift - d_cbm).norm(), 1e-11 * (1 + d_cbm.norm())) << r;
    EXPECT_LT((lifted.noise(0.0, q) - cbm.noise(0.0, q)).norm(), 1e-12);
    // −b: the lift of ½Δ − ½b
    const VecX b =
        reduced_drift<double>(sys, VecX::Zero(3), VecX(q.head(2)), ReducedDrift::from_beta);
    const VecX flipped = d_lift - horizontal_lift_matrix<double>(sys, q) * b;
    EXPECT_GT((flipped - d_cbm).norm(), 1e-3) << r;
  }
  // Both drift forms of b give the same process (lem:b).
  const auto conv = chaplygin_diffusion_sde(sys, ReducedDrift::convention_free);
  const auto beta = chaplygin_diffusion_sde(sys);
  VecX x(2);
  x << 0.4, -1.1;
  EXPECT_LT((conv.drift(0.0, x) - beta.drift(0.0, x)).norm(), 1e-11);
}

TEST(ChaplyginSde, ControlsEnterAsTheirHorizontalLift) {
  const RobotSystem sys = robot();
  auto u = [](const auto& t) {
    using S = std::decay_t<decltype(t)>;
    using std::sin;
    Vec<S> v(2);
    v << S(0.5) * sin(t), S(-0.2) + S(0.0) * t;
    return v;
  };
  const auto ctl = controlled_constrained_brownian_sde(sys, u);
  const auto cbm = constrained_brownian_sde(sys);
  VecX q(5);
  q << 0.1, 0.7, -0.3, 0.2, 1.0;
  const double t = 0.8;
  const VecX expect = cbm.drift(t, q) + horizontal_lift_matrix<double>(sys, q) * u(t);
  EXPECT_LT((ctl.drift(t, q) - expect).norm(), 1e-14);
}

TEST(ChaplyginSde, RefusesAnItoBaseAndAWrongDimension) {
  const RobotSystem sys = robot();
  auto ito = chaplygin_diffusion_sde(sys);
  ito.calculus = stochastic::Calculus::ito;
  EXPECT_THROW(horizontal_lift_sde(sys, ito), InputError);
  auto wrong = chaplygin_diffusion_sde(sys);
  wrong.dim = 3;
  EXPECT_THROW(horizontal_lift_sde(sys, wrong), InputError);
  EXPECT_THROW(chaplygin_diffusion_sde(sys, ReducedDrift::from_beta, VecX::Zero(2)), InputError);
}
