// The noisy wheels of Section 5.2 as simulated by `nhdiff simulate wheels`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/wheels.hpp"
#include "nhdiff/stochastic/ensemble.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;
using namespace nhdiff::stochastic;

namespace {
ParamMap defaults() { return {{"rho", 1.0}, {"D1", 1.2}, {"D2", 0.8}, {"R", 0.3}, {"c", 0.1}}; }
}  // namespace

TEST(Wheels, FieldsAreTheConstraintDistributionAndNoiseIsNonCommutative) {
  // ξ1, ξ2 (from robot.hpp) span ker A of Section 5.1 and [ξ1, ξ2] ≠ 0.
  RobotParams rp;
  rp.R = 0.3;
  rp.c = 0.1;
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> U(-3, 3);
  double worst = 0, bracket = 0;
  for (int n = 0; n < 100; ++n) {
    VecX q(5);
    for (int i = 0; i < 5; ++i) q(i) = U(g);
    MatX A = robot_connection(rp, q);
    worst = std::max(worst, (A * robot_xi1(rp, q)).norm() + (A * robot_xi2(rp, q)).norm());
    auto x1 = [&](const auto& t, const auto& y) {
      (void)t;
      return robot_xi1(rp, y);
    };
    auto x2 = [&](const auto& t, const auto& y) {
      (void)t;
      return robot_xi2(rp, y);
    };
    bracket = std::max(bracket, lie_bracket(x1, x2, 0.0, q).norm());
  }
  EXPECT_LT(worst, 1e-14);  // exact cancellations up to rounding of O(1) terms
  EXPECT_GT(bracket, 0.1);  // |[ξ1, ξ2]| = R²/(2c)·|(−sinθ, cosθ)| = 0.45
  SimulationSpec s = wheels_simulation(defaults());
  EXPECT_EQ(s.system.noise_class, NoiseClass::general);
  EXPECT_THROW(make_scheme("milstein")->check(s.system), InputError);
  EXPECT_THROW(make_scheme("srk15")->check(s.system), InputError);
  // grid contains t1 = √(π/2) (λ jumps from 2t1 to 2 there)
  auto grid = make_grid(0.0, s.t_end, 100, s.system.breakpoints);
  bool has = false;
  for (double t : grid) has = has || t == wheels_t1();
  EXPECT_TRUE(has);
  EXPECT_NEAR(wheels_lambda(wheels_t1() - 1e-12), 2 * wheels_t1(), 1e-9);
  EXPECT_EQ(wheels_lambda(wheels_t1()), 2.0);
}

TEST(Wheels, ThetaIsExactlyGaussian) {
  // The θ-row of the drift is −λ((ρ+c)/R·(−R/2c) + (ρ−c)/R·(R/2c)) = λ(t) and of
  // the noise (−√D1, √D2)·R/(2c): both independent of the state.  Hence
  //   θ_t = π/2 + ∫_0^t λ + (R/2c)(√D2 W²_t − √D1 W¹_t),
  // Gaussian with mean θ(t) (the paper's θ(t)) and variance (D1+D2)R²t/(4c²).
  // Euler–Heun integrates the piecewise-linear λ exactly by the trapezoid rule
  // (the grid contains t1 and end stages use left limits) and adds the
  // increments exactly, so no discretisation bias: pure Monte Carlo error.
  SimulationSpec s = wheels_simulation(defaults());
  EnsembleOptions o;
  o.paths = 20000;
  o.steps = 120;
  o.t_end = s.t_end;
  o.times = {0.5, wheels_t1(), 3.0, s.t_end};
  o.seed = 77;
  o.threads = 2;
  auto r = run_ensemble(s.system, *make_scheme("euler-heun"), s.x0, o);
  WheelsParams p;
  for (std::size_t i = 0; i < o.times.size(); ++i) {
    const double t = o.times[i];
    const double mean = wheels_theta_mean(t), var = wheels_theta_variance(p, t);
    // 4.5 standard errors (Bonferroni over 8 comparisons at ≈ 7e-6 each).
    EXPECT_NEAR(r.mean(i, 4), mean, 4.5 * std::sqrt(var / o.paths)) << "t=" << t;
    // sample variance of a Gaussian: sd = var·sqrt(2/(M−1))
    EXPECT_NEAR(r.cov[i](4, 4), var, 4.5 * var * std::sqrt(2.0 / (o.paths - 1))) << "t=" << t;
  }
  EXPECT_NEAR(wheels_theta_mean(s.t_end), 2.5 * M_PI, 1e-12);  // one full turn
  // power: the wrong variance (D1+D2)R²t/(8c²) is rejected at T
  const double wrong = 0.5 * wheels_theta_variance(p, s.t_end);
  EXPECT_GT(std::abs(r.cov[3](4, 4) - wrong),
            20 * wheels_theta_variance(p, s.t_end) * std::sqrt(2.0 / (o.paths - 1)));
}

TEST(Wheels, MeanMatchesSymbolicAnchor) {
  // wheels_mean (Gauss–Legendre quadrature of the derived 1-D integral)
  // against verify/symbolic/wheels_mean.py, which evaluates the erf closed
  // form at 30 digits and cross-checks it with mpmath quadrature
  // (out/wheels_mean.json).  Values are O(1); the quadrature is accurate to
  // ~1e-15 and the sum of ≤ 30 panels rounds to a few 1e-16: 2e-14.
  const std::string path = std::string(NHDIFF_SYMBOLIC_DIR) + "/wheels_mean.json";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot open " << path;
  const auto J = nlohmann::json::parse(in);
  EXPECT_NEAR(J.at("numbers").at("t1").get<double>(), wheels_t1(), 1e-15);
  EXPECT_NEAR(J.at("numbers").at("T").get<double>(), wheels_T(), 1e-15);
  int n = 0;
  for (const char* set : {"paper_data", "other_data"}) {
    const auto& d = J.at("numbers").at(set);
    WheelsParams p;
    p.rho = d.at("params").at("rho").get<double>();
    p.D1 = d.at("params").at("D1").get<double>();
    p.D2 = d.at("params").at("D2").get<double>();
    p.R = d.at("params").at("R").get<double>();
    p.c = d.at("params").at("c").get<double>();
    EXPECT_NEAR(wheels_kappa(p), d.at("kappa").get<double>(), 1e-16);
    for (const auto& row : d.at("rows")) {
      const double t = row.at("t").get<double>();
      WheelsMean m = wheels_mean(p, t);
      ASSERT_TRUE(std::isfinite(m.x) && std::isfinite(m.y));
      EXPECT_NEAR(m.x, row.at("derived").at(0).get<double>(), 2e-14) << set << " t=" << t;
      EXPECT_NEAR(m.y, row.at("derived").at(1).get<double>(), 2e-14) << set << " t=" << t;
      EXPECT_NEAR(wheels_theta_mean(t), row.at("theta_mean").get<double>(), 1e-14);
      EXPECT_NEAR(wheels_theta_variance(p, t), row.at("theta_var").get<double>(), 1e-13);
      ++n;
    }
  }
  EXPECT_GE(n, 12);
  // t = 0 is the start point; t < 0 and NaN are refused.
  WheelsMean m0 = wheels_mean(WheelsParams{}, 0.0);
  EXPECT_EQ(m0.x, 1.0);
  EXPECT_EQ(m0.y, 0.0);
  EXPECT_THROW(wheels_mean(WheelsParams{}, -0.1), InputError);
  EXPECT_THROW(wheels_mean(WheelsParams{}, std::nan("")), InputError);
  // after T (λ = 0 in the shipped model) only the κ-term moves the mean, and
  // it is damped by e^{−a s}: the mean settles.
  WheelsMean a = wheels_mean(WheelsParams{}, wheels_T()),
             b = wheels_mean(WheelsParams{}, wheels_T() + 5);
  EXPECT_LT(std::hypot(a.x - b.x, a.y - b.y), 1e-6);
}

TEST(Wheels, ThreadCountDoesNotChangeNumbers) {
  SimulationSpec s = wheels_simulation(defaults());
  EnsembleOptions o;
  o.paths = 700;
  o.steps = 60;
  o.t_end = s.t_end;
  o.seed = 3;
  o.threads = 1;
  auto a = run_ensemble(s.system, *make_scheme("euler-heun"), s.x0, o);
  o.threads = 2;
  auto b = run_ensemble(s.system, *make_scheme("euler-heun"), s.x0, o);
  EXPECT_EQ(std::memcmp(a.mean.data(), b.mean.data(), sizeof(double) * a.mean.size()), 0);
  EXPECT_EQ(std::memcmp(a.stderr_.data(), b.stderr_.data(), sizeof(double) * a.stderr_.size()), 0);
}

TEST(Sphere, SimulatedMomentsMatchHalfLaplacian) {
  // simulate sphere: frame-bundle Brownian motion with chart switching.  For
  // the generator ½Δ on the unit S², Δz = −2z and Δz² = 2 − 6z², hence
  // E z_t = z0 e^{−t}, E z_t² = 1/3 + (z0² − 1/3) e^{−3t}.  Budget: the
  // difference of the estimates at 50 and 100 steps (Euler–Heun is weak
  // order 1); 4.5 standard errors (4 comparisons).
  SimulationSpec s = sphere_simulation({{"x0", 0.6}, {"y0", 0.0}, {"z0", 0.8}});
  EnsembleOptions o;
  o.paths = 4000;
  o.t_end = 1.0;
  o.times = {0.5, 1.0};
  o.seed = 11;
  o.threads = 2;
  o.observe_dim = 4;
  o.observe = [&](double t, const VecX& x, VecX& y) {
    VecX X;
    s.observe(t, x, X);
    y.resize(4);
    y << X(0), X(1), X(2), X(2) * X(2);
  };
  o.steps = 50;
  auto a = run_ensemble(s.system, *make_scheme("euler-heun"), s.x0, o);
  o.steps = 100;
  auto b = run_ensemble(s.system, *make_scheme("euler-heun"), s.x0, o);
  const double z0 = 0.8;
  for (int i = 0; i < 2; ++i) {
    const double t = o.times[i];
    const double ez = z0 * std::exp(-t), ez2 = 1.0 / 3 + (z0 * z0 - 1.0 / 3) * std::exp(-3 * t);
    const double bz = std::abs(a.mean(i, 2) - b.mean(i, 2)),
                 bz2 = std::abs(a.mean(i, 3) - b.mean(i, 3));
    EXPECT_NEAR(b.mean(i, 2), ez, 4.5 * b.stderr_(i, 2) + bz) << "t=" << t;
    EXPECT_NEAR(b.mean(i, 3), ez2, 4.5 * b.stderr_(i, 3) + bz2) << "t=" << t;
    // power: generator Δ (twice too fast) is rejected
    EXPECT_GT(std::abs(b.mean(i, 2) - z0 * std::exp(-2 * t)), 3 * (4.5 * b.stderr_(i, 2) + bz));
  }
}
