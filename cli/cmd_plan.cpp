// nhdiff plan — planning under noise (Section 5.2).
// Contract (DESIGN.md):
//   plan SYSTEM [--param k=v ...] [--paths M] [--steps N] [--seed N]
//        [--threads K] [--json]
// JSON: {"system","params":{...},"controls":{...},"rms_before","rms_after",
//        "monte_carlo":{"paths","rms","stderr",...}, ...}: the RMS over t of
// |E[position_t] − c(t)| for the unplanned and the planned control and an
// independent Monte Carlo of the planned one.  Which systems plan is decided
// by the registry entry's `plan` hook, never by the system's name.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "nhdiff/geometry/numbers.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/stochastic/ensemble.hpp"

namespace nhdiff::cli {
namespace {

struct PlanArgs {
  std::string system;
  std::vector<std::string> params;
  long long paths = 10000;
  int steps = 480;
  std::uint64_t seed = 1;
  int threads = 1;
  bool json = false;
};

int run_plan(const PlanArgs& a) {
  const mechanics::SystemInfo& entry = registry().at(a.system);
  if (!entry.plan)
    throw InputError(
        "plan: system '" + a.system +
        "' has no planning model (its capabilities do not list plan; see nhdiff systems)");
  // The planning knobs are parameters of `plan` only.
  mechanics::SystemInfo info = entry;
  info.params.insert(info.params.end(), entry.plan_params.begin(), entry.plan_params.end());
  const mechanics::ParamMap params = mechanics::resolve_params(info, a.params);
  if (a.paths < 1) throw InputError("--paths must be >= 1");
  if (a.steps < 1) throw InputError("--steps must be >= 1");
  if (a.threads < 1) throw InputError("--threads must be >= 1");
  mechanics::PlanOptions o;
  o.paths = a.paths;
  o.steps = a.steps;
  o.seed = a.seed;
  o.threads = a.threads;
  const mechanics::PlanResult r = entry.plan(params, o);

  nlohmann::json j;
  j["system"] = a.system;
  nlohmann::json pj = nlohmann::json::object();
  for (const auto& p : info.params) pj[p.name] = params.at(p.name);
  j["params"] = pj;
  nlohmann::json cj;
  cj["kind"] = r.control_kind;
  cj["t"] = r.control_times;
  for (const auto& [name, v] : r.controls) cj[name] = v;
  for (const auto& [name, v] : r.control_numbers) cj[name] = v;
  j["controls"] = cj;
  j["nominal"] = r.nominal;
  j["rms_before"] = r.rms_before;
  j["rms_after"] = r.rms_after;
  j["monte_carlo"] = {{"paths", r.monte_carlo.paths},
                      {"steps", r.monte_carlo.steps},
                      {"seed", r.monte_carlo.seed},
                      {"batches", r.monte_carlo.batches},
                      {"scheme", r.monte_carlo.scheme},
                      {"rms", r.monte_carlo.rms},
                      {"stderr", r.monte_carlo.stderr},
                      {"noise_bias", r.monte_carlo.noise_bias},
                      {"rms_debiased", r.monte_carlo.rms_debiased},
                      {"max_z", r.monte_carlo.max_z}};
  for (const auto& [name, v] : r.numbers) j[name] = v;
  j["solver"] = r.solver;
  if (a.json) {
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::printf("%s: planned open-loop controls whose mean path follows the nominal one\n",
              a.system.c_str());
  std::printf("  nominal: %s\n  controls: %s\n", r.nominal.c_str(), r.control_kind.c_str());
  for (const auto& [name, v] : r.control_numbers) std::printf("  %s = %.6g\n", name.c_str(), v);
  std::printf("  RMS over t of |E[position] - c(t)|: before %.6g, after %.6g (closed-form means)\n",
              r.rms_before, r.rms_after);
  std::printf(
      "  Monte Carlo of the planned control (%s, %lld paths in %d batches, %d steps, seed %llu): "
      "RMS %.6g +- %.3g (jackknife; %.6g less the sampling-noise excess), "
      "max |MC - planned mean|/se = %.3g\n",
      r.monte_carlo.scheme.c_str(), static_cast<long long>(r.monte_carlo.paths),
      r.monte_carlo.batches, r.monte_carlo.steps,
      static_cast<unsigned long long>(r.monte_carlo.seed), r.monte_carlo.rms, r.monte_carlo.stderr,
      r.monte_carlo.rms_debiased, r.monte_carlo.max_z);
  for (const auto& [name, v] : r.numbers) std::printf("  %s = %.6g\n", name.c_str(), v);
  std::printf("  solver: %s\n", r.solver.c_str());
  std::printf("  %-8s", "t");
  for (const auto& [name, v] : r.controls) std::printf(" %12s", name.c_str());
  std::printf("\n");
  for (size_t k = 0; k < r.control_times.size(); ++k) {
    std::printf("  %-8.4f", r.control_times[k]);
    for (const auto& [name, v] : r.controls) std::printf(" %12.6g", v[k]);
    std::printf("\n");
  }
  return 0;
}

}  // namespace

void add_plan_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* sub = app.add_subcommand(
      "plan", "open-loop controls whose MEAN path follows the nominal one (planning under noise)");
  sub->add_option("SYSTEM", args->system,
                  "system name (every system whose `systems` capabilities list plan)")
      ->required();
  sub->add_option(
      "--param", args->params,
      "parameter k=v (repeatable; the system's parameters and its plan-only ones, e.g. max_speed)");
  add_integer_option(sub, "--paths", args->paths, 1, stochastic::kMaxPaths,
                     "Monte Carlo paths for the check of the plan");
  add_integer_option(sub, "--steps", args->steps, 1, stochastic::kMaxSteps,
                     "Monte Carlo steps of [0, T]");
  add_seed_option(sub, "--seed", args->seed, "seed of the Monte Carlo");
  add_integer_option(sub, "--threads", args->threads, 1, kMaxThreads,
                     "worker threads (results do not depend on it)");
  sub->add_flag("--json", args->json, "print JSON only");
  sub->callback([args, &exit_code] { exit_code = run_plan(*args); });
}

}  // namespace nhdiff::cli
