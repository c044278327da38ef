// Planning under noise for the wheels (wheels_plan.hpp, `nhdiff plan wheels`).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/mechanics/wheels_plan.hpp"
#include "nhdiff/stochastic/ensemble.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

namespace {
// Worst of |x| over a list, NaN sticking (a NaN residual fails every check).
struct Worst {
  double v = 0.0;
  void add(double x) {
    if (!std::isnan(v) && !(x <= v)) v = x;
  }
};

// A small plan (10 pieces, 80 Simpson intervals) keeps the test at a second.
WheelsPlanOptions small_options() {
  WheelsPlanOptions o;
  o.segments = 10;
  o.cost_intervals = 80;
  return o;
}
}  // namespace

TEST(WheelsPlan, ControlledMeanEqualsWheelsMeanForThePaperControl) {
  // The closed mean equation of the controlled model, evaluated for the
  // paper's control written as wheel speeds, against the existing
  // wheels_mean (different panels, 20-point rule): both quadratures are
  // exact far below rounding, so the gap is rounding of sums of ≤ ~10³
  // terms of size ≤ 0.05 with partial sums ≤ 3: ≤ 10³ · 3 · 1.1e-16 ≈ 4e-13.
  const WheelsParams p;
  const WheelControl u = wheels_paper_control(p);
  const double t1 = wheels_t1(), T = wheels_T();
  const std::vector<double> times = {0.0, 0.1, 0.5, 1.0, t1, 1.5, 2.0, 3.0, 4.5, T, T + 0.7, 0.3};
  const std::vector<WheelsMean> m = wheels_controlled_mean(p, u, times);
  Worst gap, gap_theta;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const WheelsMean w = wheels_mean(p, times[i]);
    gap.add(std::abs(m[i].x - w.x));
    gap.add(std::abs(m[i].y - w.y));
    // Θ exact for piecewise-linear ω: rounding of O(20) only.
    gap_theta.add(
        std::abs(wheels_controlled_theta_mean(p, u, times[i]) - wheels_theta_mean(times[i])));
  }
  EXPECT_LE(gap.v, 4e-13);
  EXPECT_LE(gap_theta.v, 1e-13);
  // The wheel speeds are the paper's: λ(ρ ± c)/R, with the jump at t1.
  EXPECT_NEAR(u.u1(0.5), wheels_lambda(0.5) * (p.rho + p.c) / p.R, 1e-14);
  EXPECT_NEAR(u.u2(t1), wheels_lambda(t1) * (p.rho - p.c) / p.R, 1e-14);
  EXPECT_EQ(u.u1(T + 1), 0.0);
  // Another parameter set (κ > 0, other radius).
  WheelsParams q;
  q.rho = 0.6, q.D1 = 0.3, q.D2 = 0.9, q.R = 0.2, q.c = 0.15;
  const std::vector<WheelsMean> mq = wheels_controlled_mean(q, wheels_paper_control(q), times);
  Worst gq;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const WheelsMean w = wheels_mean(q, times[i]);
    gq.add(std::abs(mq[i].x - w.x) + std::abs(mq[i].y - w.y));
  }
  EXPECT_LE(gq.v, 4e-13);
}

TEST(WheelsPlan, ControlledSystemIsTheWheelsModelAndItsItoCorrectionIsControlFree) {
  const WheelsParams p;
  // (a) with the paper's control the controlled System is wheels_system:
  // same drift and noise (identical arithmetic up to the order of the
  // sums: rounding of O(10) numbers, 1e-13).
  const stochastic::System paper = wheels_system(p);
  const stochastic::System ctl = wheels_controlled_system(p, wheels_paper_control(p));
  // (b) for an arbitrary control: Itô correction ½ Σ D_k (Dξ_k) ξ_k by AD =
  // (0, 0, κ sin θ, −κ cos θ, 0), θ-row of the drift = ω(t), θ-row of the
  // noise constant (the three facts the closed mean equation uses).
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> U(-4, 4), Ut(0, 6.5), Uu(-20, 20);
  std::vector<double> knots = {0.0, 1.0, 2.5, 4.0, wheels_T()}, a(5), b(5);
  for (int k = 0; k < 5; ++k) a[k] = Uu(g), b[k] = Uu(g);
  const WheelControl rnd = wheels_continuous_control(knots, a, b);
  const stochastic::System sys = wheels_controlled_system(p, rnd);
  const double kappa = wheels_kappa(p);
  Worst same, corr, rows;
  VecX x(5), d1(5), d2(5), c(5);
  MatX B1(5, 2), B2(5, 2);
  for (int n = 0; n < 50; ++n) {
    for (int i = 0; i < 5; ++i) x(i) = U(g);
    const double t = Ut(g);
    paper.drift(t, x, d1);
    ctl.drift(t, x, d2);
    paper.noise(t, x, B1);
    ctl.noise(t, x, B2);
    same.add((d1 - d2).cwiseAbs().maxCoeff());
    same.add((B1 - B2).cwiseAbs().maxCoeff());
    sys.correction(t, x, c);
    VecX want = VecX::Zero(5);
    want(2) = kappa * std::sin(x(4));
    want(3) = -kappa * std::cos(x(4));
    corr.add((c - want).cwiseAbs().maxCoeff());
    sys.drift(t, x, d2);
    sys.noise(t, x, B2);
    const double omega = 0.5 * p.R / p.c * (rnd.u1(t) - rnd.u2(t));
    rows.add(std::abs(d2(4) - omega));  // |ω| ≤ 60: rounding 1e-13
    rows.add(std::abs(B2(4, 0) + std::sqrt(p.D1) * p.R / (2 * p.c)));
    rows.add(std::abs(B2(4, 1) - std::sqrt(p.D2) * p.R / (2 * p.c)));
  }
  EXPECT_LE(same.v, 1e-13);
  EXPECT_LE(corr.v, 1e-14);  // products of O(1) entries, κ = −0.045
  EXPECT_LE(rows.v, 1e-13);
}

TEST(WheelsPlan, OptimiserImprovesTheCostAndRespectsTheBound) {
  const WheelsParams p;
  const WheelsPlanOptions o = small_options();
  const WheelsPlan plan = wheels_plan(p, o);
  ASSERT_EQ(plan.u1.size(), 11u);
  // rms_before is the paper's control; rms_initial the start (the paper's
  // control sampled on the knots, here inside the bound).
  EXPECT_NEAR(plan.rms_before, plan.rms_initial, 0.05);
  // The improvement is ≈ 0.25 (1.13 → 0.88 at these data); demand 0.15.
  EXPECT_LT(plan.rms_after, plan.rms_initial - 0.15) << plan.termination;
  EXPECT_LT(plan.rms_after, plan.rms_before - 0.15);
  // The reported RMS is that of the planned mean path.
  EXPECT_NEAR(plan.rms_after, wheels_plan_rms(plan, plan.planned_mean(plan.times)), 1e-14);
  // The bound: Ceres keeps the knot values in [−max, max] exactly, and the
  // piecewise-linear speeds stay in the hull of the knot values.
  Worst over;
  for (int i = 0; i <= 4000; ++i) {
    const double t = wheels_T() * i / 4000;
    over.add(std::abs(plan.control.u1(t)) - o.max_speed);
    over.add(std::abs(plan.control.u2(t)) - o.max_speed);
  }
  EXPECT_LE(over.v, 0.0);
  EXPECT_LE(plan.max_abs_speed, o.max_speed);
  // The bound binds (exact tracking needs ≥ 1e5 rad/s): some knot at it.
  EXPECT_DOUBLE_EQ(plan.max_abs_speed, o.max_speed);
  EXPECT_GT(wheels_exact_tracking_speed(p), 1e5);
  // λ and σ are v/ρ and ω − λ.
  EXPECT_NEAR(plan.lambda[3], 0.5 * p.R * (plan.u1[3] + plan.u2[3]) / p.rho, 1e-14);
}

TEST(WheelsPlan, MonteCarloOfThePlannedControlAgreesWithItsMean) {
  const WheelsParams p;
  const WheelsPlan plan = wheels_plan(p, small_options());
  // 3000 paths at 240 and 480 steps (≈ 2e6 path-steps, a second or two),
  // seeds fixed.  Bias budget of the fine run by step halving (Euler–Heun is
  // weak order 1: fine bias ≈ coarse − fine, bounded by its size plus two of
  // its standard errors); rule |fine − planned| ≤ k se + bias with k = 4.5
  // over 160 comparisons: P(a false alarm) ≈ 160 · 6.8e-6 ≈ 1e-3.
  const WheelsMonteCarlo fine = wheels_plan_monte_carlo(plan, plan.control, 3000, 480, 11);
  const WheelsMonteCarlo coarse = wheels_plan_monte_carlo(plan, plan.control, 3000, 240, 12);
  const std::vector<WheelsMean> want = plan.planned_mean(plan.times);
  Worst ratio;
  double max_bias = 0.0;
  for (std::size_t j = 1; j < plan.times.size(); ++j) {
    const double e[2] = {fine.mean[j].x, fine.mean[j].y},
                 c[2] = {coarse.mean[j].x, coarse.mean[j].y};
    const double se[2] = {fine.stderr_[j].x, fine.stderr_[j].y};
    const double sc[2] = {coarse.stderr_[j].x, coarse.stderr_[j].y};
    const double w[2] = {want[j].x, want[j].y};
    for (int k = 0; k < 2; ++k) {
      const double bias = std::abs(c[k] - e[k]) + 2.0 * std::hypot(se[k], sc[k]);
      max_bias = std::max(max_bias, bias);
      ratio.add(std::abs(e[k] - w[k]) / (4.5 * se[k] + bias));
      EXPECT_GT(se[k], 0.0);
    }
  }
  EXPECT_LE(ratio.v, 1.0) << "max bias budget " << max_bias;
  // Power: the same rule rejects the mean of the planned control in a model
  // with half the wheel noise (D1/2, D2/2: a and κ halved) by more than
  // twice the band somewhere.
  WheelsParams half = p;
  half.D1 *= 0.5, half.D2 *= 0.5;
  const std::vector<WheelsMean> alt = wheels_controlled_mean(half, plan.control, plan.times);
  double power = 0.0;
  for (std::size_t j = 1; j < plan.times.size(); ++j) {
    const double e[2] = {fine.mean[j].x, fine.mean[j].y},
                 c[2] = {coarse.mean[j].x, coarse.mean[j].y};
    const double se[2] = {fine.stderr_[j].x, fine.stderr_[j].y};
    const double sc[2] = {coarse.stderr_[j].x, coarse.stderr_[j].y};
    const double w[2] = {alt[j].x, alt[j].y};
    for (int k = 0; k < 2; ++k) {
      const double bias = std::abs(c[k] - e[k]) + 2.0 * std::hypot(se[k], sc[k]);
      power = std::max(power, std::abs(e[k] - w[k]) / (4.5 * se[k] + bias));
    }
  }
  EXPECT_GT(power, 2.0);
  // The planned control beats the paper's in the Monte Carlo too, by far
  // more than its error: rms_before − rms_MC > 5 stderr + the bias budget
  // of the RMS (step halving as above; the two runs are independent).
  const double rms_bias =
      std::abs(coarse.rms - fine.rms) + 2.0 * std::hypot(fine.stderr, coarse.stderr);
  EXPECT_GT(plan.rms_before - fine.rms, 5.0 * fine.stderr + rms_bias)
      << "MC rms " << fine.rms << " +- " << fine.stderr << " (coarse " << coarse.rms
      << "), planned " << plan.rms_after << ", before " << plan.rms_before;
  // The RMS of the Monte Carlo mean, less its sampling-noise excess,
  // agrees with the planned RMS within 4.5 standard errors + the budget.
  EXPECT_NEAR(fine.rms_debiased, std::sqrt(fine.rms * fine.rms - fine.noise_bias), 1e-15);
  EXPECT_LE(std::abs(fine.rms_debiased - plan.rms_after), 4.5 * fine.stderr + rms_bias)
      << fine.rms_debiased << " vs " << plan.rms_after;
  EXPECT_GT(fine.stderr, 0.0);
  EXPECT_EQ(fine.paths, 3000);
}

TEST(WheelsPlan, SimpsonRmsIsConvergedAtTheDefaultGrid) {
  // The RMS over t by Simpson on 240 intervals (the default) against 960:
  // the paper's mean has a kink at t1 (λ jumps) and the nominal path too,
  // so Simpson is O(h²) there, h = T/240 ≈ 0.025: the gap is ≲ h² · O(1)
  // ≈ 6e-4 at worst; measured 1.8e-6 (the kink is one of 240 intervals).
  // Demand 1e-5 (the RMS is reported to 3 digits).  max_iterations = 0: no
  // solve, the start only.
  WheelsPlanOptions a, b;
  a.max_iterations = b.max_iterations = 0;
  b.cost_intervals = 960;
  const WheelsPlan pa = wheels_plan(WheelsParams{}, a), pb = wheels_plan(WheelsParams{}, b);
  EXPECT_NEAR(pa.rms_before, pb.rms_before, 1e-5);
  EXPECT_NEAR(pa.rms_initial, pb.rms_initial, 1e-5);
}

TEST(WheelsPlan, BadParametersAreNamed) {
  WheelsPlanOptions o = small_options();
  o.max_speed = -1.0;
  try {
    wheels_plan(WheelsParams{}, o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_speed"), std::string::npos) << e.what();
  }
  WheelsParams p;
  p.c = 0.0;
  try {
    wheels_plan(p, small_options());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(" c "), std::string::npos) << e.what();
  }
  o = small_options();
  o.cost_intervals = 75;
  EXPECT_THROW(wheels_plan(WheelsParams{}, o), InputError);
  EXPECT_THROW(wheels_controlled_mean(WheelsParams{}, wheels_paper_control(WheelsParams{}), {-1.0}),
               InputError);
  // The registry hook validates the same way.
  const SystemInfo& w = system_registry().at("wheels");
  ASSERT_TRUE(w.plan);
  EXPECT_EQ(capabilities(w), (std::vector<std::string>{"simulate", "plan"}));
  ParamMap bad = {{"rho", 1.0}, {"D1", 1.2}, {"D2", 0.8},
                  {"R", 0.3},   {"c", 0.1},  {"max_speed", 0.0}};
  EXPECT_THROW(w.plan(bad, PlanOptions{}), InputError);
}
