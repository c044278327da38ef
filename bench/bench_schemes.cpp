// Google Benchmark suite: time per path-step of each scheme, through the
// ensemble runner (Philox increments, type-erased system, statistics), on
//   trig5  — a 5-dimensional trigonometric SDE with diagonal noise (every
//            scheme can run it, Milstein and SRK1.5 included),
//   wheels — the 5-dimensional noisy robot of Section 5.2 (general noise),
//   so3    — isotropic Brownian motion on SO(3) (Lie schemes and, as the
//            embedding control, Euler–Maruyama on R⁹),
// single thread and all threads, plus a plain per-path std::mt19937_64
// Euler–Heun loop on the same trig5 fields, hand-inlined, as the baseline:
// the counter s_per_path_step is comparable across rows.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <thread>

#include "nhdiff/mechanics/systems/wheels.hpp"
#include "nhdiff/stochastic/ensemble.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

namespace {

struct Trig5Drift {
  template <class S>
  Vec<S> operator()(const S&, const Vec<S>& x) const {
    using std::sin;
    Vec<S> v(5);
    for (int i = 0; i < 5; ++i) v(i) = sin(x((i + 1) % 5)) - 0.1 * x(i);
    return v;
  }
};
struct Trig5Noise {
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& x) const {
    using std::cos;
    Mat<S> B = Mat<S>::Zero(5, 5);
    for (int i = 0; i < 5; ++i) B(i, i) = 0.3 + 0.2 * cos(x(i));
    return B;
  }
};
const System& trig5() {
  static const System s = erase(
      make_sde(5, 5, NoiseClass::diagonal, Calculus::stratonovich, Trig5Drift{}, Trig5Noise{}),
      "trig5");
  return s;
}
const System& wheels() {
  static const System s = mechanics::wheels_system(mechanics::WheelsParams{});
  return s;
}
struct So3Drift {
  template <class S>
  Mat<S> operator()(const S&, const Mat<S>&) const {
    return Mat<S>::Zero(3, 3);
  }
};
struct So3Noise {
  template <class S>
  std::vector<Mat<S>> operator()(const S&, const Mat<S>&) const {
    const S z(0.0), o(0.8);
    return {hat(o, z, z), hat(z, o, z), hat(z, z, o)};
  }
};
const System& so3() {
  static const System s = [] {
    LieSde<So3Drift, So3Noise> l;
    l.N = 3;
    l.noise_dim = 3;
    l.noise_class = NoiseClass::general;
    return erase_lie(l, "so3");
  }();
  return s;
}

constexpr int kPaths = 512;
constexpr int kSteps = 100;

void run(benchmark::State& state, const System& sys, const char* scheme, VecX x0) {
  auto sch = make_scheme(scheme);
  EnsembleOptions o;
  o.paths = kPaths;
  o.steps = kSteps;
  o.t_end = 1.0;
  o.seed = 1;
  o.threads = static_cast<int>(state.range(0)) == 0
                  ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))
                  : static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto r = run_ensemble(sys, *sch, x0, o);
    benchmark::DoNotOptimize(r.mean.data());
  }
  state.counters["threads"] = o.threads;
  state.counters["s_per_path_step"] = benchmark::Counter(
      static_cast<double>(kPaths) * kSteps,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

VecX trig5_x0() { return VecX::Constant(5, 0.3); }
VecX wheels_x0() {
  VecX x(5);
  x << 0, 0, 1, 0, M_PI / 2;
  return x;
}
VecX so3_x0() { return Eigen::Map<const VecX>(MatX::Identity(3, 3).eval().data(), 9); }

#define NHDIFF_BENCH(NAME, SYS, SCHEME, X0)                       \
  void NAME(benchmark::State& s) { run(s, SYS(), SCHEME, X0()); } \
  BENCHMARK(NAME)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()

NHDIFF_BENCH(trig5_euler_maruyama, trig5, "euler-maruyama", trig5_x0);
NHDIFF_BENCH(trig5_euler_heun, trig5, "euler-heun", trig5_x0);
NHDIFF_BENCH(trig5_milstein, trig5, "milstein", trig5_x0);
NHDIFF_BENCH(trig5_srk15, trig5, "srk15", trig5_x0);
NHDIFF_BENCH(trig5_weak2, trig5, "weak2", trig5_x0);
NHDIFF_BENCH(wheels_euler_maruyama, wheels, "euler-maruyama", wheels_x0);
NHDIFF_BENCH(wheels_euler_heun, wheels, "euler-heun", wheels_x0);
NHDIFF_BENCH(wheels_weak2, wheels, "weak2", wheels_x0);
NHDIFF_BENCH(so3_lie_euler, so3, "lie-euler", so3_x0);
NHDIFF_BENCH(so3_rkmk, so3, "rkmk", so3_x0);
NHDIFF_BENCH(so3_euler_maruyama_embedding, so3, "euler-maruyama", so3_x0);

// Baseline: plain loop, one std::mt19937_64 per path, Euler–Heun on the
// trig5 fields written out by hand (no type erasure, no statistics beyond a
// running sum), single thread.
void baseline_mt19937_trig5_heun(benchmark::State& state) {
  for (auto _ : state) {
    double sum = 0;
    for (int p = 0; p < kPaths; ++p) {
      std::mt19937_64 g(1000 + p);
      std::normal_distribution<double> N;
      double x[5], y[5], a[5], a2[5], b[5], b2[5], dW[5];
      for (double& v : x) v = 0.3;
      const double h = 1.0 / kSteps, sh = std::sqrt(h);
      for (int s = 0; s < kSteps; ++s) {
        for (int i = 0; i < 5; ++i) dW[i] = sh * N(g);
        for (int i = 0; i < 5; ++i) {
          a[i] = std::sin(x[(i + 1) % 5]) - 0.1 * x[i];
          b[i] = 0.3 + 0.2 * std::cos(x[i]);
          y[i] = x[i] + h * a[i] + b[i] * dW[i];
        }
        for (int i = 0; i < 5; ++i) {
          a2[i] = std::sin(y[(i + 1) % 5]) - 0.1 * y[i];
          b2[i] = 0.3 + 0.2 * std::cos(y[i]);
        }
        for (int i = 0; i < 5; ++i) x[i] += 0.5 * h * (a[i] + a2[i]) + 0.5 * (b[i] + b2[i]) * dW[i];
      }
      sum += x[0];
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["threads"] = 1;
  state.counters["s_per_path_step"] = benchmark::Counter(
      static_cast<double>(kPaths) * kSteps,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(baseline_mt19937_trig5_heun)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
