// Batch engine benchmark (issue #12): ns per path-step on the two workloads
// of bench/workloads.hpp for
//   batch   — the batch engine (run_batch_ensemble) on the generic functor,
//   erased  — the current public API: to_system (= erase) → run_ensemble,
//   odeint  — a per-path loop in the style of Boost.Odeint's stochastic_euler
//             example: an Odeint stepper (stepper_tag, do_step) on a
//             boost::array state, std::mt19937_64 + std::normal_distribution,
//   floor   — only what every implementation must do per path-step: the
//             Philox normals and the model's sincos calls, vectorised
//             (W1/Euler–Heun: 2 normals + 2 sincos θ; W2/Euler–Maruyama:
//             2 normals + sincos φ + sincos θ),
// on one thread and on two.  After the Google Benchmark run the ratios to
// odeint and floor are printed.
//
//   bench_engine [google benchmark flags]
//   bench_engine --performance-md=FILE [--mean-paths=N]
//       times every row itself (best of 3), runs the engine's cross-check
//       means of (x_T, y_T) with N paths per workload, and writes FILE.
#include <benchmark/benchmark.h>

#include <boost/array.hpp>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include "nhdiff/stochastic/batch_engine.hpp"
#include "workloads.hpp"

#ifndef NHDIFF_BENCH_FLAGS
#define NHDIFF_BENCH_FLAGS "unknown"
#endif

using namespace nhdiff;
using namespace nhdiff::stochastic;
using nhdiff::simd::Batch;

namespace {

// ---- workload set-up -------------------------------------------------------
enum class Workload { w1, w2 };
const char* name_of(Workload w) { return w == Workload::w1 ? "W1-wheels" : "W2-snakeboard"; }

double t_end_of(Workload w) { return w == Workload::w1 ? workloads::NoisyWheels::t_end() : 1.0; }
constexpr int kSteps = 1000;

std::vector<double> grid_of(Workload w) {
  std::vector<double> bp;
  if (w == Workload::w1) bp = workloads::NoisyWheels{}.breakpoints();
  return make_grid(0.0, t_end_of(w), kSteps, bp);
}
int steps_of(Workload w) { return static_cast<int>(grid_of(w).size()) - 1; }

template <class F>
decltype(auto) with_model(Workload w, F&& f) {
  if (w == Workload::w1) return f(workloads::NoisyWheels{});
  return f(workloads::Snakeboard{});
}

// ---- (i) batch engine ------------------------------------------------------
struct XY {
  template <class S, class T>
  Eigen::Matrix<S, 2, 1> operator()(const T&, const Eigen::Matrix<S, 5, 1>& x) const {
    return Eigen::Matrix<S, 2, 1>(x(2), x(3));
  }
};
EnsembleResult run_batch(Workload w, std::int64_t paths, int threads, std::uint64_t seed = 1) {
  BatchOptions o;
  o.paths = paths;
  o.steps = kSteps;
  o.t_end = t_end_of(w);
  o.seed = seed;
  o.threads = threads;
  return with_model(w, [&](const auto& m) { return run_batch_ensemble(m, m.start(), o, XY{}); });
}

// ---- (ii) the type-erased engine ----------------------------------------------
const System& erased(Workload w) {
  static const System s1 = to_system<false>(workloads::NoisyWheels{}, "wheels");
  static const System s2 = to_system<false>(workloads::Snakeboard{}, "snakeboard");
  return w == Workload::w1 ? s1 : s2;
}
EnsembleResult run_erased(Workload w, std::int64_t paths, int threads) {
  EnsembleOptions o;
  o.paths = paths;
  o.steps = kSteps;
  o.t_end = t_end_of(w);
  o.seed = 1;
  o.threads = threads;
  const VecX x0 = with_model(w, [](const auto& m) { return VecX(m.start()); });
  return run_ensemble(erased(w), *make_scheme(w == Workload::w1 ? "euler-heun" : "euler-maruyama"),
                      x0, o);
}

// ---- (iii) Boost.Odeint-style per-path loop ---------------------------------------
using state5 = boost::array<double, 5>;

/// The model's drift and noise on boost::array states (the generic functor
/// instantiated for double, through Eigen maps).
template <class M>
struct OdeintDet {
  M m;
  void operator()(const state5& x, state5& dxdt, double t) const {
    Eigen::Map<Eigen::Matrix<double, 5, 1>>(dxdt.data()) = m.drift(
        t, Eigen::Matrix<double, 5, 1>(Eigen::Map<const Eigen::Matrix<double, 5, 1>>(x.data())));
  }
};
template <class M>
struct OdeintStoch {
  M m;
  void operator()(const state5& x, boost::array<state5, 2>& B, double t) const {
    const Eigen::Matrix<double, 5, 2> b = m.noise(
        t, Eigen::Matrix<double, 5, 1>(Eigen::Map<const Eigen::Matrix<double, 5, 1>>(x.data())));
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 5; ++i) B[j][i] = b(i, j);
  }
};

/// Odeint stepper, Euler–Maruyama, as in the stochastic_euler example (the
/// normals drawn by the stepper from a per-thread std::mt19937_64).
class stochastic_euler {
 public:
  typedef state5 state_type;
  typedef state5 deriv_type;
  typedef double value_type;
  typedef double time_type;
  typedef unsigned short order_type;
  typedef boost::numeric::odeint::stepper_tag stepper_category;
  static order_type order() { return 1; }
  explicit stochastic_euler(std::mt19937_64& rng) : rng_(&rng) {}
  template <class System>
  void do_step(System system, state_type& x, time_type t, time_type dt) const {
    deriv_type det;
    boost::array<state5, 2> B;
    system.first(x, det, t);
    system.second(x, B, t);
    const double s = std::sqrt(dt), z0 = dist_(*rng_), z1 = dist_(*rng_);
    for (std::size_t i = 0; i < x.size(); ++i)
      x[i] += dt * det[i] + s * (B[0][i] * z0 + B[1][i] * z1);
  }

 private:
  std::mt19937_64* rng_;
  mutable std::normal_distribution<double> dist_;
};

/// Odeint stepper, Euler–Heun (Stratonovich), same conventions.
class stochastic_heun {
 public:
  typedef state5 state_type;
  typedef state5 deriv_type;
  typedef double value_type;
  typedef double time_type;
  typedef unsigned short order_type;
  typedef boost::numeric::odeint::stepper_tag stepper_category;
  static order_type order() { return 1; }
  explicit stochastic_heun(std::mt19937_64& rng) : rng_(&rng) {}
  template <class System>
  void do_step(System system, state_type& x, time_type t, time_type dt) const {
    deriv_type a, a2;
    state_type y;
    boost::array<state5, 2> B, B2;
    const double s = std::sqrt(dt), z0 = s * dist_(*rng_), z1 = s * dist_(*rng_);
    system.first(x, a, t);
    system.second(x, B, t);
    for (std::size_t i = 0; i < 5; ++i) y[i] = x[i] + dt * a[i] + B[0][i] * z0 + B[1][i] * z1;
    const double te = std::nextafter(t + dt, t);
    system.first(y, a2, te);
    system.second(y, B2, te);
    for (std::size_t i = 0; i < 5; ++i)
      x[i] +=
          0.5 * dt * (a[i] + a2[i]) + 0.5 * ((B[0][i] + B2[0][i]) * z0 + (B[1][i] + B2[1][i]) * z1);
  }

 private:
  std::mt19937_64* rng_;
  mutable std::normal_distribution<double> dist_;
};

template <class Stepper, class M>
double odeint_paths(const M& m, const std::vector<double>& grid, std::int64_t paths,
                    std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Stepper st(rng);
  const auto system = std::make_pair(OdeintDet<M>{m}, OdeintStoch<M>{m});
  double acc = 0;
  for (std::int64_t p = 0; p < paths; ++p) {
    state5 x;
    const auto x0 = m.start();
    for (int i = 0; i < 5; ++i) x[i] = x0(i);
    for (std::size_t s = 0; s + 1 < grid.size(); ++s)
      st.do_step(system, x, grid[s], grid[s + 1] - grid[s]);
    acc += x[2] + x[3];
  }
  return acc;
}
double run_odeint(Workload w, std::int64_t paths, int threads) {
  const std::vector<double> grid = grid_of(w);
  std::vector<double> acc(threads, 0.0);
  auto job = [&](int k) {
    const std::int64_t n = paths / threads + (k < paths % threads ? 1 : 0);
    acc[k] = w == Workload::w1
                 ? odeint_paths<stochastic_heun>(workloads::NoisyWheels{}, grid, n, 100 + k)
                 : odeint_paths<stochastic_euler>(workloads::Snakeboard{}, grid, n, 100 + k);
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(job, k);
  job(0);
  for (auto& t : pool) t.join();
  double s = 0;
  for (double a : acc) s += a;
  return s;
}

// ---- (iv) the floor -----------------------------------------------------------------
/// Philox normals + the model's sincos calls per path-step, in blocks of 256
/// lanes, the angles fed by the normals so nothing is optimised away.
[[gnu::flatten]] double floor_block(Workload w, std::uint64_t p0, const std::vector<double>& grid,
                                    PathBlock<workloads::Snakeboard>& blk) {
  constexpr int W = simd::kWidth;
  const int n = blk.size();
  const BatchNormals rng(1);
  double* th = blk.coord(4);
  double* ph = blk.coord(0);
  std::fill_n(th, n, 0.5);
  std::fill_n(ph, n, 0.1);
  double* z = blk.normals();
  for (std::size_t s = 0; s + 1 < grid.size(); ++s) {
    rng.generate<Batch>(p0, n, s, 2, z, n);
    for (int l = 0; l < n; l += W) {
      Batch a = Batch::load_unaligned(th + l), b = Batch::load_unaligned(ph + l);
      const Batch z0 = Batch::load_unaligned(z + l), z1 = Batch::load_unaligned(z + n + l);
      if (w == Workload::w1) {
        const auto s1 = xsimd::sincos(a);
        const auto s2 = xsimd::sincos(a + 0.01 * z1);
        a += 0.01 * z0 + 1e-3 * (s1.first + s2.second);
      } else {
        const auto s1 = xsimd::sincos(b);
        const auto s2 = xsimd::sincos(a);
        b += 0.01 * z0 + 1e-3 * s1.first * s2.second;
        a += 0.01 * z1 + 1e-3 * s2.first * s1.second;
      }
      a.store_unaligned(th + l);
      b.store_unaligned(ph + l);
    }
  }
  double acc = 0;
  for (int l = 0; l < n; ++l) acc += th[l] + ph[l];
  return acc;
}
double run_floor(Workload w, std::int64_t paths, int threads) {
  const std::vector<double> grid = grid_of(w);
  constexpr int B = 256;
  const std::int64_t nblocks = (paths + B - 1) / B;
  std::atomic<std::int64_t> next{0};
  std::vector<double> acc(threads, 0.0);
  auto job = [&](int k) {
    PathBlock<workloads::Snakeboard> blk(B);
    for (std::int64_t b; (b = next.fetch_add(1)) < nblocks;)
      acc[k] += floor_block(w, static_cast<std::uint64_t>(b * B), grid, blk);
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(job, k);
  job(0);
  for (auto& t : pool) t.join();
  double s = 0;
  for (double a : acc) s += a;
  return s;
}

// ---- rows ------------------------------------------------------------------------
enum class Impl { batch, erased, odeint, floor };
const char* name_of(Impl i) {
  switch (i) {
    case Impl::batch:
      return "batch engine";
    case Impl::erased:
      return "erase -> run_ensemble";
    case Impl::odeint:
      return "odeint-style loop";
    case Impl::floor:
      return "floor (normals + sincos)";
  }
  return "?";
}
/// Paths per timed run, sized to ~0.1–0.5 s each on a laptop-class core.
std::int64_t paths_for(Impl i) {
  switch (i) {
    case Impl::batch:
      return 8192;
    case Impl::erased:
      return 512;
    case Impl::odeint:
      return 4096;
    case Impl::floor:
      return 16384;
  }
  return 0;
}
double sink = 0;
void run_impl(Impl i, Workload w, std::int64_t paths, int threads) {
  switch (i) {
    case Impl::batch:
      sink += run_batch(w, paths, threads).mean(0, 0);
      break;
    case Impl::erased:
      sink += run_erased(w, paths, threads).mean(0, 0);
      break;
    case Impl::odeint:
      sink += run_odeint(w, paths, threads);
      break;
    case Impl::floor:
      sink += run_floor(w, paths, threads);
      break;
  }
}
/// Wall-clock and CPU (all threads) ns per path-step of one run.
struct Timing {
  double wall = 1e300, cpu = 1e300;
  void keep_best(const Timing& o) {
    wall = std::min(wall, o.wall);
    cpu = std::min(cpu, o.cpu);
  }
};
Timing time_impl(Impl i, Workload w, int threads) {
  const std::int64_t paths = paths_for(i);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  run_impl(i, w, paths, threads);
  const double c = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = static_cast<double>(paths) * steps_of(w);
  return {1e9 * s / n, 1e9 * c / n};
}

// ---- higher-order batch kernels on trig5 ------------------------------------------
// trig5 (workloads.hpp: 5 coordinates, diagonal Stratonovich noise), T = 1,
// 1000 steps, one thread: the cost per path-step of each batch scheme, the
// Itô schemes including their one-pass conversion of the drift.
constexpr int kTrig5Steps = 1000;
const BatchScheme kTrig5Schemes[] = {BatchScheme::euler_heun, BatchScheme::euler_maruyama,
                                     BatchScheme::srk15, BatchScheme::weak2};
template <class M = workloads::Trig5>
Timing time_trig5(BatchScheme s, std::int64_t paths = 4096, const M& model = {}) {
  BatchOptions o;
  o.paths = paths;
  o.steps = kTrig5Steps;
  o.t_end = 1.0;
  o.seed = 3;
  o.threads = 1;
  o.scheme = s;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  sink += run_batch_ensemble(model, M::start(), o).mean(0, 0);
  const double c = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = static_cast<double>(paths) * kTrig5Steps;
  return {1e9 * w / n, 1e9 * c / n};
}
void BM_Trig5Scheme(benchmark::State& state) {
  const BatchScheme s = kTrig5Schemes[state.range(0)];
  Timing best;
  for (auto _ : state) best.keep_best(time_trig5(s));
  state.counters["ns_per_path_step"] = best.wall;
  state.SetLabel("trig5 batch " + to_string(s));
}
BENCHMARK(BM_Trig5Scheme)
    ->DenseRange(0, 3)
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

std::string trig5_table() {
  std::map<BatchScheme, Timing> r;
  for (BatchScheme s : kTrig5Schemes)
    for (int rep = 0; rep < 3; ++rep) r[s].keep_best(time_trig5(s));
  const double eh = r[BatchScheme::euler_heun].cpu;
  std::ostringstream md;
  md << "## Higher-order batch schemes on trig5 (issue #12, item 6)\n\n"
        "trig5: 5 coordinates, diagonal Stratonovich noise (bench/workloads.hpp), T = 1, "
     << kTrig5Steps
     << " steps, 4096 paths, 1 thread, best of 3. The Itô schemes run on the drift converted by "
        "one "
        "forward-dual pass of the noise per drift evaluation (batch_schemes.hpp). srk15 is "
        "Rößler's SRI "
        "(3 drift + 4 noise evaluations per step, 2k normals), weak2 Platen's explicit weak-2 "
        "scheme "
        "(2 drift + 3 noise evaluations, k + k(k-1)/2 normals); their orders are measured in "
        "stochastic/tests/test_batch_schemes.cpp.\n\n"
        "| scheme | CPU ns / path-step | × euler-heun | target |\n|---|---:|---:|---|\n";
  for (BatchScheme s : kTrig5Schemes) {
    const double x = r[s].cpu / eh;
    std::string target = "—";
    if (s == BatchScheme::srk15) target = x <= 3.0 ? "≤ 3 (met)" : "≤ 3 (not met)";
    if (s == BatchScheme::weak2) target = x <= 6.0 ? "≤ 6 (met)" : "≤ 6 (not met)";
    char buf[200];
    std::snprintf(buf, sizeof buf, "| %s | %.1f | %.2f | %s |\n", to_string(s).c_str(), r[s].cpu, x,
                  target.c_str());
    md << buf;
  }
  return md.str();
}

// ---- model dimensions and lanes (model.hpp) ---------------------------------
// trig5 declared three ways (workloads::Trig5Of): static dimensions on SIMD
// lanes (the engine's normal case), runtime dimensions (Eigen::Dynamic:
// heap-sized intermediates) on lanes, and static dimensions one path at a
// time (simd_lanes = false, the route of a model whose functors cannot take
// a batch).  Euler–Heun, 1 thread, best of 3.
std::string model_dims_table() {
  using Static = workloads::Trig5Of<5, true>;
  using Runtime = workloads::Trig5Of<Eigen::Dynamic, true>;
  using Scalar = workloads::Trig5Of<5, false>;
  Timing st, rt, sc;
  for (int rep = 0; rep < 3; ++rep) {
    st.keep_best(time_trig5(BatchScheme::euler_heun, 4096, Static{}));
    rt.keep_best(time_trig5(BatchScheme::euler_heun, 512, Runtime{}));
    sc.keep_best(time_trig5(BatchScheme::euler_heun, 1024, Scalar{}));
  }
  std::ostringstream md;
  md << "## Model dimensions and lanes (trig5, euler-heun, 1 thread)\n\n"
        "One equation (bench/workloads.hpp, Trig5Of) declared with static dimensions on SIMD "
        "lanes, with "
        "runtime dimensions (Eigen::Dynamic, model.hpp) on lanes, and with static dimensions one "
        "path at a "
        "time (`simd_lanes = false`); paths 4096, 512 and 1024, "
     << kTrig5Steps
     << " steps, best of 3. The runtime-dimension row pays for heap-sized states and noise "
        "matrices at "
        "every stage; the same numbers come out bitwise (stochastic/tests/test_model.cpp).\n\n"
        "| declaration | CPU ns / path-step | × static on lanes |\n|---|---:|---:|\n";
  char buf[200];
  std::snprintf(buf, sizeof buf, "| static dimensions, %d lanes | %.1f | 1.00 |\n", simd::kWidth,
                st.cpu);
  md << buf;
  std::snprintf(buf, sizeof buf, "| runtime dimensions (runtime-dims), %d lanes | %.1f | %.2f |\n",
                simd::kWidth, rt.cpu, rt.cpu / st.cpu);
  md << buf;
  std::snprintf(buf, sizeof buf, "| static dimensions, one path at a time | %.1f | %.2f |\n",
                sc.cpu, sc.cpu / st.cpu);
  md << buf;
  return md.str();
}
void BM_ModelDims(benchmark::State& state) {
  Timing best;
  for (auto _ : state) {
    switch (state.range(0)) {
      case 0:
        best.keep_best(time_trig5(BatchScheme::euler_heun, 4096, workloads::Trig5Of<5, true>{}));
        break;
      case 1:
        best.keep_best(
            time_trig5(BatchScheme::euler_heun, 512, workloads::Trig5Of<Eigen::Dynamic, true>{}));
        break;
      default:
        best.keep_best(time_trig5(BatchScheme::euler_heun, 1024, workloads::Trig5Of<5, false>{}));
        break;
    }
  }
  state.counters["ns_per_path_step"] = best.wall;
  const char* names[] = {"static dims, lanes", "runtime dims, lanes",
                         "static dims, one path at a time"};
  state.SetLabel(std::string("trig5 euler-heun ") + names[state.range(0)]);
}
BENCHMARK(BM_ModelDims)
    ->DenseRange(0, 2)
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

std::map<std::string, Timing> g_results;  // "impl|workload|threads" → ns
std::string key(Impl i, Workload w, int th) {
  return std::string(name_of(i)) + "|" + name_of(w) + "|" + std::to_string(th);
}

void BM_Engine(benchmark::State& state) {
  const Impl impl = static_cast<Impl>(state.range(0));
  const Workload w = static_cast<Workload>(state.range(1));
  const int threads = static_cast<int>(state.range(2));
  Timing best;
  for (auto _ : state) best.keep_best(time_impl(impl, w, threads));
  state.counters["ns_per_path_step"] = best.wall;
  state.counters["cpu_ns_per_path_step"] = best.cpu;
  state.SetLabel(std::string(name_of(impl)) + " " + name_of(w));
  g_results[key(impl, w, threads)] = best;
}
BENCHMARK(BM_Engine)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}, {1, 2}})
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// Rows with wall-clock ns per path-step (throughput, all threads), CPU ns
/// per path-step (summed over threads) and the CPU-time ratios to the
/// odeint-style loop and to the floor (CPU time is the steadier measure on
/// a shared machine).
std::string ratio_table(const std::map<std::string, Timing>& r, bool markdown) {
  std::ostringstream os;
  char buf[320];
  if (markdown)
    os << "| workload | threads | implementation | wall ns / path-step | CPU ns / path-step |"
          " × odeint-style (CPU) | × floor (CPU) |\n"
          "|---|---:|---|---:|---:|---:|---:|\n";
  for (Workload w : {Workload::w1, Workload::w2})
    for (int th : {1, 2}) {
      auto get = [&](Impl i) {
        auto it = r.find(key(i, w, th));
        return it == r.end() ? Timing{-1.0, -1.0} : it->second;
      };
      const double od = get(Impl::odeint).cpu, fl = get(Impl::floor).cpu;
      for (Impl i : {Impl::batch, Impl::erased, Impl::odeint, Impl::floor}) {
        const Timing v = get(i);
        if (v.wall < 0) continue;
        const double ro = od > 0 ? v.cpu / od : 0.0, rf = fl > 0 ? v.cpu / fl : 0.0;
        if (markdown)
          std::snprintf(buf, sizeof buf, "| %s | %d | %s | %.1f | %.1f | %.3f | %.2f |\n",
                        name_of(w), th, name_of(i), v.wall, v.cpu, ro, rf);
        else
          std::snprintf(
              buf, sizeof buf,
              "%-14s %d thr  %-26s wall %8.1f ns  cpu %8.1f ns  x odeint %6.3f  x floor %6.2f\n",
              name_of(w), th, name_of(i), v.wall, v.cpu, ro, rf);
        os << buf;
      }
    }
  return os.str();
}

std::string read_first(const char* path, const char* prefix) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) {
      auto p = line.find(':');
      std::string v = p == std::string::npos ? line : line.substr(p + 1);
      while (!v.empty() && v.front() == ' ') v.erase(v.begin());
      return v;
    }
  return "unknown";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return in ? a + " " + b + " " + c : "unknown";
}

int write_performance_md(const std::string& file, std::int64_t mean_paths) {
  const std::string load_before = load_average();
  std::map<std::string, Timing> r;
  for (Workload w : {Workload::w1, Workload::w2})
    for (int th : {1, 2})
      for (Impl i : {Impl::batch, Impl::erased, Impl::odeint, Impl::floor}) {
        Timing best;
        for (int rep = 0; rep < 3; ++rep) best.keep_best(time_impl(i, w, th));
        r[key(i, w, th)] = best;
        std::fprintf(stderr, "%s\n", key(i, w, th).c_str());
      }
  std::ostringstream md;
  md << "# Batch engine performance (generated)\n\n"
        "Generated by `bench/bench_engine --performance-md="
     << file << " --mean-paths=" << mean_paths
     << "`; do not edit by hand.\n\n"
        "- machine: "
     << read_first("/proc/cpuinfo", "model name") << ", " << std::thread::hardware_concurrency()
     << " hardware threads\n"
     << "- compiler: " << __VERSION__ << "\n- flags: `" << NHDIFF_BENCH_FLAGS << "`\n"
     << "- SIMD: xsimd " << xsimd::default_arch::name() << ", " << simd::kWidth
     << " doubles per batch\n"
     << "- timing: best of 3 runs per row (wall clock and process CPU time, separately); path "
        "counts per run: batch "
     << paths_for(Impl::batch) << ", erased " << paths_for(Impl::erased) << ", odeint-style "
     << paths_for(Impl::odeint) << ", floor " << paths_for(Impl::floor) << "; steps per path: W1 "
     << steps_of(Workload::w1) << " (1000 uniform + the breakpoint t1), W2 "
     << steps_of(Workload::w2) << "\n"
     << "- load average at the end of the timings (/proc/loadavg): " << load_average() << " on "
     << std::thread::hardware_concurrency()
     << " hardware threads (the 2-thread rows speed up only while the cores are not busy with "
        "other jobs)\n"
     << "- load average before the timings: " << load_before
     << " (the bench itself adds up to 2 to the load after; a higher value before means other jobs "
        "shared "
        "the machine, and then the CPU-time ratios are the steadier figures)\n"
     << "- batch engine: the model's optional `coefficients` member (drift and noise at one "
        "point, sincos shared); odeint-style: separate drift and noise functors, as in the "
        "Odeint example's system pair\n\n"
     << ratio_table(r, true) << "\n";
  // The targets, judged on this run's rows.
  md << "## Targets (issue #12; the floor ratio of issue #20 item 8), judged on the rows above\n\n"
        "| workload | batch × floor, 1 thread (CPU; target ≤ 1.5, issue #20 item 8) | batch "
        "2-thread speed-up (wall, 1 thread / 2 "
        "threads; target ≥ 1.85) | batch × odeint-style, 1 thread (CPU) |\n|---|---:|---:|---:|\n";
  for (Workload w : {Workload::w1, Workload::w2}) {
    const Timing b1 = r[key(Impl::batch, w, 1)], b2 = r[key(Impl::batch, w, 2)];
    const Timing f1 = r[key(Impl::floor, w, 1)], o1 = r[key(Impl::odeint, w, 1)];
    const double xf = b1.cpu / f1.cpu, sp = b1.wall / b2.wall, xo = b1.cpu / o1.cpu;
    char buf[256];
    std::snprintf(buf, sizeof buf, "| %s | %.2f (%s) | %.2f (%s) | %.3f |\n", name_of(w), xf,
                  xf <= 1.5 ? "met" : "not met", sp, sp >= 1.85 ? "met" : "not met", xo);
    md << buf;
  }
  md << "\n";
  md << trig5_table() << "\n";
  md << model_dims_table() << "\n";
  md << "## Cross-check: means of (x_T, y_T) from the batch engine\n\n"
        "| workload | paths | mean x_T | stderr | mean y_T | stderr "
        "|\n|---|---:|---:|---:|---:|---:|\n";
  for (Workload w : {Workload::w1, Workload::w2}) {
    const EnsembleResult e = run_batch(w, mean_paths, 0, 2024);
    char buf[256];
    std::snprintf(buf, sizeof buf, "| %s | %lld | %.5f | %.5f | %.6f | %.6f |\n", name_of(w),
                  static_cast<long long>(mean_paths), e.mean(0, 0), e.stderr_(0, 0), e.mean(0, 1),
                  e.stderr_(0, 1));
    md << buf;
  }
  md << "\nPeers (7 × 500000 paths): W1 (0.8249 ± 0.0009, 0.2201 ± 0.0009), "
        "W2 (0.02755 ± 0.00004, 0.01431 ± 0.00002).\n";
  std::ofstream out(file);
  out << md.str();
  std::printf("%s", md.str().c_str());
  return out ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string md;
  std::int64_t mean_paths = 1000000;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--performance-md=", 17) == 0)
      md = argv[i] + 17;
    else if (std::strncmp(argv[i], "--mean-paths=", 13) == 0)
      mean_paths = std::stoll(argv[i] + 13);
    else
      rest.push_back(argv[i]);
  }
  if (!md.empty()) return write_performance_md(md, mean_paths);
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\nratios (ns per path-step):\n%s", ratio_table(g_results, false).c_str());
  return sink == 12345.678 ? 1 : 0;
}
