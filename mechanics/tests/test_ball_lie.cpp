// Chaplygin's ball on the group SO(3) × R² (sim_chaplygin_ball.cpp):
//  (i)  the generator of the left-trivialised Lie SDE, L f = X_0 f +
//       ½ Σ X_a X_a f, equals the constrained generator of the chart model
//       (constrained_generator_hessian, frame-free, prop:Gamma-nh) at random
//       points in a chart centred elsewhere than the point; negative
//       control: without the drift it does not;
//  (ii) one rkmk step of the shipped system from g0, Monte Carlo with a
//       martingale control variate, reproduces L f(g0) (and rejects the
//       drift-free generator);
//  plus the spec: γ = Rᵀe3 and (a, b) as observables, the start, refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nhdiff/geometry/lie/so3.hpp"
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/constrained_diffusion.hpp"
#include "nhdiff/mechanics/simulate.hpp"
#include "nhdiff/mechanics/systems/chaplygin_ball.hpp"
#include "nhdiff/stochastic/schemes.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;
using geometry::lie::SO3d;
using geometry::lie::SO3Element;

namespace {

/// A test function f(R, a, b), generic in the scalar.
struct TestF {
  Eigen::Matrix3d C;
  double k1, k2;
  template <class S>
  S operator()(const Mat<S>& R, const S& a, const S& b) const {
    using std::cos;
    using std::sin;
    S v(0.0);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) v += C(i, j) * R(i, j);
    return v + sin(a) * R(2, 2) + k1 * a * b + k2 * R(2, 0) * R(2, 1) + cos(b) * R(0, 1);
  }
};

/// X f at (R, a, b) for the left-trivialised field c = (Ω, v): d/dt of
/// f(R exp(tΩ), a + t v1, b + t v2) at 0, by AD in t.
template <class Fn>
double field_derivative(const Fn& f, const Eigen::Matrix3d& R, double a, double b, const VecX& c) {
  using D = ad::Dual<double>;
  Eigen::Matrix<D, 3, 1> tw(D(0.0, c(0)), D(0.0, c(1)), D(0.0, c(2)));
  const Mat<D> Rt = Mat<D>(R.cast<D>() * SO3Element<D>::exp(tw).matrix());
  return f(Rt, D(a, c(3)), D(b, c(4))).d;
}

/// L f = X_0 f + ½ Σ X_a(X_a f) of the Lie SDE; X_a(X_a f) by a 5-point
/// central difference of s ↦ (X_a f)(g exp(s ξ_a(g))), s = 1e-3 (truncation
/// s⁴ |h⁽⁵⁾|/30 ≲ 1e-12·|h⁽⁵⁾|, rounding 18 δh/(12 s) ≈ 1.5e3 δh with
/// δh ≈ 1e-14 the error of one evaluation of X_a f: ≲ 2e-11 in all).
template <class Fn>
double lie_generator(const ChaplyginBallParams& p, const Fn& f, const Eigen::Matrix3d& R, double a,
                     double b, double drift_scale) {
  VecX x0;
  MatX X;
  ball_left_trivialised_fields(p, R, x0, X);
  double L = drift_scale * field_derivative(f, R, a, b, x0);
  const double s = 1e-3;
  for (int k = 0; k < 3; ++k) {
    const VecX c = X.col(k);
    auto h = [&](double t) {
      const Eigen::Matrix3d Rt =
          R * SO3d::exp(Eigen::Vector3d(t * c(0), t * c(1), t * c(2))).matrix();
      VecX y0;
      MatX Y;
      ball_left_trivialised_fields(p, Rt, y0, Y);
      return field_derivative(f, Rt, a + t * c(3), b + t * c(4), VecX(Y.col(k)));
    };
    L += 0.5 * (-h(2 * s) + 8 * h(s) - 8 * h(-s) + h(-2 * s)) / (12 * s);
  }
  return L;
}

/// f = w·ψ, ψ = (log(R0ᵀR), a − a0, b − b0) (exponential coordinates at
/// g0): with w = the drift's left-trivialised coefficients at g0,
/// X_0 f(g0) = |w|², so dropping the drift is a visible mistake, and the
/// second-order noise of f is O(|w|) (small variance of Z below).
struct LinF {
  Eigen::Matrix3d R0;
  VecX w;
  double a0, b0;
  template <class S>
  S operator()(const Mat<S>& R, const S& a, const S& b) const {
    using M3 = Eigen::Matrix<S, 3, 3>;
    const M3 Rr = M3(R0.transpose().cast<S>() * M3(R));
    const auto psi = SO3Element<S>::from_matrix_unchecked(Rr).log();
    const S da = a - a0, db = b - b0;
    return w(0) * psi(0) + w(1) * psi(1) + w(2) * psi(2) + w(3) * da + w(4) * db;
  }
};

TestF random_f(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  TestF f;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f.C(i, j) = N(rng);
  f.k1 = N(rng);
  f.k2 = N(rng);
  return f;
}

Eigen::Quaterniond random_quaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  return Eigen::Quaterniond(N(rng), N(rng), N(rng), N(rng)).normalized();
}

}  // namespace

TEST(BallOnGroup, GeneratorEqualsChartConstrainedGenerator) {
  const ChaplyginBallParams p;  // the asymmetric defaults
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> U(-0.8, 0.8);
  int mutant_rejected = 0;
  const int npts = 5;
  for (int s = 0; s < npts; ++s) {
    const TestF f = random_f(rng);
    // The chart is centred at c; the point has φ ≠ 0 in it (so the chart's
    // coordinate fields are not the left-invariant ones there).
    const Eigen::Quaterniond c = random_quaternion(rng);
    const ChaplyginBallSystem sys{p, c};
    VecX q(5);
    for (int i = 0; i < 5; ++i) q(i) = U(rng);
    const Eigen::Matrix3d R = ball_rotation<double>(c, VecX(q.head(3)));
    auto F = [&](const auto& x) {
      using S = typename std::decay_t<decltype(x)>::Scalar;
      return f(ball_rotation<S>(c, Vec<S>(x.head(3))), S(x(3)), S(x(4)));
    };
    SystemMetric<ChaplyginBallSystem> g{sys};
    ConnectionForms<ChaplyginBallSystem> alpha{sys};
    const MatX u = orthonormal_frame_field(g, q, MatX::Identity(5, 5));
    const double A = constrained_generator_hessian(g, alpha, F, q, u);
    const double L = lie_generator(p, f, R, q(3), q(4), 1.0);
    // A: AD, rounding ~1e-13; L: finite-difference bound 2e-11 (above):
    // 1e-10 relative to 1 + |A|.
    EXPECT_NEAR(L, A, 1e-10 * (1.0 + std::abs(A))) << "point " << s;
    const double L0 = lie_generator(p, f, R, q(3), q(4), 0.0);
    if (std::abs(L0 - A) > 1e-6) ++mutant_rejected;
  }
  EXPECT_EQ(mutant_rejected, npts);  // dropping X_0 is seen at every point
}

TEST(BallOnGroup, OneStepMonteCarloMatchesGenerator) {
  // E[f(g_h)] = f(g0) + h L f(g0) + O(h²) for the rkmk step (weak order 1).
  // Z = (f(g_h) − f(g0) − Σ_a (X_a f)(g0) ΔW_a)/h removes the O(√h) noise
  // term, leaving Var Z = O(1); mean ± stderr over M = 4000 samples
  // (fixed seed).  Bias O(h): estimated as |Z̄(h) − Z̄(2h)| (first order in h),
  // tolerance 4 (stderr of the difference) + 2 |bias estimate|.
  const ChaplyginBallParams p;
  std::mt19937_64 rng(77);
  const Eigen::Quaterniond q0 = random_quaternion(rng);
  const double a0 = 0.3, b0 = -0.4;
  ParamMap start = {{"w", q0.w()}, {"x", q0.x()}, {"y", q0.y()},
                    {"z", q0.z()}, {"a", a0},     {"b", b0}};
  const SimulationSpec spec = chaplygin_ball_simulation(p, start);
  auto scheme = stochastic::make_scheme(spec.default_scheme);
  ASSERT_EQ(scheme->name(), "rkmk");
  scheme->check(spec.system);
  const Eigen::Matrix3d R0 = SO3d::from_quaternion(q0.w(), q0.x(), q0.y(), q0.z()).matrix();
  VecX x0;
  MatX X;
  ball_left_trivialised_fields(p, R0, x0, X);
  const LinF f{R0, x0, a0, b0};
  double Xf[3];
  for (int k = 0; k < 3; ++k) Xf[k] = field_derivative(f, R0, a0, b0, VecX(X.col(k)));
  const double f0 = f(Mat<double>(R0), a0, b0);
  auto fval = [&](const VecX& x) {
    const MatX g = Eigen::Map<const MatX>(x.data(), 6, 6);
    return f(Mat<double>(g.topLeftCorner(3, 3)), g(3, 5), g(4, 5));
  };
  const int M = 4000;
  std::normal_distribution<double> N(0, 1);
  double mean[2] = {0, 0}, m2[2] = {0, 0};
  stochastic::Increment inc;
  inc.dW.resize(3);
  stochastic::Workspace ws;
  const double hs[2] = {0.01, 0.02};
  for (int i = 0; i < M; ++i) {
    const Eigen::Vector3d xi(N(rng), N(rng), N(rng));
    for (int j = 0; j < 2; ++j) {
      const double h = hs[j];
      inc.dW = std::sqrt(h) * xi;
      VecX x = spec.x0;
      scheme->step(spec.system, {}, 0.0, h, inc, x, ws);
      const double z =
          (fval(x) - f0 - (Xf[0] * inc.dW(0) + Xf[1] * inc.dW(1) + Xf[2] * inc.dW(2))) / h;
      const double d = z - mean[j];
      mean[j] += d / (i + 1);
      m2[j] += d * (z - mean[j]);
    }
  }
  const double se = std::sqrt(m2[0] / (M - 1) / M);
  const double se2 = std::sqrt(m2[1] / (M - 1) / M);
  const double bias = std::abs(mean[1] - mean[0]);
  const double tol = 4.0 * std::sqrt(se * se + se2 * se2) + 2.0 * bias;
  const double L = lie_generator(p, f, R0, a0, b0, 1.0);
  const double L0 = lie_generator(p, f, R0, a0, b0, 0.0);
  ASSERT_TRUE(std::isfinite(mean[0]) && std::isfinite(se));
  EXPECT_NEAR(mean[0], L, tol) << "se " << se << " bias " << bias;
  EXPECT_GT(std::abs(mean[0] - L0), tol) << "the drift-free generator must be rejected";
  std::printf(
      "one-step MC: Zbar = %.5f +- %.5f (h = 0.01), bias est %.5f; L f = %.5f, without drift "
      "%.5f\n",
      mean[0], se, bias, L, L0);
}

TEST(BallOnGroup, SpecObservablesAndStart) {
  const ChaplyginBallParams p;
  // γ = Rᵀ e3 and (a, b) read off the state.
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.9, 0.2, -0.3, 0.1).normalized();
  ParamMap start = {{"w", q.w()}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"b", 2.0}};
  const SimulationSpec spec = chaplygin_ball_simulation(p, start);
  VecX y;
  spec.observe(0.0, spec.x0, y);
  const Eigen::Vector3d gamma = q.toRotationMatrix().transpose() * Eigen::Vector3d(0, 0, 1);
  EXPECT_LT((y.head(3) - gamma).norm(), 1e-15);
  EXPECT_EQ(y(3), 0.0);
  EXPECT_EQ(y(4), 2.0);
  EXPECT_EQ(spec.start_coords.size(), 6u);
  EXPECT_NEAR(spec.start(0), q.w(), 1e-15);
  EXPECT_THROW(chaplygin_ball_simulation(p, {{"w", 2.0}}), InputError);     // not unit
  EXPECT_THROW(chaplygin_ball_simulation(p, {{"phi1", 0.1}}), InputError);  // unknown coordinate
  // Non-Lie schemes refused with one line; Lie schemes keep R in SO(3).
  SimulateRequest r;
  r.system = "chaplygin_ball";
  r.params = {{"m", 1.0}, {"r", 1.0}, {"I1", 0.3}, {"I2", 0.45}, {"I3", 0.6}};
  r.paths = 4;
  r.steps = 20;
  r.scheme = "euler-heun";
  EXPECT_THROW(run_simulation(r), InputError);
  r.scheme = "lie-euler";
  const SimulateRun run = run_simulation(r);
  ASSERT_EQ(run.result.mean.cols(), 5);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(std::isfinite(run.result.mean(0, i)));
  // |γ| = 1 path by path, so the mean of γ has norm ≤ 1 (+ rounding).
  EXPECT_LE(run.result.mean.row(0).head(3).norm(), 1.0 + 1e-12);
}
