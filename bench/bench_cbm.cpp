// Constrained Brownian motion of a Chaplygin system on the batch engine
// (mechanics/constrained_brownian_model.hpp, SIMD lanes) against the
// type-erased engine (constrained_brownian_sde → erase → run_ensemble),
// Euler–Heun, one thread, ns per path-step, for the non-holonomic particle
// (ż = f(y) ẋ, f = a y + ε sin y) and the robot of Section 5.1.  The ratio
// erased / batch is printed per system after the run (same process, same
// machine).  Issue #21's targets on an AVX-512 build: particle ≤ 150 ns,
// robot ≤ 600 ns per path-step.
//
//   bench_cbm [google benchmark flags]
//   bench_cbm --append-md=FILE      times the rows and appends a section to FILE
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

#include "cbm_closed_forms.hpp"
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/constrained_brownian_model.hpp"
#include "nhdiff/mechanics/system_info.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/stochastic/batch_engine.hpp"
#include "nhdiff/stochastic/schemes.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;
using namespace nhdiff::stochastic;

namespace {

constexpr int kSteps = 100;
std::map<std::string, double> g_ns;  // "system|engine" → ns per path-step
double sink = 0;

template <class Sys, int N, int Mb>
double time_batch(const Sys& sys, std::int64_t paths) {
  const ConstrainedBrownianModel<Sys, N, Mb> m{sys};
  EnsembleOptions o;
  o.paths = paths;
  o.steps = kSteps;
  o.seed = 1;
  o.threads = 1;
  const Eigen::Matrix<double, N, 1> q0 = Eigen::Matrix<double, N, 1>::Constant(0.1);
  const auto t0 = std::chrono::steady_clock::now();
  sink += run_batch_ensemble(m, q0, o, BatchScheme::euler_heun).mean(0, 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return 1e9 * s / (static_cast<double>(paths) * kSteps);
}

template <class Sys>
double time_erased(const Sys& sys, std::int64_t paths) {
  static const System erased = erase<false>(constrained_brownian_sde(sys), "cbm");
  EnsembleOptions o;
  o.paths = paths;
  o.steps = kSteps;
  o.seed = 1;
  o.threads = 1;
  const VecX q0 = VecX::Constant(sys.dim_q(), 0.1);
  const auto heun = make_scheme("euler-heun");
  const auto t0 = std::chrono::steady_clock::now();
  sink += run_ensemble(erased, *heun, q0, o).mean(0, 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return 1e9 * s / (static_cast<double>(paths) * kSteps);
}

/// The user's route: the system through chaplygin_system_info (the
/// registry entry a user's own type gets: ErasedChaplygin, runtime
/// dimensions, the batch hook compiled in the library), its simulation's
/// batch kernels from q = 0.
template <class Make>
double time_user_route(Make make, const std::vector<std::string>& coords, int m,
                       std::int64_t paths) {
  ChaplyginDescription d;
  d.name = "bench_user";
  d.coords = coords;
  d.base.periods.assign(m, 0.0);
  static const SystemInfo info = chaplygin_system_info(d, make);
  static const SimulationSpec spec = info.simulate({}, {});
  EnsembleOptions o;
  o.paths = paths;
  o.steps = kSteps;
  o.seed = 1;
  o.threads = 1;
  const auto t0 = std::chrono::steady_clock::now();
  sink += spec.batch(o, "euler-heun").mean(0, 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return 1e9 * s / (static_cast<double>(paths) * kSteps);
}
double time_user_particle(std::int64_t paths);
double time_user_robot(std::int64_t paths);

double time_closed_form(std::int64_t paths) {
  EnsembleOptions o;
  o.paths = paths;
  o.steps = kSteps;
  o.seed = 1;
  o.threads = 1;
  const Eigen::Vector3d q0 = Eigen::Vector3d::Constant(0.1);
  const auto t0 = std::chrono::steady_clock::now();
  sink += run_batch_ensemble(nhdiff::bench::ParticleClosedForm{}, q0, o, BatchScheme::euler_heun)
              .mean(0, 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return 1e9 * s / (static_cast<double>(paths) * kSteps);
}

NonholonomicParticleSystem particle() {
  NonholonomicParticleSystem p;
  p.a = 1.0;
  p.eps = 0.3;
  return p;
}
double time_user_particle(std::int64_t paths) {
  return time_user_route([](const ParamMap&) { return particle(); }, {"x", "y", "z"}, 2, paths);
}
double time_user_robot(std::int64_t paths) {
  return time_user_route([](const ParamMap&) { return RobotSystem{RobotParams{}}; },
                         {"psi1", "psi2", "x", "y", "theta"}, 2, paths);
}

void BM_Cbm(benchmark::State& state) {
  const bool robot = state.range(0) == 1;
  const int route = static_cast<int>(state.range(1));  // 0 batch, 1 type-erased, 2 user route
  double best = 1e300;
  for (auto _ : state) {
    double ns;
    if (robot)
      ns = route == 0   ? time_batch<RobotSystem, 5, 2>(RobotSystem{RobotParams{}}, 2048)
           : route == 1 ? time_erased(RobotSystem{RobotParams{}}, 64)
                        : time_user_robot(1024);
    else
      ns = route == 0   ? time_batch<NonholonomicParticleSystem, 3, 2>(particle(), 4096)
           : route == 1 ? time_erased(particle(), 128)
                        : time_user_particle(2048);
    best = std::min(best, ns);
  }
  state.counters["ns_per_path_step"] = best;
  const std::string key = std::string(robot ? "robot" : "particle") + "|" +
                          (route == 0   ? "batch"
                           : route == 1 ? "erased"
                                        : "user");
  state.SetLabel(key);
  g_ns[key] = best;
}
BENCHMARK(BM_Cbm)
    ->ArgsProduct({{0, 1}, {0, 1, 2}})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_ParticleClosedForm(benchmark::State& state) {
  double best = 1e300;
  for (auto _ : state) best = std::min(best, time_closed_form(65536));
  state.counters["ns_per_path_step"] = best;
  state.SetLabel("particle|closed-form");
  g_ns["particle|closed-form"] = best;
}
BENCHMARK(BM_ParticleClosedForm)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The rows above timed again (best of 3 each) as a markdown section,
/// appended to `file` (make bench: after bench_engine has written
/// papers/performance.md).
int append_md(const std::string& file) {
  auto best = [](auto f) {
    double b = 1e300;
    for (int r = 0; r < 3; ++r) b = std::min(b, f());
    return b;
  };
  const double pb =
      best([] { return time_batch<NonholonomicParticleSystem, 3, 2>(particle(), 4096); });
  const double pe = best([] { return time_erased(particle(), 128); });
  const double pc = best([] { return time_closed_form(65536); });
  const double rb =
      best([] { return time_batch<RobotSystem, 5, 2>(RobotSystem{RobotParams{}}, 2048); });
  const double re = best([] { return time_erased(RobotSystem{RobotParams{}}, 64); });
  const double pu = best([] { return time_user_particle(2048); });
  const double ru = best([] { return time_user_robot(1024); });
  std::FILE* f = std::fopen(file.c_str(), "a");
  if (!f) {
    std::fprintf(stderr, "bench_cbm: cannot append to %s\n", file.c_str());
    return 2;
  }
  std::fprintf(
      f,
      "\n## Constrained Brownian motion of a Chaplygin system (issue #21, bench/bench_cbm)\n\n"
      "Euler–Heun, 1 thread, %d lanes, %d steps, best of 3; the generic model is "
      "mechanics/constrained_brownian_model.hpp with static dimensions, the type-erased route "
      "constrained_brownian_sde → erase → run_ensemble, the closed form the particle's SDE written "
      "out by hand (bench only, checked against the generic model by a test); the user route is "
      "the same system through chaplygin_system_info (ErasedChaplygin: one indirect call per "
      "evaluation of the system's functions, runtime dimensions), what a user's own type "
      "gets.\n\n"
      "| system | generic model, batch engine (ns / path-step) | target | type-erased | × faster | "
      "hand-written closed form | generic / closed form | user route | user / generic "
      "|\n|---|---:|---|---:|---:|---:|---:|---:|---:|\n"
      "| particle (f = y + 0.3 sin y) | %.1f | ≤ 150 (%s) | %.1f | %.1f | %.1f | %.2f | %.1f | "
      "%.2f |\n"
      "| robot (Section 5.1) | %.1f | ≤ 600 (%s) | %.1f | %.1f | — | — | %.1f | %.2f |\n",
      simd::kWidth, kSteps, pb, pb <= 150 ? "met" : "not met", pe, pe / pb, pc, pb / pc, pu,
      pu / pb, rb, rb <= 600 ? "met" : "not met", re, re / rb, ru, ru / rb);
  const bool ok = std::fclose(f) == 0;
  return ok ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--append-md=", 12) == 0) return append_md(argv[i] + 12);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf(
      "\nconstrained Brownian motion, euler-heun, 1 thread, %d lanes (ns per path-step, best of "
      "3):\n",
      simd::kWidth);
  for (const char* s : {"particle", "robot"}) {
    const double b = g_ns[std::string(s) + "|batch"], e = g_ns[std::string(s) + "|erased"],
                 u = g_ns[std::string(s) + "|user"];
    if (b > 0 && e > 0)
      std::printf(
          "  %-8s batch %9.1f   type-erased %9.1f   erased / batch %6.1f   user route %9.1f   "
          "user / batch %5.2f\n",
          s, b, e, e / b, u, u / b);
  }
  return sink == 12345.678 ? 1 : 0;
}
