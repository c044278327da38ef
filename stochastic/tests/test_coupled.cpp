// Coupled ensembles (ensemble.hpp, run_coupled_ensemble): members share the
// Brownian path, coarse members sum the fine increments (ΔW and ΔZ), path
// integrals, thread independence, refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "nhdiff/stochastic/ensemble.hpp"
#include "test_systems.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

namespace {
bool bitwise_equal(const MatX& a, const MatX& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}
EnsembleOptions options(std::int64_t paths, int steps, double T) {
  EnsembleOptions o;
  o.paths = paths;
  o.steps = steps;
  o.t_end = T;
  o.times = {0.5 * T, T};
  o.seed = 7;
  o.batch = 29;
  return o;
}
// acc = (W_t, ∫_0^t W ds): ΔW and ΔZ + W_t h per step.  Needs a scheme that
// draws ΔZ (srk15); with plain increments only acc(0) is meaningful.
void brownian_integrals(double, double h, const VecX&, const Increment& inc, const VecX&,
                        VecX& acc) {
  if (inc.dZ.size() > 0) acc(1) += inc.dZ(0) + acc(0) * h;
  acc(0) += inc.dW(0);
}
}  // namespace

TEST(Coupled, OneMemberIsRunEnsembleBitwise) {
  System sys = erase(test_systems::trig2(), "trig2");
  auto heun = make_scheme("euler-heun");
  VecX x0(2);
  x0 << 0.4, -0.2;
  EnsembleOptions o = options(2000, 40, 1.0);
  const EnsembleResult a = run_ensemble(sys, *heun, x0, o);
  const EnsembleResult b = run_coupled_ensemble({{sys, *heun, x0}}, nullptr, -1, o);
  EXPECT_TRUE(bitwise_equal(a.mean, b.mean));
  EXPECT_TRUE(bitwise_equal(a.stderr_, b.stderr_));
}

TEST(Coupled, CoarseMemberSumsTheFineIncrementsIncludingTheArea) {
  // Two GBM members under srk15 (draws ΔZ): fine and coarsen = 2 and 4.  The
  // path integrals (W_T, ∫W ds) of all three must agree to rounding: the
  // coarse members see the pairwise-summed ΔW, ΔZ (ΔZ₁ + ΔZ₂ + ΔW₁h₂).  A
  // mutant that drops the ΔW₁h₂ term breaks the second component by O(h^{3/2}).
  System sys = erase(test_systems::gbm(0.3, 0.5), "gbm");
  auto srk = make_scheme("srk15");
  VecX x0 = VecX::Constant(1, 1.0);
  auto member = [&](int c) {
    CoupledMember m{sys, *srk, x0, c};
    m.integral_dim = 2;
    m.integral = brownian_integrals;
    return m;
  };
  EnsembleOptions o = options(500, 16, 1.0);
  const auto obs = [](double, const std::vector<VecX>& x, const std::vector<VecX>& a, VecX& y) {
    y.resize(6);
    y << a[1](0) - a[0](0), a[1](1) - a[0](1), a[2](0) - a[0](0), a[2](1) - a[0](1),
        x[1](0) - x[0](0), a[0](1);
    y.head(4) = y.head(4).cwiseAbs();
  };
  const EnsembleResult r = run_coupled_ensemble({member(1), member(2), member(4)}, obs, 6, o);
  for (int c = 0; c < 4; ++c) EXPECT_LT(r.mean(1, c), 1e-13) << c;  // rounding of 16 sums of O(1)
  // E ∫_0^1 W ds = 0 with Var = 1/3: |mean| < 4 se.
  EXPECT_LT(std::abs(r.mean(1, 5)), 4 * r.stderr_(1, 5));
  EXPECT_GT(r.stderr_(1, 5), 0.0);
}

TEST(Coupled, StrongCouplingMakesTheBiasEstimateSharp) {
  // Stratonovich GBM dX = σX∘dW, exact X_T = x0 exp(σ W_T).  Fine (h) and
  // coarse (2h) Euler–Heun on one path: the difference has a standard error
  // far below the marginal one (strong order 1: |X_h − X_2h| = O(h)), and the
  // fine member's error against the exact solution on the same path is O(h).
  const double sig = 0.5;
  auto sde = make_sde(
      1, 1, NoiseClass::scalar, Calculus::stratonovich,
      [](const auto& t, const auto& x) {
        (void)t;
        return decltype(x.eval())(0.0 * x);
      },
      [sig](const auto& t, const auto& x) {
        (void)t;
        using S = typename std::decay_t<decltype(x)>::Scalar;
        Mat<S> B(1, 1);
        B(0, 0) = sig * x(0);
        return B;
      });
  System sys = erase<false>(sde, "gbm-strat");
  auto heun = make_scheme("euler-heun");
  VecX x0 = VecX::Constant(1, 1.0);
  CoupledMember fine{sys, *heun, x0}, coarse{sys, *heun, x0, 2};
  fine.integral_dim = 2;
  fine.integral = brownian_integrals;
  const auto obs = [sig](double, const std::vector<VecX>& x, const std::vector<VecX>& a, VecX& y) {
    y.resize(3);
    y << x[0](0), x[1](0) - x[0](0), x[0](0) - std::exp(sig * a[0](0));
  };
  EnsembleOptions o = options(4000, 64, 1.0);
  const EnsembleResult r = run_coupled_ensemble({fine, coarse}, obs, 3, o);
  // Marginal se ≈ sd(X_1)/√M ≈ 0.56/63 ≈ 0.009; the coupled difference has
  // sd O(σ²h) ≈ 0.004, so its se is < 1/20 of the marginal one.
  EXPECT_LT(r.stderr_(1, 1), r.stderr_(1, 0) / 20);
  // Strong error on the same path: |X_h − exact| is O(h) = O(1/64); its mean
  // is within 0.02 and its se small.
  EXPECT_LT(std::abs(r.mean(1, 2)), 0.02);
  EXPECT_GT(r.stderr_(1, 1), 0.0);
  // Threads change nothing.
  EnsembleOptions o2 = o;
  o2.threads = 2;
  EXPECT_TRUE(bitwise_equal(r.mean, run_coupled_ensemble({fine, coarse}, obs, 3, o2).mean));
}

TEST(Coupled, RefusalsNameTheRule) {
  System s1 = erase(test_systems::trig2(), "trig2");
  System g = erase(test_systems::gbm(0.3, 0.5), "gbm");
  auto heun = make_scheme("euler-heun");
  auto weak2 = make_scheme("weak2");
  VecX x2 = VecX::Constant(2, 0.1), x1 = VecX::Constant(1, 1.0);
  EnsembleOptions o = options(10, 10, 1.0);
  auto msg = [&](const std::vector<CoupledMember>& m, EnsembleOptions oo) {
    try {
      run_coupled_ensemble(m, nullptr, -1, oo);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ASSERT_NE(s1.noise_dim, g.noise_dim);
  EXPECT_NE(msg({{s1, *heun, x2}, {g, *heun, x1}}, o).find("noise dimension"), std::string::npos);
  EXPECT_NE(msg({{g, *weak2, x1, 2}}, o).find("cannot be summed"), std::string::npos);
  EXPECT_NE(msg({{g, *heun, x1}, {g, *weak2, x1}}, o).find("cannot share"), std::string::npos);
  EnsembleOptions odd = options(10, 10, 1.0);
  odd.times = {0.3, 1.0};  // fine index 3: not on the coarsen-2 grid
  EXPECT_NE(msg({{g, *heun, x1}, {g, *heun, x1, 2}}, odd).find("not a point of its grid"),
            std::string::npos);
  EXPECT_NE(msg({{g, *heun, x1, 0}}, o).find("coarsen must be"), std::string::npos);
}

TEST(Coupled, PerPathStartIsAPureFunctionOfThePath) {
  // start(p, x): a constant start reproduces x0 = that constant bitwise; a
  // start that depends on p gives E x_T = mean over p of x_p(0) for the
  // frozen system dX = 0 (GBM with μ = σ = 0), on any thread count; a start
  // that changes the dimension is refused.
  System sys = erase(test_systems::gbm(0.3, 0.5), "gbm");
  auto heun = make_scheme("euler-heun");
  EnsembleOptions o = options(300, 8, 1.0);
  CoupledMember fixed{sys, *heun, VecX::Constant(1, 1.7)};
  CoupledMember drawn{sys, *heun, VecX::Constant(1, 0.0)};
  drawn.start = [](std::int64_t, VecX& x) { x(0) = 1.7; };
  EXPECT_TRUE(bitwise_equal(run_coupled_ensemble({fixed}, nullptr, -1, o).mean,
                            run_coupled_ensemble({drawn}, nullptr, -1, o).mean));
  System frozen = erase(test_systems::gbm(0.0, 0.0), "frozen");
  CoupledMember byp{frozen, *heun, VecX::Constant(1, 0.0)}, byp2 = byp;
  byp.start = [](std::int64_t p, VecX& x) { x(0) = static_cast<double>(p); };
  byp2.coarsen = 2;
  byp2.start = byp.start;
  EnsembleOptions o2 = o;
  o2.threads = 2;
  const EnsembleResult r = run_coupled_ensemble({byp, byp2}, nullptr, -1, o2);
  EXPECT_DOUBLE_EQ(r.mean(1, 0), 149.5);  // (0 + … + 299)/300
  EXPECT_DOUBLE_EQ(r.mean(1, 1), 149.5);
  CoupledMember bad{sys, *heun, VecX::Constant(1, 1.0)};
  bad.start = [](std::int64_t, VecX& x) { x = VecX::Zero(2); };
  EXPECT_THROW(run_coupled_ensemble({bad}, nullptr, -1, o), InputError);
}
