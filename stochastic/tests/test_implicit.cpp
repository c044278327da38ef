// Drift-implicit Euler on the batch engine (euler-implicit,
// batch_schemes.hpp): the model's closed-form solve and the engine's
// Newton iteration against the type-erased scheme and each other, the
// per-lane mask (lanes without a root stop, the others go on), and the
// scheme's point: Bessel paths that explicit Euler–Maruyama kicks out of
// (0, ∞) stay inside.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "nhdiff/stochastic/batch_engine.hpp"
#include "nhdiff/stochastic/batch_kernel_scheme.hpp"
#include "nhdiff/stochastic/reduction.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

namespace {

// The Bessel model without its closed-form solve: the engine's Newton runs.
struct BesselNewton {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  BesselModel b;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T& t, const Eigen::Matrix<S, 1, 1>& r) const {
    return b.drift(t, r);
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T& t, const Eigen::Matrix<S, 1, 1>& r) const {
    return b.noise(t, r);
  }
  template <class S>
  auto in_domain(const Eigen::Matrix<S, 1, 1>& r) const {
    return b.in_domain(r);
  }
};

// dz = z² dt + σ dW (Itô): the implicit equation z = y + h z² has a real
// root iff 1 − 4hy ≥ 0, so lanes with y > 1/(4h) have none.
struct Quadratic {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  double sigma = 1.5;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>& z) const {
    return Eigen::Matrix<S, 1, 1>(z(0) * z(0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(sigma));
  }
};

// A Stratonovich model with multiplicative noise: refused.
struct StratMult {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::scalar;
  static constexpr Calculus calculus = Calculus::stratonovich;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>& z) const {
    return Eigen::Matrix<S, 1, 1>(-z(0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>& z) const {
    return Eigen::Matrix<S, 1, 1>(0.3 * z(0));
  }
};

}  // namespace

static_assert(HasImplicitSolve<BesselModel, double> && !HasImplicitSolve<BesselNewton, double>);
static_assert(BatchSdeModel<CalogeroModel<3>> && BatchSdeModel<CalogeroModel<>>);

// Step by step with the same increments: the batch kernel with Bessel's
// closed form against the type-erased drift_implicit_euler with
// bessel_implicit_solve (the same formula: 1e-15 relative), and the
// engine's Newton on the same equation against the closed form (Newton
// converges quadratically to the root: 1e-14 relative).
TEST(ImplicitEuler, ClosedFormAndNewtonEqualTheTypeErasedScheme) {
  for (int n : {2, 3, 5}) {
    const BesselModel m{n};
    const System sys = bessel_system(n);
    const auto erased = drift_implicit_euler(bessel_implicit_solve(n));
    const auto closed = kernel_scheme(m, BatchScheme::euler_implicit);
    const auto newton = kernel_scheme(BesselNewton{m}, BatchScheme::euler_implicit);
    std::mt19937_64 gen(n);
    std::normal_distribution<double> N01;
    VecX r1(1), r2(1), r3(1);
    r1(0) = r2(0) = r3(0) = 0.3;
    Workspace w1, w2, w3;
    Increment inc;
    inc.resize(1, false, false);
    const double h = 0.01;
    double worst_c = 0, worst_n = 0;
    for (int s = 0; s < 400; ++s) {
      inc.dW(0) = std::sqrt(h) * N01(gen);
      erased->step(sys, SchemeOptions{}, s * h, h, inc, r1, w1);
      closed->step(sys, SchemeOptions{}, s * h, h, inc, r2, w2);
      newton->step(sys, SchemeOptions{}, s * h, h, inc, r3, w3);
      ASSERT_TRUE(r3.allFinite()) << "n " << n << " step " << s;
      worst_c = std::max(worst_c, std::abs(r1(0) - r2(0)) / r1(0));
      worst_n = std::max(worst_n, std::abs(r3(0) - r2(0)) / r2(0));
      r3 = r2;  // Newton from the same point every step
    }
    EXPECT_LT(worst_c, 1e-15) << n;
    EXPECT_LT(worst_n, 1e-14) << n;
    EXPECT_GT(r2(0), 0.0);
  }
}

// Calogero–Moser (3 particles): the engine's Newton against the
// type-erased damped Newton of calogero_implicit_step (both solve the same
// strictly convex problem to rounding: 1e-12 absolute on O(1) positions).
TEST(ImplicitEuler, NewtonSolvesCalogeroLikeTheTypeErasedStep) {
  const CalogeroModel<3> m;
  const System sys = calogero_system(3);
  const auto erased = drift_implicit_euler(calogero_implicit_solve());
  const auto kernel = kernel_scheme(m, BatchScheme::euler_implicit);
  const auto dyn = kernel_scheme(CalogeroModel<>{}, BatchScheme::euler_implicit);
  std::mt19937_64 gen(8);
  std::normal_distribution<double> N01;
  VecX l0(3);
  l0 << -1.0, 0.1, 0.9;
  Increment inc;
  inc.resize(3, false, false);
  const double h = 0.005;
  double worst = 0, worst_dyn = 0;
  VecX l1 = l0, l2 = l0, l3 = l0;
  Workspace w1, w2, w3;
  for (int s = 0; s < 200; ++s) {
    for (int j = 0; j < 3; ++j) inc.dW(j) = std::sqrt(h) * N01(gen);
    erased->step(sys, SchemeOptions{}, s * h, h, inc, l1, w1);
    kernel->step(sys, SchemeOptions{}, s * h, h, inc, l2, w2);
    dyn->step(sys, SchemeOptions{}, s * h, h, inc, l3, w3);
    ASSERT_TRUE(l2.allFinite()) << "step " << s;
    worst = std::max(worst, (l1 - l2).cwiseAbs().maxCoeff());
    worst_dyn = std::max(worst_dyn, (l3 - l2).cwiseAbs().maxCoeff());
    l1 = l2;
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(worst_dyn, 0.0);  // runtime dimensions: the same arithmetic
  EXPECT_TRUE(l2(0) < l2(1) && l2(1) < l2(2));
}

// One step of z = y + h z² from x0 = 2, h = 0.1, σ = 1.5: lanes with
// y = 2 + 1.5 ΔW > 1/(4h) = 2.5 have no root and stop; the exact
// probability is P(Z > (0.5/1.5)/√0.1) = 0.1459.  Lanes within a hair of
// the double root converge slowly (linearly) and may stop too: the band
// (0.13, 0.17) is 4 standard errors (0.0025 at 20000 paths) around 0.146
// plus 0.014 for those.  The survivors solve their equation (mean of the
// residual at rounding), and the run goes on past the stopped lanes.
TEST(ImplicitEuler, LanesWithoutARootStopAndTheOthersGoOn) {
  EnsembleOptions o;
  o.paths = 20000;
  o.steps = 1;
  o.t_end = 0.1;
  o.seed = 4;
  o.threads = 2;
  o.batch = 64;
  const EnsembleResult r = run_batch_ensemble(Quadratic{}, Eigen::Matrix<double, 1, 1>(2.0), o,
                                              BatchScheme::euler_implicit);
  const double p = r.p_stopped(0);
  EXPECT_GT(p, 0.13);
  EXPECT_LT(p, 0.17);
  ASSERT_TRUE(std::isfinite(r.mean(0, 0)));
  // Survivors lie on the smaller root branch (1 − √(1 − 4hy))/(2h) ≤ 1/(2h) = 5.
  EXPECT_GT(r.mean(0, 0), 2.0);
  EXPECT_LT(r.mean(0, 0), 5.0);
  EXPECT_EQ(r.survivors[0] + std::llround(p * o.paths), o.paths);
}

// The point of the scheme: Bessel(2) from R = 0.05 with h = 0.05 — explicit
// Euler–Maruyama leaves (0, ∞) on a large share of paths, the implicit
// scheme on none.
TEST(ImplicitEuler, BesselPathsStayPositive) {
  BatchOptions o;
  o.paths = 4000;
  o.steps = 20;
  o.t_end = 1.0;
  o.seed = 12;
  const BesselModel m{2};
  o.scheme = BatchScheme::euler_implicit;
  const EnsembleResult imp = run_batch_ensemble(m, Eigen::Matrix<double, 1, 1>(0.05), o);
  EXPECT_EQ(imp.p_stopped(0), 0.0);
  o.scheme = BatchScheme::euler_maruyama;
  const EnsembleResult em = run_batch_ensemble(m, Eigen::Matrix<double, 1, 1>(0.05), o);
  EXPECT_GT(em.p_stopped(0), 0.05);
}

TEST(ImplicitEuler, RefusesAStratonovichMultiplicativeModel) {
  BatchOptions o;
  o.paths = 16;
  o.block = 16;
  o.scheme = BatchScheme::euler_implicit;
  try {
    (void)run_batch_ensemble(StratMult{}, Eigen::Matrix<double, 1, 1>(1.0), o);
    ADD_FAILURE() << "euler-implicit ran a Stratonovich multiplicative model";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "euler-implicit needs a model declared Itô or with additive noise"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)kernel_scheme(StratMult{}, BatchScheme::euler_implicit), InputError);
}
