// run_simulation (simulate.hpp): the body of `nhdiff simulate`.
#include "nhdiff/mechanics/simulate.hpp"

#include <cstdio>
#include <sstream>

#include <cmath>
#include <string>

#include "nhdiff/geometry/numbers.hpp"
#include "nhdiff/mechanics/system_registry.hpp"

namespace nhdiff::mechanics {

SimulateRun run_simulation(const SimulateRequest& q) {
  return run_simulation(system_registry().at(q.system), q);
}

SimulateRun run_simulation(const SystemInfo& info, const SimulateRequest& q) {
  SimulateRun out;
  out.info = &info;
  out.spec = simulation_for(info, q.params, q.start);
  const SimulationSpec& spec = out.spec;
  // The command line's rules (numbers.hpp, ensemble.hpp limits), checked
  // here too so that Python and library callers meet the same ones.
  check_integer("--paths", q.paths, 1, stochastic::kMaxPaths);
  check_integer("--steps", q.steps, 1, stochastic::kMaxSteps);
  check_integer("--threads", q.threads, 1, kMaxThreads);
  out.t_end = std::isnan(q.t_end) ? spec.t_end : check_positive_real("--t-end", q.t_end);
  auto scheme = stochastic::make_scheme(q.scheme.empty() ? spec.default_scheme : q.scheme);
  if (spec.lie_group_only && !scheme->lie_group())
    throw InputError("--scheme " + scheme->name() + ": system " + info.name +
                     " runs on a matrix Lie group; use lie-euler or rkmk");
  out.scheme = scheme->name();
  out.engine = choose_engine(spec, out.scheme, q.record_paths, q.engine);
  // One-line refusal naming the noise class (or the missing AD member) from
  // the type-erased engine; the batch kernels were chosen only for schemes
  // they run (weak2 there needs no AD coefficients).
  if (out.engine != "batch") scheme->check(spec.system);

  stochastic::EnsembleOptions o;
  o.paths = q.paths;
  o.steps = q.steps;
  o.t0 = 0.0;
  o.t_end = out.t_end;
  o.times = q.times;
  for (double t : o.times)
    if (!(t > 0) || !(t <= out.t_end))
      throw InputError("--times: " + std::to_string(t) + " is outside (0, t-end]");
  o.seed = q.seed;
  o.threads = q.threads;
  o.observe = spec.observe;
  o.observe_dim = spec.observe_dim;
  o.record_paths = q.record_paths;
  o.progress = q.progress;
  o.cancel = q.cancel;
  if (!q.checkpoint.empty()) {
    // The run's identity: everything that changes the numbers, doubles exact.
    auto hexd = [](double x) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%a", x);
      return std::string(buf);
    };
    std::ostringstream key;
    key << "system=" << info.name << " scheme=" << out.scheme << " engine=" << out.engine
        << " paths=" << q.paths << " steps=" << q.steps << " t_end=" << hexd(out.t_end)
        << " seed=" << q.seed;
    for (const auto& [k, v] : q.params) key << " param:" << k << "=" << hexd(v);
    for (int i = 0; i < spec.x0.size(); ++i) key << " x0[" << i << "]=" << hexd(spec.x0(i));
    for (double t : q.times) key << " time=" << hexd(t);
    o.checkpoint = q.checkpoint;
    o.checkpoint_key = key.str();
    o.resume = q.resume;
  }
  o.parts = q.parts;
  o.part = q.part;
  o.gather = q.gather;
  out.result = run_spec_ensemble(spec, *scheme, out.engine, o);
  return out;
}

std::string choose_engine(const SimulationSpec& spec, const std::string& scheme,
                          std::int64_t record_paths, const std::string& engine) {
  if (engine != "auto" && engine != "batch" && engine != "ensemble")
    throw InputError("--engine " + engine + ": use auto, batch or ensemble");
  std::string why_not;  // why the batch kernels cannot run this request
  if (!spec.batch)
    why_not = "system " + spec.system.name + " has no batch kernels";
  else if (std::find(spec.batch_schemes.begin(), spec.batch_schemes.end(), scheme) ==
           spec.batch_schemes.end()) {
    std::string list;
    for (const auto& b : spec.batch_schemes) list += (list.empty() ? "" : ", ") + b;
    why_not = "the batch kernels of " + spec.system.name + " run " + list + ", not " + scheme;
  } else if (record_paths > 0)
    why_not = "the batch kernels keep no sample paths";
  if (engine == "batch" && !why_not.empty()) throw InputError("--engine batch: " + why_not);
  return why_not.empty() && engine != "ensemble" ? "batch" : "ensemble";
}

stochastic::EnsembleResult run_spec_ensemble(const SimulationSpec& spec,
                                             const stochastic::Scheme& scheme,
                                             const std::string& engine,
                                             const stochastic::EnsembleOptions& o) {
  if (engine == "batch") {
    if (!spec.batch)
      throw InputError("run_spec_ensemble: system " + spec.system.name + " has no batch kernels");
    return spec.batch(o, scheme.name());
  }
  return stochastic::run_ensemble(spec.system, scheme, spec.x0, o);
}

}  // namespace nhdiff::mechanics
