// Unit tests of the SDE core: AD conversion and generator, Philox purity,
// the Brownian bridge, refusals, stopping.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nhdiff/stochastic/ensemble.hpp"
#include "test_systems.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

TEST(SdeCore, CorrectionMatchesFiniteDifferences) {
  auto sde = test_systems::trig2();  // general (non-commutative) noise, 2 fields in R²
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> U(-2, 2);
  double worst = 0;
  for (int n = 0; n < 100; ++n) {
    VecX x(2);
    x << U(g), U(g);
    const double t = 0.3;
    VecX c = stratonovich_correction(sde, t, x);
    // ½ Σ (DX_i) X_i by central differences, step 1e-5: truncation ~h²·|D³X| ≈ 1e-10,
    // rounding ~ε/h ≈ 1e-11.
    VecX fd = VecX::Zero(2);
    MatX B = sde.noise(t, x);
    const double h = 1e-5;
    for (int i = 0; i < 2; ++i) {
      VecX xp = x + h * B.col(i), xm = x - h * B.col(i);
      fd += (sde.noise(t, xp).col(i) - sde.noise(t, xm).col(i)) / (2 * h);
    }
    worst = std::max(worst, (c - 0.5 * fd).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(SdeCore, GeneratorFormsAgree) {
  // e:A-thm in its algebraic form: X0 f + ½ΣX_iX_i f (nested AD Lie derivatives)
  // equals a_Itô·∇f + ½ΣX_iᵀ∇²f X_i (AD correction + AD Hessian).  Both are
  // exact; differences are rounding of O(10) terms of size O(10): 1e-12.
  auto sde = test_systems::trig2();
  auto f = [](const auto& y) {
    using std::sin;
    using std::exp;
    return sin(y(0)) * y(1) + exp(0.3 * y(0) * y(1));
  };
  std::mt19937_64 g(12);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  double worst = 0;
  for (int n = 0; n < 100; ++n) {
    VecX x(2);
    x << U(g), U(g);
    double a = generator(sde, f, 0.7, x), b = generator_ito_form(sde, f, 0.7, x);
    worst = std::max(worst, std::abs(a - b) / (1 + std::abs(a)));
  }
  EXPECT_LT(worst, 1e-12);
  // and the conversion round-trips exactly (rounding).
  auto ito = to_ito(sde);
  auto back = to_stratonovich(ito);
  VecX x(2);
  x << 0.3, -0.8;
  EXPECT_LT((back.drift(0.1, x) - sde.drift(0.1, x)).norm(), 1e-14);
}

TEST(SdeCore, MeasuredNoiseClass) {
  std::vector<VecX> pts;
  std::mt19937_64 g(3);
  std::normal_distribution<double> N;
  for (int i = 0; i < 20; ++i) pts.push_back(VecX::NullaryExpr(2, [&] { return N(g); }));
  EXPECT_EQ(measured_noise_class(test_systems::trig2(), pts), NoiseClass::general);
  EXPECT_EQ(measured_noise_class(test_systems::gbm(0.1, 0.4), {VecX::Constant(1, 1.3)}),
            NoiseClass::scalar);
  EXPECT_EQ(measured_noise_class(test_systems::commuting_linear(), pts), NoiseClass::commutative);
}

TEST(Philox, IncrementIsPureFunctionOfSeedPathStep) {
  Philox a(7), b(7), c(8);
  double x[6], y[6], z[6];
  a.normals(5, 9, 0, x, 6);
  // unrelated draws in between change nothing
  double junk[4];
  b.normals(1, 2, 0, junk, 4);
  b.normals(5, 9, 0, y, 6);
  c.normals(5, 9, 0, z, 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(x[i], y[i]);
    EXPECT_NE(x[i], z[i]);
  }
  double w[6];
  a.normals(6, 9, 0, w, 6);
  EXPECT_NE(x[0], w[0]);
  // normals are standard: mean and variance over 40000 draws within 5 sigma
  double s = 0, s2 = 0;
  const int n = 40000;
  for (int p = 0; p < n / 4; ++p) {
    double v[4];
    a.normals(p, 0, 0, v, 4);
    for (double e : v) {
      s += e;
      s2 += e * e;
    }
  }
  EXPECT_LT(std::abs(s / n), 5 / std::sqrt(n));
  EXPECT_LT(std::abs(s2 / n - 1), 5 * std::sqrt(2.0 / n));
}

TEST(BrownianBridge, RefinementIsConsistent) {
  Philox rng(21);
  const int M = 4000;
  double sW = 0, sW2 = 0, sZ2 = 0, sWZ = 0;
  const double T = 1.0;
  for (int p = 0; p < M; ++p) {
    BrownianPath path(rng, p, 2, 0.0, T, 4);
    for (int l = 0; l < 3; ++l) path.refine();
    // Sums of the finer level reproduce each coarse (ΔW, ΔZ) to rounding.
    for (int l = 1; l < path.levels(); ++l) {
      const double hc = path.h(l - 1);
      for (int s = 0; s < path.steps(l - 1); ++s)
        for (int j = 0; j < 2; ++j) {
          const double Wa = path.dW(l)(j, 2 * s), Wb = path.dW(l)(j, 2 * s + 1);
          const double Za = path.dZ(l)(j, 2 * s), Zb = path.dZ(l)(j, 2 * s + 1);
          ASSERT_NEAR(Wa + Wb, path.dW(l - 1)(j, s), 1e-14);
          ASSERT_NEAR(Za + Zb + Wa * hc / 2, path.dZ(l - 1)(j, s), 1e-14);
        }
    }
    // moments of one finest step
    const int L = path.levels() - 1;
    const double w = path.dW(L)(0, 3), z = path.dZ(L)(0, 3);
    sW += w;
    sW2 += w * w;
    sZ2 += z * z;
    sWZ += w * z;
  }
  const double h = T / 32;
  // Var ΔW = h, Var ΔZ = h³/3, Cov = h²/2: relative sample errors ≈ sqrt(2/M) = 2.2%; 5 sigma.
  EXPECT_LT(std::abs(sW / M), 5 * std::sqrt(h / M));
  EXPECT_NEAR(sW2 / M / h, 1.0, 5 * std::sqrt(2.0 / M));
  EXPECT_NEAR(sZ2 / M / (h * h * h / 3), 1.0, 5 * std::sqrt(2.0 / M));
  EXPECT_NEAR(sWZ / M / (h * h / 2), 1.0, 5 * std::sqrt(2.5 / M));
}

TEST(Schemes, RefuseWithOneLineNamingTheClass) {
  System gen = erase(test_systems::trig2(), "trig2");
  System comm = erase(test_systems::commuting_linear(), "lin");
  auto mil = make_scheme("milstein");
  auto srk = make_scheme("srk15");
  auto le = make_scheme("lie-euler");
  try {
    mil->check(gen);
    FAIL() << "milstein accepted general noise";
  } catch (const InputError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("general"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  EXPECT_NO_THROW(mil->check(comm));
  EXPECT_THROW(srk->check(comm), InputError);
  EXPECT_THROW(srk->check(gen), InputError);
  EXPECT_THROW(le->check(comm), InputError);
  SchemeOptions ov;
  ov.override_noise_class = true;
  EXPECT_NO_THROW(mil->check(gen, ov));
  EXPECT_THROW(make_scheme("nope"), InputError);
  // missing AD-derived members are refused too, one line each
  System bare = gen;
  bare.correction = nullptr;
  bare.noise_jacobians = nullptr;
  bare.weak2_terms = nullptr;
  EXPECT_THROW(make_scheme("euler-maruyama")->check(bare), InputError);  // needs the Itô drift
  EXPECT_NO_THROW(make_scheme("euler-heun")->check(bare));               // native Stratonovich
  EXPECT_THROW(make_scheme("weak2")->check(bare), InputError);
  System bare_comm = comm;
  bare_comm.noise_jacobians = nullptr;
  EXPECT_THROW(mil->check(bare_comm), InputError);
  // declared orders per class, as documented in schemes.hpp
  EXPECT_EQ(make_scheme("euler-maruyama")->orders(NoiseClass::additive).strong, 1.0);
  EXPECT_EQ(make_scheme("euler-maruyama")->orders(NoiseClass::general).strong, 0.5);
  EXPECT_EQ(make_scheme("euler-heun")->orders(NoiseClass::commutative).strong, 1.0);
  EXPECT_EQ(make_scheme("euler-heun")->orders(NoiseClass::general).strong, 0.5);
  EXPECT_FALSE(mil->orders(NoiseClass::general).supported);
  EXPECT_EQ(srk->orders(NoiseClass::diagonal).strong, 1.5);
  EXPECT_FALSE(srk->orders(NoiseClass::commutative).supported);
  EXPECT_EQ(make_scheme("weak2")->orders(NoiseClass::general).weak, 2.0);
  for (const auto& n : scheme_names()) EXPECT_EQ(make_scheme(n)->name(), n);
}

TEST(Ensemble, StoppedPathsAreCountedNeverNaN) {
  // dX = dW from 0.5 stopped on leaving (0, 1): P(τ ≤ t) grows, means stay finite.
  auto sde = test_systems::bm1();
  sde.in_domain = [](double, const VecX& x) { return x(0) > 0.0 && x(0) < 1.0; };
  System sys = erase(sde, "bm-interval");
  EnsembleOptions o;
  o.paths = 2000;
  o.steps = 200;
  o.t_end = 1.0;
  o.times = {0.05, 0.5, 1.0};
  o.seed = 5;
  auto r = run_ensemble(sys, *make_scheme("euler-maruyama"), VecX::Constant(1, 0.5), o);
  EXPECT_TRUE(r.mean.allFinite());
  EXPECT_TRUE(r.stderr_.allFinite());
  EXPECT_LT(r.p_stopped(0), r.p_stopped(2));
  // exit probability of the interval by t = 1 from the centre: 1 − Σ series ≈ 0.9
  // (exact survival 4/π Σ (-1)^k/(2k+1) e^{−(2k+1)²π²t/2}); discrete
  // monitoring lowers it by O(√h) ≈ 0.05, so only a loose bracket.
  double surv = 0;
  for (int k = 0; k < 20; ++k)
    surv += 4 / M_PI * std::pow(-1.0, k) / (2 * k + 1) *
            std::exp(-(2 * k + 1) * (2 * k + 1) * M_PI * M_PI * 1.0 / 2);
  EXPECT_NEAR(r.p_stopped(2), 1 - surv, 0.08);
  EXPECT_GT(r.p_stopped_stderr(2), 0);
  // a path turning non-finite is stopped too
  auto boom = test_systems::blowup();
  System sb = erase(boom, "blowup");
  o.times = {1.0};
  auto rb = run_ensemble(sb, *make_scheme("euler-maruyama"), VecX::Constant(1, 1.0), o);
  EXPECT_TRUE(rb.mean.allFinite());
  EXPECT_GT(rb.p_stopped(0), 0.0);
}
