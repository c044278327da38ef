// The batch engine (static_sde.hpp, batch_random.hpp, batch_engine.hpp):
// the StaticSde concept, Philox4x32-10 against Random123, batch kernels
// against the scalar reference, thread-count invariance, the adapter onto
// System, and statistics against known expectations.
#include <gtest/gtest.h>

#include <Random123/philox.h>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "nhdiff/stochastic/batch_engine.hpp"
#include "workloads.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;
using nhdiff::simd::Batch;

namespace {
struct NotAnSde {
  static constexpr int dim = 2;
};
struct MissingNoise {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::scalar;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return x;
  }
};

struct Additive {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::additive;
  static constexpr Calculus calculus = Calculus::ito;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(0.0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>&) const {
    return Eigen::Matrix<S, 1, 1>(S(1.0));
  }
  template <class S>
  auto in_domain(const Eigen::Matrix<S, 1, 1>& x) const {
    return x(0) > S(0.0);
  }
};
struct Position {
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> operator()(const T&, const Eigen::Matrix<S, 5, 1>& x) const {
    return Eigen::Matrix<S, 2, 1>(x(2), x(3));
  }
};

bool bitwise_equal(const MatX& a, const MatX& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}
}  // namespace

static_assert(StaticSde<workloads::NoisyWheels>);
static_assert(StaticSde<workloads::Snakeboard>);
static_assert(StaticSde<workloads::Gbm>);
static_assert(!StaticSde<NotAnSde>);
static_assert(!StaticSde<MissingNoise>);
static_assert(HasBreakpoints<workloads::NoisyWheels> && !HasBreakpoints<workloads::Snakeboard>);
static_assert(HasDomain<workloads::Gbm> && !HasDomain<workloads::NoisyWheels>);
static_assert(BatchNormals::kChunk % simd::kWidth == 0);
static_assert(HasCoefficients<workloads::NoisyWheels> && HasCoefficients<workloads::Snakeboard> &&
              !HasCoefficients<workloads::Gbm>);

TEST(StaticSde, CoefficientsEqualSeparateDriftAndNoise) {
  // The optional combined member must agree with drift and noise exactly
  // (same arithmetic, shared subexpressions), for doubles and batches.
  auto check = [](const auto& m, double t) {
    using M = std::decay_t<decltype(m)>;
    StateOf<M, double> x = M::start();
    x(4) += 0.3;
    x(0) += 0.2;
    const auto c = m.coefficients(t, x);
    EXPECT_EQ(c.drift, m.drift(t, x));
    EXPECT_EQ(c.noise, m.noise(t, x));
    StateOf<M, Batch> xb;
    for (int i = 0; i < M::dim; ++i) xb(i) = Batch(x(i));
    const auto cb = m.coefficients(t, xb);
    const StateOf<M, Batch> db = m.drift(t, xb);
    for (int i = 0; i < M::dim; ++i) EXPECT_EQ(cb.drift(i).get(0), db(i).get(0));
  };
  check(workloads::NoisyWheels{}, 0.7);
  check(workloads::NoisyWheels{}, 2.9);  // after the breakpoint
  check(workloads::Snakeboard{}, 0.4);
}

TEST(BatchRandom, PhiloxMatchesRandom123BitForBit) {
  std::mt19937_64 gen(12);
  constexpr int L = 16;
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::uint64_t key = gen();
    std::uint32_t c[4][L];
    r123::Philox4x32::ctr_type ref[L];
    for (int l = 0; l < L; ++l)
      for (int w = 0; w < 4; ++w) {
        // Mix random words with edge values (0, all ones).
        const std::uint32_t v =
            (trial % 7 == 0) ? (l % 2 ? 0u : ~0u) : static_cast<std::uint32_t>(gen());
        c[w][l] = v;
        ref[l][w] = v;
      }
    philox4x32_10<L>(c, static_cast<std::uint32_t>(key), static_cast<std::uint32_t>(key >> 32));
    r123::Philox4x32 philox;
    const r123::Philox4x32::key_type k = {
        {static_cast<std::uint32_t>(key), static_cast<std::uint32_t>(key >> 32)}};
    for (int l = 0; l < L; ++l) {
      const auto r = philox(ref[l], k);
      for (int w = 0; w < 4; ++w) {
        ASSERT_EQ(c[w][l], r[w]) << "trial " << trial << " lane " << l << " word " << w;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 200 * L * 4);
}

TEST(BatchRandom, UniformsStayInsideTheOpenInterval) {
  EXPECT_EQ(uniform_open52(0u, 0u), 0x1p-53);
  EXPECT_EQ(uniform_open52(~0u, ~0u), 1.0 - 0x1p-53);
  EXPECT_GT(uniform_open52(~0u, ~0u), 0.0);
  EXPECT_LT(uniform_open52(~0u, ~0u), 1.0);
}

TEST(BatchRandom, LogPositiveIsWithinAnUlpOfTheCLibrary) {
  // Uniforms of the engine's form, powers of two, values near 1 and the
  // reduction boundary √2, and a wide log-uniform sweep.
  std::mt19937_64 g(3);
  double worst = 0;
  auto check = [&](double x) {
    const double ref = std::log(x), got = log_positive(x);
    const double ulp = std::nextafter(std::abs(ref), INFINITY) - std::abs(ref);
    // A NaN from log_positive must not vanish in the maximum (std::max
    // would drop it): !(e <= worst) keeps it.
    if (ref != 0) {
      const double e = std::abs(got - ref) / ulp;
      if (!(e <= worst)) worst = e;
    } else
      EXPECT_EQ(got, 0.0);
  };
  for (int i = 0; i < 200000; ++i) {
    check(uniform_open52(static_cast<std::uint32_t>(g()), static_cast<std::uint32_t>(g())));
    check(std::ldexp(1.0 + (g() >> 11) * 0x1p-53, static_cast<int>(g() % 2000) - 1000));
  }
  for (double x : {1.0, 2.0, 0.5, 0x1p-53, 1.0 - 0x1p-53, 1.0 + 0x1p-52, 1.4142135623730951,
                   1.4142135623730949, 0.7071067811865476, 1e-300, 1e300})
    check(x);
  // fdlibm's bound is < 1 ulp from the true value and glibc's log is
  // within ½ ulp, so the two may differ by one ulp, not more.
  EXPECT_LE(worst, 1.0);
}

TEST(BatchRandom, BatchNormalsEqualScalarNormalsToRounding) {
  const BatchNormals rng(2024);
  constexpr int n = 64, k = 3;
  std::vector<double> zb(k * n), zs(k * n);
  for (std::uint64_t step : {0ull, 1ull, 977ull, 4000000000ull}) {
    rng.generate<Batch>(1000, n, step, k, zb.data(), n);
    rng.generate<double>(1000, n, step, k, zs.data(), n);
    for (int i = 0; i < k * n; ++i) EXPECT_NEAR(zb[i], zs[i], 1e-14 * (1 + std::abs(zs[i])));
  }
  // A pure function of (seed, path, step): paths 1016.. from a later start agree.
  std::vector<double> zc(k * 16);
  rng.generate<Batch>(1016, 16, 977, k, zc.data(), 16);
  rng.generate<Batch>(1000, n, 977, k, zb.data(), n);
  for (int j = 0; j < k; ++j)
    for (int l = 0; l < 16; ++l) EXPECT_EQ(zc[j * 16 + l], zb[j * n + 16 + l]);
}

TEST(BatchRandom, NormalsHaveUnitVarianceAndNoCorrelation) {
  // 2·10⁵ normals: mean, variance and the lag correlation of the pair within
  // 5 standard errors (se of mean 1/√N, of variance √(2/N), of a product 1/√N).
  const BatchNormals rng(7);
  constexpr int n = 1024, k = 2, steps = 100;
  std::vector<double> z(k * n);
  double s1 = 0, s2 = 0, s12 = 0, s4 = 0;
  for (int s = 0; s < steps; ++s) {
    rng.generate<Batch>(0, n, s, k, z.data(), n);
    for (int l = 0; l < n; ++l) {
      const double a = z[l], b = z[n + l];
      s1 += a + b;
      s2 += a * a + b * b;
      s4 += a * a * a * a + b * b * b * b;
      s12 += a * b;
    }
  }
  const double N = 2.0 * n * steps;
  EXPECT_LT(std::abs(s1 / N), 5 / std::sqrt(N));
  EXPECT_LT(std::abs(s2 / N - 1), 5 * std::sqrt(2 / N));
  EXPECT_LT(std::abs(s4 / N - 3), 5 * std::sqrt(96 / N));  // Var z⁴ = 105 − 9
  EXPECT_LT(std::abs(s12 / (N / 2)), 5 / std::sqrt(N / 2));
}

TEST(BatchEngine, BatchKernelEqualsScalarReferenceToRounding) {
  // The same block advanced with batches and with S = double: identical
  // increments, transcendental functions differing by an ulp or so.
  const std::vector<double> grid = make_grid(0.0, workloads::NoisyWheels::t_end(), 200, {});
  const BatchNormals rng(5);
  auto check = [&](const auto& m, const auto& x0, BatchScheme sch) {
    using M = std::decay_t<decltype(m)>;
    PathBlock<M> a(32), b(32);
    a.fill(x0);
    b.fill(x0);
    advance_block<Batch>(m, sch, grid, 0, 200, rng, 77, a);
    advance_block<double>(m, sch, grid, 0, 200, rng, 77, b);
    double worst = 0;
    for (int l = 0; l < 32; ++l) {
      EXPECT_EQ(a.alive()[l], 1.0);
      // maxCoeff and std::max drop NaN: require finite states first.
      EXPECT_TRUE(a.state(l).allFinite() && b.state(l).allFinite()) << "lane " << l;
      worst = std::max(worst, (a.state(l) - b.state(l)).cwiseAbs().maxCoeff() /
                                  (1 + b.state(l).cwiseAbs().maxCoeff()));
    }
    EXPECT_LT(worst, 1e-11);
    EXPECT_GT((a.state(0) - x0).norm(), 1e-3);  // the paths did move
  };
  check(workloads::NoisyWheels{}, workloads::NoisyWheels::start(), BatchScheme::euler_heun);
  check(workloads::Snakeboard{}, workloads::Snakeboard::start(), BatchScheme::euler_maruyama);
}

TEST(BatchEngine, RunnerOnBatchesEqualsRunnerOnScalarsToRounding) {
  BatchOptions o;
  o.paths = 200;
  o.steps = 100;
  o.t_end = 1.0;
  o.times = {0.5, 1.0};
  o.seed = 3;
  o.block = 64;
  const workloads::Snakeboard m;
  const EnsembleResult a = run_batch_ensemble<Batch>(m, m.start(), o);
  const EnsembleResult b = run_batch_ensemble<double>(m, m.start(), o);
  EXPECT_LT((a.mean - b.mean).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.stderr_ - b.stderr_).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(BatchEngine, BitwiseIdenticalForOneTwoAndThreeThreads) {
  BatchOptions o;
  o.paths = 3000;  // not a multiple of the block: the last block is partial
  o.steps = 60;
  o.t_end = 1.0;
  o.times = {0.3, 0.65, 1.0};
  o.seed = 99;
  o.block = 64;
  const workloads::Snakeboard m;
  auto run = [&](int th) {
    o.threads = th;
    return run_batch_ensemble(m, m.start(), o);
  };
  const EnsembleResult r1 = run(1), r2 = run(2), r3 = run(3);
  for (const EnsembleResult* r : {&r2, &r3}) {
    EXPECT_TRUE(bitwise_equal(r1.mean, r->mean));
    EXPECT_TRUE(bitwise_equal(r1.stderr_, r->stderr_));
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(bitwise_equal(r1.cov[i], r->cov[i]));
  }
  EXPECT_EQ(r1.survivors[2], 3000);
}

// The batch engine runs on the type-erased engine's driver: a run cancelled
// midway keeps its finished blocks in the checkpoint, and the resumed run
// (another thread count) ends bitwise equal to the uninterrupted one.
TEST(BatchEngine, CheckpointResumeEndsBitwiseEqual) {
  const workloads::NoisyWheels m;
  EnsembleOptions o;
  o.paths =
      64 * 400 + 7;  // ~0.4 s on one thread: the cancel at the first poll (50 ms) comes midway
  o.steps = 200;
  o.t_end = 1.0;
  o.times = {0.5, 1.0};
  o.seed = 11;
  o.threads = 2;
  const EnsembleResult full = run_batch_ensemble(m, m.start(), o, BatchScheme::automatic);
  const std::string file = ::testing::TempDir() + "batch_resume.ckpt";
  std::remove(file.c_str());
  EnsembleOptions c = o;
  c.checkpoint = file;
  c.checkpoint_key = "wheels test";
  c.checkpoint_group = 4;
  c.threads = 1;
  std::atomic<int> polls{0};
  c.cancel = [&] { return ++polls > 0; };  // stop at the first poll
  EXPECT_THROW((void)run_batch_ensemble(m, m.start(), c, BatchScheme::automatic), Cancelled);
  EnsembleOptions r = c;
  r.cancel = nullptr;
  r.resume = true;
  r.threads = 2;
  const EnsembleResult resumed = run_batch_ensemble(m, m.start(), r, BatchScheme::automatic);
  ASSERT_EQ(resumed.mean.rows(), 2);
  EXPECT_TRUE(bitwise_equal(full.mean, resumed.mean));
  EXPECT_TRUE(bitwise_equal(full.stderr_, resumed.stderr_));
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(bitwise_equal(full.cov[i], resumed.cov[i]));
  // Another key is refused, naming the difference.
  EnsembleOptions k = r;
  k.checkpoint_key = "other";
  try {
    (void)run_batch_ensemble(m, m.start(), k, BatchScheme::automatic);
    ADD_FAILURE() << "a checkpoint with another key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other arguments"), std::string::npos) << e.what();
  }
  std::remove(file.c_str());
}

// What `mpirun -np K` does, in one process, on batch kernels.
TEST(BatchEngine, SplitOverProcessesMergesToTheSameNumbers) {
  const workloads::NoisyWheels m;
  EnsembleOptions o;
  o.paths = 64 * 13 + 5;
  o.steps = 40;
  o.t_end = 1.0;
  o.seed = 3;
  const EnsembleResult one = run_batch_ensemble(m, m.start(), o, BatchScheme::automatic);
  for (int K : {2, 3}) {
    std::vector<std::string> blobs(K);
    for (int part = K - 1; part >= 0; --part) {
      EnsembleOptions p = o;
      p.parts = K;
      p.part = part;
      p.threads = 1 + part % 2;
      p.gather = [&, part](const std::string& mine) {
        blobs[part] = mine;
        return part == 0 ? blobs : std::vector<std::string>{};
      };
      const EnsembleResult r = run_batch_ensemble(m, m.start(), p, BatchScheme::automatic);
      if (part == 0) {
        EXPECT_TRUE(bitwise_equal(one.mean, r.mean));
        EXPECT_TRUE(bitwise_equal(one.cov[0], r.cov[0]));
      } else {
        EXPECT_EQ(r.paths, 0);
      }
    }
  }
}

// A per-path output map (EnsembleOptions::observe) equals the compiled one.
struct ProductObs {
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> operator()(const T&, const Eigen::Matrix<S, 5, 1>& x) const {
    Eigen::Matrix<S, 2, 1> y;
    y << x(2) * x(3), x(4);
    return y;
  }
};
TEST(BatchEngine, DynamicObservableEqualsCompiledObservable) {
  const workloads::NoisyWheels m;
  EnsembleOptions o;
  o.paths = 500;
  o.steps = 30;
  o.t_end = 1.0;
  o.seed = 5;
  o.observe_dim = 2;
  o.observe = [](double, const VecX& x, VecX& y) {
    y.resize(2);
    y << x(2) * x(3), x(4);
  };
  const EnsembleResult a = run_batch_ensemble(m, m.start(), o, BatchScheme::automatic);
  EnsembleOptions c = o;
  c.observe = nullptr;
  const EnsembleResult b =
      run_batch_ensemble(m, m.start(), c, BatchScheme::automatic, ProductObs{});
  EXPECT_TRUE(bitwise_equal(a.mean, b.mean));
  EnsembleOptions bad = o;
  bad.record_paths = 3;
  EXPECT_THROW((void)run_batch_ensemble(m, m.start(), bad, BatchScheme::automatic), InputError);
  bad = o;
  bad.batch = 10;
  EXPECT_THROW((void)run_batch_ensemble(m, m.start(), bad, BatchScheme::automatic), InputError);
}

TEST(BatchEngine, GbmMeanMatchesTheSchemeAndTheExactExpectation) {
  // Euler–Heun on dX = μX dt + σX∘dW multiplies X by 1 + k + k²/2 with
  // k = μh + σΔW, so E X_T = x0 (1 + μh + σ²h/2 + μ²h²/2)^N exactly for the
  // scheme (checked at 4 standard errors); the exact SDE mean
  // x0 e^{(μ+σ²/2)T} differs from it by the weak bias (here ≈ 1.6e-4, budget
  // = that bias, computed) plus the same 4 standard errors.
  const workloads::Gbm m;
  BatchOptions o;
  o.paths = 200000;
  o.steps = 50;
  o.t_end = 1.0;
  o.seed = 11;
  o.threads = 2;
  Eigen::Matrix<double, 1, 1> x0(1.0);
  const EnsembleResult r = run_batch_ensemble(m, x0, o);
  const double h = 1.0 / o.steps;
  const double scheme_mean =
      std::pow(1 + m.mu * h + 0.5 * m.sigma * m.sigma * h + 0.5 * m.mu * m.mu * h * h, o.steps);
  const double exact = std::exp(m.mu + 0.5 * m.sigma * m.sigma);
  const double se = r.stderr_(0, 0);
  EXPECT_GT(se, 0.0);
  EXPECT_LT(se, 3e-3);
  EXPECT_LT(std::abs(r.mean(0, 0) - scheme_mean), 4 * se);
  EXPECT_LT(std::abs(r.mean(0, 0) - exact), 4 * se + std::abs(scheme_mean - exact));
  EXPECT_EQ(r.survivors[0], o.paths);
}

TEST(BatchEngine, StopsPathsThatLeaveTheDomain) {
  // GBM with huge noise on a coarse grid: Euler–Heun's factor 1 + k + k²/2
  // is positive, so paths never cross 0 — but a system with x ↦ x + σ ΔW
  // (additive) started at 0.05 does leave (0, ∞).
  static_assert(StaticSde<Additive> && HasDomain<Additive>);
  BatchOptions o;
  o.paths = 4000;
  o.steps = 100;
  o.t_end = 1.0;
  o.times = {0.5, 1.0};
  o.block = 64;
  Eigen::Matrix<double, 1, 1> x0(0.05);
  const EnsembleResult r = run_batch_ensemble(Additive{}, x0, o);
  // P(τ ≤ 1) for Brownian motion from 0.05 to hit 0 is 2Φ(−0.05) ≈ 0.96.
  // Monitoring only at the 100 grid points sees fewer crossings; the
  // Broadie–Glasserman–Kou correction shifts the barrier by 0.5826·√Δt ≈
  // 0.058, giving ≈ 2Φ(−0.108) ≈ 0.914.  With 4000 paths the standard error
  // is √(0.914·0.086/4000) ≈ 0.0044, so 0.85 lies ~14 standard errors below
  // the expected value and also allows for the O(Δt) error of that correction.
  EXPECT_GT(r.p_stopped(1), 0.85);
  EXPECT_LE(r.p_stopped(1), 1.0);
  EXPECT_GE(r.p_stopped(1), r.p_stopped(0));
  EXPECT_EQ(r.survivors[1] + std::llround(r.p_stopped(1) * o.paths), o.paths);
  EXPECT_GT(r.mean(1, 0), 0.0);  // survivors are positive
}

TEST(BatchEngine, RefusesSrk15OnGeneralNoiseAndABadBlock) {
  BatchOptions o;
  o.paths = 16;
  o.scheme = BatchScheme::srk15;
  try {
    (void)run_batch_ensemble(workloads::NoisyWheels{}, workloads::NoisyWheels::start(), o);
    ADD_FAILURE() << "srk15 ran W1's general noise";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("srk15 needs additive, scalar or diagonal noise"),
              std::string::npos)
        << e.what();
  }
  o.scheme = BatchScheme::automatic;
  o.block = 10;  // not a multiple of the Philox chunk
  EXPECT_THROW(run_batch_ensemble(workloads::Gbm{}, Eigen::Matrix<double, 1, 1>(1.0), o),
               InputError);
}

TEST(BatchEngine, CancellationStopsTheRun) {
  std::atomic<bool> stop{true};
  BatchOptions o;
  o.paths = 1 << 20;
  o.steps = 1000;
  o.cancel = &stop;
  EXPECT_THROW(run_batch_ensemble(workloads::Snakeboard{}, workloads::Snakeboard::start(), o),
               Cancelled);
}

TEST(BatchEngine, ObservableIsEvaluatedOnBatches) {
  // y = (x, y) of the snakeboard equals the projection of the full state mean.
  BatchOptions o;
  o.paths = 500;
  o.steps = 50;
  o.seed = 4;
  const workloads::Snakeboard m;
  const EnsembleResult full = run_batch_ensemble(m, m.start(), o);
  const EnsembleResult pos = run_batch_ensemble(m, m.start(), o, Position{});
  ASSERT_EQ(pos.mean.cols(), 2);
  EXPECT_EQ(pos.mean(0, 0), full.mean(0, 2));
  EXPECT_EQ(pos.mean(0, 1), full.mean(0, 3));
}

TEST(StaticSdeAdapter, ToSystemEqualsTheHandWrittenSde) {
  // The same GBM through to_system and through make_sde + erase: the
  // existing engine gives the same statistics to rounding.
  const workloads::Gbm g;
  const System a = to_system<false>(g, "gbm-static");
  auto hand = make_sde(
      1, 1, NoiseClass::scalar, Calculus::stratonovich,
      [mu = g.mu](const auto&, const auto& x) { return decltype(x.eval())(mu * x); },
      [s = g.sigma](const auto&, const auto& x) { return decltype(x.eval())(s * x); });
  const System b = erase<false>(hand, "gbm-hand");
  EXPECT_EQ(a.dim, 1);
  EXPECT_EQ(a.noise_class, NoiseClass::scalar);
  EnsembleOptions o;
  o.paths = 4000;
  o.steps = 40;
  o.times = {0.5, 1.0};
  o.seed = 8;
  VecX x0(1);
  x0 << 1.0;
  for (const char* sch : {"euler-heun", "euler-maruyama", "milstein"}) {
    const EnsembleResult ra = run_ensemble(a, *make_scheme(sch), x0, o);
    const EnsembleResult rb = run_ensemble(b, *make_scheme(sch), x0, o);
    EXPECT_LT((ra.mean - rb.mean).cwiseAbs().maxCoeff(), 1e-13) << sch;
    EXPECT_LT((ra.stderr_ - rb.stderr_).cwiseAbs().maxCoeff(), 1e-13) << sch;
  }
  // The correction ½ σ² x by AD through the static functors.
  VecX c;
  a.correction(0.0, x0, c);
  EXPECT_NEAR(c(0), 0.5 * g.sigma * g.sigma, 1e-15);
}

TEST(StaticSdeAdapter, BatchEngineAgreesWithTheTypeErasedEngine) {
  // Different random streams, same law: means of W1 at T agree within
  // 5 combined standard errors (the same scheme and grid, so no bias term).
  const workloads::NoisyWheels m;
  const System sys = to_system<false>(m, "wheels");
  EXPECT_EQ(sys.breakpoints.size(), 1u);
  EnsembleOptions eo;
  eo.paths = 1500;
  eo.steps = 200;
  eo.t_end = m.t_end();
  eo.seed = 1;
  eo.threads = 2;
  VecX x0 = m.start();
  const EnsembleResult old_r = run_ensemble(sys, *make_scheme("euler-heun"), x0, eo);
  BatchOptions bo;
  bo.paths = 20000;
  bo.steps = 200;
  bo.t_end = m.t_end();
  bo.seed = 1;
  bo.threads = 2;
  const EnsembleResult new_r = run_batch_ensemble(m, m.start(), bo);
  ASSERT_EQ(old_r.grid.size(), new_r.grid.size());
  for (int c = 0; c < 5; ++c) {
    const double se = std::hypot(old_r.stderr_(0, c), new_r.stderr_(0, c));
    EXPECT_LT(std::abs(old_r.mean(0, c) - new_r.mean(0, c)), 5 * se + 1e-12) << "coord " << c;
  }
}

TEST(Workloads, FullLengthShortRunsAreFinite) {
  BatchOptions o;
  o.paths = 1024;
  o.steps = 1000;
  o.threads = 2;
  const workloads::NoisyWheels w1;
  o.t_end = w1.t_end();
  const EnsembleResult r1 = run_batch_ensemble(w1, w1.start(), o);
  EXPECT_TRUE(r1.mean.allFinite());
  EXPECT_EQ(r1.survivors[0], 1024);
  // the grid holds the breakpoint t1
  EXPECT_TRUE(std::any_of(r1.grid.begin(), r1.grid.end(),
                          [](double t) { return t == workloads::NoisyWheels::t1(); }));
  const workloads::Snakeboard w2;
  o.t_end = 1.0;
  const EnsembleResult r2 = run_batch_ensemble(w2, w2.start(), o);
  EXPECT_TRUE(r2.mean.allFinite() && r2.stderr_.allFinite());
  EXPECT_EQ(r2.survivors[0], 1024);
}
