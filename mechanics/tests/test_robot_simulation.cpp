// Statistical check of `nhdiff simulate robot`'s model (robot_simulation, the
// Sde of constrained_brownian.hpp) against an independent answer: the damped
// mean of claim sec5:robot-backward-drift (verify/src/claims_robot_drift.cpp),
//     E[x_t] = x0 + ½ (b^h x)(q0) ∫_0^t e^{−σ_θ² s/2} ds   (likewise y),
// with b the convention-free drift of e:AM computed by the Chaplygin model
// (a different code path from the SDE's drift −½ Σ Π∇_{X_a}X_a) and
// σ_θ² = Σ_a (X_a θ)² (constant for the robot).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/simulation.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/schemes.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

TEST(ConstrainedBrownianSde, RobotMeanMatchesDampedFormula) {
  RobotParams p;  // defaults but l = 0.3: three times the default drift, so that
  p.l = 0.3;      // 6000 paths resolve it (J0·m = 0.36 > (m0 l)² = 0.09)
  const std::vector<std::string> coords = robot_coord_names();
  const ParamMap start = {{"psi1", 0.3}, {"psi2", -0.2}, {"theta", 0.4}};
  SimulationSpec spec = robot_simulation(p, coords, start);
  ASSERT_EQ(spec.x0.size(), 5);
  const VecX q0 = spec.x0;

  RobotSystem sys{p};
  auto model = make_robot_model(p);
  const VecX b = model->drift(q0.head(2));
  const VecX v0 = 0.5 * horizontal_lift_matrix(sys, q0) * b;  // ½ b^h(q0)
  const MatX X = constrained_brownian_noise(sys, q0);
  const double sig2 = X.row(4).squaredNorm();  // σ_θ²
  const double T = 1.0;
  const double damp = (1 - std::exp(-0.5 * sig2 * T)) / (0.5 * sig2);
  const double x_ref = q0(2) + damp * v0(2), y_ref = q0(3) + damp * v0(3);
  const double x_undamped = q0(2) + T * v0(2), y_undamped = q0(3) + T * v0(3);

  // Euler–Heun (weak order 1), 6000 paths, seed 2026, 1 thread; coarse
  // (N = 10) and fine (2N = 20) steps (≈ 4 s).  Bias budget: the Heun bias is
  // O(h), so |fine − exact| ≲ |coarse − fine|; the two runs use different
  // increments, so the measured difference carries their noise, and we add
  // 2·sqrt(se_c² + se_f²) to it.  Rule: |fine − ref| ≤ k·se_f + bias with
  // k = 4 (two components: false-alarm probability ≈ 1e-4).
  auto scheme = stochastic::make_scheme("euler-heun");
  auto run = [&](int steps) {
    stochastic::EnsembleOptions o;
    o.paths = 6000;
    o.steps = steps;
    o.t_end = T;
    o.seed = 2026;
    o.threads = 1;
    return stochastic::run_ensemble(spec.system, *scheme, spec.x0, o);
  };
  const auto coarse = run(10), fine = run(20);
  for (int c : {2, 3}) {
    const double ref = c == 2 ? x_ref : y_ref;
    const double und = c == 2 ? x_undamped : y_undamped;
    const double mf = fine.mean(0, c), mc = coarse.mean(0, c);
    const double sef = fine.stderr_(0, c), sec = coarse.stderr_(0, c);
    ASSERT_TRUE(std::isfinite(mf) && std::isfinite(mc) && std::isfinite(sef) && sef > 0);
    const double bias = std::abs(mc - mf) + 2 * std::sqrt(sec * sec + sef * sef);
    const double band = 4 * sef + bias;
    EXPECT_LE(std::abs(mf - ref), band)
        << coords[c] << ": fine " << mf << " ± " << sef << ", coarse " << mc << ", damped formula "
        << ref << ", undamped " << und << ", sigma_theta^2 " << sig2;
    std::printf("%s: MC %.6f ± %.2e (coarse %.6f), damped %.6f, undamped %.6f, band %.2e\n",
                coords[c].c_str(), mf, sef, mc, ref, und, band);
    // Power: the undamped law (E q_t = lifted integral curve of ½b, the
    // paper's printed statement) and the drift-free answer (x0) are both
    // rejected (by more than one, resp. two bands), so the test sees the
    // drift and its size.  (Only x: y's signal is ~sin 0.4 smaller.)
    if (c == 2) {
      EXPECT_GT(std::abs(mf - und), band) << "undamped law not rejected";
      EXPECT_GT(std::abs(mf - q0(c)), 2 * band) << "drift-free answer not rejected";
    }
  }
  // ψ¹, ψ²: ½ b^h ψ = ½ b is constant (μ0 is constant for the robot), so
  // E ψ_T = ψ0 + ½ b T exactly.
  for (int c : {0, 1}) {
    const double bias = std::abs(coarse.mean(0, c) - fine.mean(0, c)) +
                        2 * std::hypot(coarse.stderr_(0, c), fine.stderr_(0, c));
    EXPECT_LE(std::abs(fine.mean(0, c) - (q0(c) + v0(c) * T)), 4 * fine.stderr_(0, c) + bias)
        << coords[c] << " " << fine.mean(0, c) << " vs " << q0(c) + v0(c) * T;
  }
  // θ is exactly additive Brownian with zero drift: E θ_T = θ0.
  EXPECT_LE(std::abs(fine.mean(0, 4) - q0(4)), 4 * fine.stderr_(0, 4) + 1e-12);
}

// mechanics::robot_mean_law (the laws plotted by `nhdiff report`'s robot
// figure and checked by sec5:robot-backward-drift) against the pieces above:
// ½ b^h(q0) from the Chaplygin model's b, and the SDE's own drift.  Σ_a X_a X_a q
// = 0 for the robot (the claim's identity), so the Stratonovich drift
// −½ Σ Π∇_{X_a}X_a is also the Itô drift and must equal ½ b^h; agreement to
// 1e-12 is rounding of O(10²) flops on O(1) entries (AD Christoffel symbols).
TEST(RobotMeanLaw, MatchesModelDriftAndSdeDrift) {
  const RobotParams p;
  VecX q0(5);
  q0 << 0.3, -0.2, 0.1, -0.05, 0.4;
  const RobotMeanLaw law = robot_mean_law(p, q0);
  RobotSystem sys{p};
  const VecX b = make_robot_model(p)->drift(q0.head(2));
  const VecX v0 = 0.5 * horizontal_lift_matrix(sys, q0) * b;
  EXPECT_LT((law.half_bh - v0).norm(), 1e-14);
  EXPECT_LT((constrained_brownian_drift(sys, q0) - law.half_bh).norm(), 1e-12);
  EXPECT_NEAR(law.sigma_theta2, constrained_brownian_noise(sys, q0).row(4).squaredNorm(), 1e-14);
  // Both laws start at q0 with slope ½ b^h(q0); ψ, θ are linear in both; x, y
  // of the derived law: x0 + v (1 − e^{−σ²t/2})/(σ²/2) here (½ b^h θ = 0),
  // evaluated in closed form both sides: rounding only.
  const double s2 = law.sigma_theta2;
  ASSERT_NEAR(law.half_bh(4), 0.0, 1e-12);  // b1 = b2 for the symmetric robot: θ has no drift
  for (double t : {0.0, 1e-6, 0.3, 2.0, 40.0}) {
    const VecX d = law.derived(t), pr = law.printed(t);
    const double damp =
        t < 1e-3 ? t * (1 - s2 * t / 4) : (1 - std::exp(-0.5 * s2 * t)) / (0.5 * s2);
    EXPECT_NEAR(d(2), q0(2) + damp * v0(2), 1e-13) << "t = " << t;
    EXPECT_NEAR(d(3), q0(3) + damp * v0(3), 1e-13) << "t = " << t;
    EXPECT_NEAR(pr(2), q0(2) + t * v0(2), 1e-13 * (1 + t)) << "t = " << t;
    for (int i : {0, 1, 4}) EXPECT_NEAR(d(i), q0(i) + t * v0(i), 1e-13 * (1 + t));
  }
  EXPECT_THROW(law.derived(-1.0), InputError);
  EXPECT_THROW(robot_mean_law(p, VecX::Zero(4)), InputError);
}
