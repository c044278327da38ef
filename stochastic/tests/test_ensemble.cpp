// Ensembles: thread-count independence, batch-size agreement, Lie-group
// schemes staying on SO(3), GBM strong order quick check.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include "nhdiff/stochastic/ensemble.hpp"
#include "test_systems.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

namespace {
EnsembleResult run(const System& sys, const std::string& scheme, int threads, int batch,
                   std::int64_t paths = 3000) {
  EnsembleOptions o;
  o.paths = paths;
  o.steps = 50;
  o.t_end = 1.0;
  o.times = {0.25, 0.6, 1.0};
  o.seed = 99;
  o.threads = threads;
  o.batch = batch;
  VecX x0(2);
  x0 << 0.4, -0.2;
  return run_ensemble(sys, *make_scheme(scheme), x0, o);
}
bool bitwise_equal(const MatX& a, const MatX& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}
}  // namespace

TEST(Ensemble, BitwiseIdenticalForOneAndTwoThreads) {
  System sys = erase(test_systems::trig2(), "trig2");
  for (const char* sch : {"euler-heun", "euler-maruyama", "weak2"}) {
    const std::int64_t M = std::string(sch) == "weak2" ? 600 : 3000;  // weak2's AD terms are slow
    auto r1 = run(sys, sch, 1, 37, M);
    auto r2 = run(sys, sch, 2, 37, M);
    auto r4 = run(sys, sch, 4, 37, M);
    EXPECT_TRUE(bitwise_equal(r1.mean, r2.mean)) << sch;
    EXPECT_TRUE(bitwise_equal(r1.stderr_, r2.stderr_)) << sch;
    EXPECT_TRUE(bitwise_equal(r1.cov[2], r2.cov[2])) << sch;
    EXPECT_TRUE(bitwise_equal(r1.mean, r4.mean)) << sch;
  }
}

TEST(Ensemble, CancelHookStopsTheRunAndAQuietHookChangesNothing) {
  System sys = erase(test_systems::trig2(), "trig2");
  VecX x0(2);
  x0 << 0.4, -0.2;
  EnsembleOptions o;
  o.paths = 3000;
  o.steps = 50;
  o.times = {0.25, 0.6, 1.0};
  o.seed = 99;
  o.batch = 37;
  const EnsembleResult plain = run_ensemble(sys, *make_scheme("euler-heun"), x0, o);
  // A hook that never fires: the caller only watches, numbers are bitwise
  // those of the plain run (the blocks and their merge tree are the same).
  int calls = 0;
  o.cancel = [&] { return ++calls < 0; };
  const EnsembleResult watched = run_ensemble(sys, *make_scheme("euler-heun"), x0, o);
  EXPECT_TRUE(bitwise_equal(plain.mean, watched.mean));
  EXPECT_TRUE(bitwise_equal(plain.cov[2], watched.cov[2]));
  // A hook that fires at once on a run far too long to finish first
  // (2^22 paths × 2000 steps ≈ minutes): Cancelled, promptly.
  o.cancel = [] { return true; };
  o.paths = std::int64_t{1} << 22;
  o.steps = 2000;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(run_ensemble(sys, *make_scheme("euler-heun"), x0, o), Cancelled);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

TEST(Ensemble, RecordedPathsAreThePathsOfTheStatistics) {
  System sys = erase(test_systems::trig2(), "trig2");
  const auto plain = run(sys, "euler-heun", 2, 37, 300);
  EnsembleOptions o;
  o.paths = 300;
  o.steps = 50;
  o.times = {0.25, 0.6, 1.0};
  o.seed = 99;
  o.threads = 2;
  o.batch = 37;
  o.record_paths = 300;
  VecX x0(2);
  x0 << 0.4, -0.2;
  const auto rec = run_ensemble(sys, *make_scheme("euler-heun"), x0, o);
  EXPECT_TRUE(bitwise_equal(plain.mean, rec.mean));  // recording changes nothing
  ASSERT_EQ(rec.sample_paths.size(), 300u);
  // The plain average of the kept paths is the Welford mean: the two sum
  // 300 numbers of size ≤ ~2 in different orders, |Δ| ≲ 300 · 2 · 2.2e-16 ≈ 1.3e-13.
  MatX avg = MatX::Zero(3, 2);
  for (const MatX& p : rec.sample_paths) avg += p / 300.0;
  EXPECT_LT((avg - rec.mean).cwiseAbs().maxCoeff(), 2e-13);
  o.record_paths = 5;
  const auto few = run_ensemble(sys, *make_scheme("euler-heun"), x0, o);
  ASSERT_EQ(few.sample_paths.size(), 5u);
  EXPECT_TRUE(bitwise_equal(few.sample_paths[4], rec.sample_paths[4]));
}

TEST(Ensemble, AgreesAcrossBatchSizes) {
  System sys = erase(test_systems::trig2(), "trig2");
  auto a = run(sys, "euler-heun", 2, 16);
  auto b = run(sys, "euler-heun", 2, 250);
  auto c = run(sys, "euler-heun", 1, 3000);
  double worst = 0;
  for (int i = 0; i < a.mean.rows(); ++i)
    for (int j = 0; j < a.mean.cols(); ++j) {
      const double scale = std::abs(a.mean(i, j)) + a.stderr_(i, j);
      worst = std::max(worst, std::abs(a.mean(i, j) - b.mean(i, j)) / scale);
      worst = std::max(worst, std::abs(a.mean(i, j) - c.mean(i, j)) / scale);
      worst = std::max(worst, std::abs(a.stderr_(i, j) - c.stderr_(i, j)) / scale);
    }
  EXPECT_LE(worst, 1e-14);
  EXPECT_GT(a.stderr_.minCoeff(), 0.0);  // the runs are not degenerate
}

namespace {
// Isotropic Brownian motion on SO(3): δR = σ R Σ Ê_i δW^i.
struct So3Drift {
  template <class S>
  Mat<S> operator()(const S&, const Mat<S>&) const {
    return Mat<S>::Zero(3, 3);
  }
};
struct So3Noise {
  double sigma;
  template <class S>
  std::vector<Mat<S>> operator()(const S&, const Mat<S>&) const {
    const S z(0.0), o(sigma);
    return {hat(o, z, z), hat(z, o, z), hat(z, z, o)};
  }
};
LieSde<So3Drift, So3Noise> so3_bm(double sigma) {
  LieSde<So3Drift, So3Noise> l;
  l.N = 3;
  l.noise_dim = 3;
  l.noise_class = NoiseClass::general;
  l.noise = So3Noise{sigma};
  return l;
}
}  // namespace

TEST(LieGroup, SchemesStayOnSO3EmbeddingEulerDriftsOff) {
  // 10⁶ steps in `make verify`-size; here 2·10⁵ steps per scheme to keep the
  // test at ~1 s (the rounding walk grows like √steps: 1e-11 at 10⁶ has the
  // same margin scaled by √5 ≈ 2.2, so the bound here is 1e-11/2.2 ≈ 4.5e-12).
  System sys = erase_lie(so3_bm(0.7), "so3");
  Philox rng(4);
  const int steps = 200000;
  const double h = 1e-3;
  for (const char* name : {"lie-euler", "rkmk"}) {
    auto sch = make_scheme(name);
    sch->check(sys);
    VecX x = Eigen::Map<const VecX>(MatX::Identity(3, 3).eval().data(), 9);
    Workspace ws;
    Increment inc;
    for (int s = 0; s < steps; ++s) {
      draw_increment(rng, RandomKind::gaussian, 0, s, h, 3, inc);
      sch->step(sys, {}, s * h, h, inc, x, ws);
    }
    MatX g = Eigen::Map<const MatX>(x.data(), 3, 3);
    EXPECT_LE(orthogonality_defect(g), 4.5e-12) << name;
  }
  // negative control: Euler–Maruyama in R⁹ leaves SO(3) at once
  auto em = make_scheme("euler-maruyama");
  VecX x = Eigen::Map<const VecX>(MatX::Identity(3, 3).eval().data(), 9);
  Workspace ws;
  Increment inc;
  for (int s = 0; s < 2000; ++s) {
    draw_increment(rng, RandomKind::gaussian, 0, s, h, 3, inc);
    em->step(sys, {}, s * h, h, inc, x, ws);
  }
  EXPECT_GT(orthogonality_defect(Eigen::Map<const MatX>(x.data(), 3, 3)), 1e-3);
}

TEST(StrongOrder, GbmQuickCheck) {
  // GBM dX = μX dt + σX dW, exact X_T = X0 exp((μ − σ²/2)T + σW_T), coupled on
  // the same Brownian path over 5 dyadic levels (bridge refinement).  The
  // fitted slope of log2 RMS error must be within 0.2 of the declared order
  // (EM ½, Milstein and Euler–Heun 1, SRK1.5 1.5) with 400 paths: the bootstrap
  // sd of such slopes is ≈ 0.05 (measured by bench/orders), so 0.2 is 4 sd.
  const double mu = 0.8, sig = 0.6, T = 1.0, x0v = 1.0;
  System sys = erase(test_systems::gbm(mu, sig), "gbm");
  Philox rng(2024);
  const int M = 400, L = 5;
  for (auto [name, order] : std::vector<std::pair<std::string, double>>{
           {"euler-maruyama", 0.5}, {"milstein", 1.0}, {"euler-heun", 1.0}, {"srk15", 1.5}}) {
    auto sch = make_scheme(name);
    std::vector<double> mse(L, 0.0);
    for (int p = 0; p < M; ++p) {
      BrownianPath path(rng, p, 1, 0.0, T, 4);
      for (int l = 1; l < L; ++l) path.refine();
      const double exact = x0v * std::exp((mu - 0.5 * sig * sig) * T + sig * path.total(0)(0));
      for (int l = 0; l < L; ++l) {
        VecX x = solve_on_path(sys, *sch, {}, VecX::Constant(1, x0v), path, l, 0.0);
        mse[l] += (x(0) - exact) * (x(0) - exact) / M;
      }
    }
    // least-squares slope of log2 RMS error against level
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int l = 0; l < L; ++l) {
      const double y = 0.5 * std::log2(mse[l]);
      sx += l;
      sy += y;
      sxx += l * l;
      sxy += l * y;
    }
    const double slope = -(L * sxy - sx * sy) / (L * sxx - sx * sx);
    EXPECT_NEAR(slope, order, 0.2) << name;
  }
}
