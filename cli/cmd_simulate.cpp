// nhdiff simulate — owned by the stochastic layer.
// Contract (DESIGN.md):
//   simulate SYSTEM [--param k=v ...] [--start coord=v ...] [--paths M]
//            [--steps N] [--t-end T] [--scheme NAME] [--seed N] [--threads K]
//            [--times t1,t2,...] [--out FILE] [--resume FILE] [--engine E] [--json]
// JSON: {"system","scheme","engine","params":{...},"start":{...},"paths","steps","dt",
//        "seed","times":[...],"mean":[[...]...],"stderr":[[...]...],
//        "coords":[...],"exploded":[...], ...}.  Results do not depend on
// --threads.  Which systems run is decided by the registry entry's
// `simulate` hook (a stochastic model), never by the system's name.
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "mpi.hpp"
#include "nhdiff/geometry/numbers.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mechanics/simulate.hpp"
#include "nhdiff/mechanics/system_registry.hpp"

namespace nhdiff::cli {
namespace {

struct SimArgs {
  std::string system;
  std::vector<std::string> params;
  std::vector<std::string> start;
  long long paths = 10000;
  int steps = 1000;
  double t_end = std::numeric_limits<double>::quiet_NaN();
  std::string scheme;
  std::uint64_t seed = 1;
  int threads = 1;
  std::string times;
  std::string out;
  bool out_given = false;  ///< --out was on the command line (an empty path is then an error)
  std::string resume;
  std::string engine = "auto";
  bool json = false;
  bool allow_nonfinite = false;
};

std::vector<double> parse_times(const std::string& s) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(parse_real(item, "--times"));
  if (out.empty()) throw InputError("--times: empty list");
  return out;
}

/// "coord=v" strings → map; the coordinate names are checked by the system's
/// simulate hook (mechanics::apply_start), which knows them.
mechanics::ParamMap parse_start(const std::vector<std::string>& kv) {
  mechanics::ParamMap out;
  for (const auto& item : kv) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--start '" + item + "': expected coord=v");
    const std::string k = item.substr(0, eq), v = item.substr(eq + 1);
    const double x = parse_real(v, "--start " + k);
    if (out.count(k)) throw InputError("--start: coordinate '" + k + "' given twice");
    out[k] = x;
  }
  return out;
}

int run_simulate(const SimArgs& a) {
  if (a.out_given && a.out.empty()) throw InputError("--out: the path is empty");
  const mechanics::SystemInfo& info = registry().at(a.system);
  mechanics::ParamMap params = mechanics::resolve_params(info, a.params);
  const mechanics::ParamMap start = parse_start(a.start);
  mechanics::SimulateRequest q;
  q.system = a.system;
  q.params = params;
  q.start = start;
  q.paths = a.paths;
  q.steps = a.steps;
  q.t_end = a.t_end;
  q.scheme = a.scheme;
  q.seed = a.seed;
  q.threads = a.threads;
  q.engine = a.engine;
  if (!a.times.empty()) q.times = parse_times(a.times);
  q.progress = isatty(2) && static_cast<double>(a.paths) * a.steps > 3e6;  // ≳ 3 s
  // --out FILE checkpoints the statistics of finished blocks to FILE.ckpt;
  // --resume FILE continues the run whose --out was FILE (or FILE.ckpt).
  const mpi::World& world = mpi::world();
  if (world.size > 1) {
    // mpirun -np K: the blocks are split over the ranks and merged on rank 0.
    if (!a.resume.empty())
      throw InputError("--resume: not under mpirun (checkpoints belong to single-process runs)");
    q.parts = world.size;
    q.part = world.rank;
    q.gather = mpi::gather_to_root;
  } else if (!a.resume.empty()) {
    std::string ck = a.resume;
    if (!(ck.size() > 5 && ck.substr(ck.size() - 5) == ".ckpt")) ck += ".ckpt";
    if (!std::ifstream(ck)) throw InputError("--resume: no checkpoint '" + ck + "'");
    if (!a.out.empty() && a.out + ".ckpt" != ck)
      throw InputError("--resume: checkpoint '" + ck + "' does not belong to --out '" + a.out +
                       "'");
    q.checkpoint = ck;
    q.resume = true;
  } else if (!a.out.empty() && !is_special_file(a.out)) {  // no checkpoint beside a device or pipe
    q.checkpoint = a.out + ".ckpt";
  }
  std::string inputs = given_params(a.params);
  for (const auto& s : a.start) inputs += (inputs.empty() ? "--start " : ", --start ") + s;
  if (!std::isnan(a.t_end)) {
    std::ostringstream os;
    os.precision(17);
    os << a.t_end;
    inputs += (inputs.empty() ? "--t-end " : ", --t-end ") + os.str();
  }
  const mechanics::SimulateRun run = with_inputs(
      inputs, param_names(a.params), [&] { return mechanics::run_simulation(info, q); });
  const mechanics::SimulationSpec& spec = run.spec;
  const stochastic::EnsembleResult& r = run.result;
  const double t_end = run.t_end;
  if (world.rank != 0) return 0;  // rank 0 reports

  nlohmann::json j;
  j["system"] = a.system;
  j["scheme"] = run.scheme;
  j["engine"] = run.engine;
  j["noise_class"] = stochastic::to_string(spec.system.noise_class);
  nlohmann::json pj = nlohmann::json::object();
  for (const auto& p : info.params) pj[p.name] = params.at(p.name);
  j["params"] = pj;
  nlohmann::json sj = nlohmann::json::object();
  for (size_t i = 0; i < spec.start_coords.size(); ++i)
    sj[spec.start_coords[i]] = spec.start(static_cast<int>(i));
  j["start"] = sj;
  j["paths"] = a.paths;
  j["steps"] = a.steps;
  j["grid_steps"] = static_cast<int>(r.grid.size()) - 1;
  j["dt"] = t_end / a.steps;
  j["t_end"] = t_end;
  j["seed"] = a.seed;
  // What ran: --threads capped by the blocks of this process.
  j["threads"] = r.threads > 0 ? r.threads : a.threads;
  j["threads_requested"] = a.threads;
  j["ranks"] = world.size;
  j["times"] = r.times;
  j["coords"] = spec.coords;
  nlohmann::json mean = nlohmann::json::array(), se = nlohmann::json::array();
  for (int i = 0; i < r.mean.rows(); ++i) {
    nlohmann::json m = nlohmann::json::array(), s = nlohmann::json::array();
    for (int c = 0; c < r.mean.cols(); ++c) {
      m.push_back(r.mean(i, c));
      s.push_back(r.stderr_(i, c));
    }
    mean.push_back(m);
    se.push_back(s);
  }
  j["mean"] = mean;
  j["stderr"] = se;
  j["exploded"] = std::vector<double>(r.p_stopped.data(), r.p_stopped.data() + r.p_stopped.size());
  j["exploded_stderr"] = std::vector<double>(r.p_stopped_stderr.data(),
                                             r.p_stopped_stderr.data() + r.p_stopped_stderr.size());
  // Of "exploded", the fraction stopped because the state or observable turned non-finite (the rest
  // left the system's domain).
  j["exploded_nonfinite"] =
      std::vector<double>(r.p_nonfinite.data(), r.p_nonfinite.data() + r.p_nonfinite.size());
  j["survivors"] = r.survivors;
  j["angles"] = "means of angle coordinates are of unwrapped values";

  if (a.out_given) {
    std::ostringstream f;
    const bool csv = a.out.size() > 4 && a.out.substr(a.out.size() - 4) == ".csv";
    if (csv) {
      f << "t";
      for (const auto& c : spec.coords) f << "," << c << "," << c << "_stderr";
      f << ",exploded\n";
      char buf[64];
      for (int i = 0; i < r.mean.rows(); ++i) {
        std::snprintf(buf, sizeof buf, "%.17g", r.times[i]);
        f << buf;
        for (int c = 0; c < r.mean.cols(); ++c) {
          std::snprintf(buf, sizeof buf, ",%.17g,%.17g", r.mean(i, c), r.stderr_(i, c));
          f << buf;
        }
        std::snprintf(buf, sizeof buf, ",%.17g\n", r.p_stopped(i));
        f << buf;
      }
    } else {
      f << j.dump(2) << "\n";
    }
    write_file_checked("--out", a.out, f.str());
  }
  // Paths that turned non-finite, or statistics that overflowed a double,
  // make the run fail (exit 1, after the results) unless --allow-nonfinite
  // (issue 24 item 4).  Stops at a domain edge are not failures.
  const int last = static_cast<int>(r.p_nonfinite.size()) - 1;
  const double p_nf = last >= 0 ? r.p_nonfinite(last) : 0.0;
  const bool stats_finite = r.mean.allFinite() && r.stderr_.allFinite();
  std::string nonfinite_msg;
  if (!(p_nf == 0.0)) {
    std::ostringstream os;
    os.precision(6);
    os << "simulate: " << p_nf * static_cast<double>(a.paths) << " of " << a.paths
       << " paths turned non-finite (exploded_nonfinite " << p_nf << ")";
    nonfinite_msg = os.str();
  } else if (!stats_finite) {
    nonfinite_msg =
        "simulate: the statistics are not finite (a mean or standard error overflowed a double)";
  }
  if (!nonfinite_msg.empty()) {
    nonfinite_msg += inputs.empty() ? "" : " (" + inputs + ")";
    nonfinite_msg += "; --allow-nonfinite accepts such a run";
  }
  const int status = (!nonfinite_msg.empty() && !a.allow_nonfinite) ? 1 : 0;
  if (a.json) {
    std::cout << j.dump() << "\n";
    if (!nonfinite_msg.empty()) std::cerr << "nhdiff: " << nonfinite_msg << "\n";
    return status;
  }
  std::printf("%s: scheme %s (%s noise), %lld paths, %d steps (dt %.6g, grid %d), seed %llu\n",
              a.system.c_str(), run.scheme.c_str(), stochastic::to_string(spec.system.noise_class),
              a.paths, a.steps, t_end / a.steps, static_cast<int>(r.grid.size()) - 1,
              static_cast<unsigned long long>(a.seed));
  std::printf("%-12s", "t");
  for (const auto& c : spec.coords) std::printf(" %27s", (c + " (mean ± stderr)").c_str());
  std::printf(" %10s\n", "exploded");
  for (int i = 0; i < r.mean.rows(); ++i) {
    std::printf("%-12.6g", r.times[i]);
    for (int c = 0; c < r.mean.cols(); ++c)
      std::printf(" %15.9g ± %9.3g", r.mean(i, c), r.stderr_(i, c));
    std::printf(" %10.4g\n", r.p_stopped(i));
  }
  if (!nonfinite_msg.empty()) {
    std::fflush(stdout);
    std::cerr << "nhdiff: " << nonfinite_msg << "\n";
  }
  return status;
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Monte Carlo ensemble of a stochastic system (the list below; `nhdiff systems`)");
  sub->add_option("SYSTEM", args->system,
                  "system name (every system whose `systems` capabilities list simulate)")
      ->required();
  sub->add_option("--param", args->params, "parameter k=v (repeatable)");
  sub->add_option("--start", args->start,
                  "start coordinate coord=v (repeatable; others keep the default start)");
  add_integer_option(sub, "--paths", args->paths, 1, stochastic::kMaxPaths, "number of paths");
  add_integer_option(sub, "--steps", args->steps, 1, stochastic::kMaxSteps,
                     "uniform steps of [0, t-end] (grid adds --times and control jumps)");
  add_real_option(sub, "--t-end", args->t_end, true,
                  "final time, > 0 (default: the system's, wheels: 3π/2 + √(π/2))");
  sub->add_option("--scheme", args->scheme,
                  "euler-heun (default), euler-maruyama, milstein, srk15, weak2, lie-euler, rkmk");
  add_seed_option(sub, "--seed", args->seed, "seed of the Philox streams");
  add_integer_option(sub, "--threads", args->threads, 1, kMaxThreads,
                     "worker threads (results do not depend on it; the JSON's threads says how "
                     "many ran)");
  sub->add_option("--times", args->times, "output times t1,t2,... (default: t-end)");
  sub->add_option_function<std::string>(
      "--out",
      [args](const std::string& v) {
        args->out = v;
        args->out_given = true;
      },
      "also write the result to FILE (JSON, or CSV for *.csv); statistics of finished "
      "blocks are checkpointed to FILE.ckpt while the run goes");
  sub->add_option(
      "--resume", args->resume,
      "continue the run whose --out was FILE from FILE.ckpt (same arguments; same final "
      "numbers as an uninterrupted run)");
  sub->add_option("--engine", args->engine,
                  "auto (default: the compiled batch kernels where the system has them for the "
                  "scheme), batch (those or an error), ensemble (the type-erased engine)")
      ->capture_default_str();
  sub->add_flag("--allow-nonfinite", args->allow_nonfinite,
                "exit 0 even when paths turned non-finite or the statistics overflowed (they are "
                "counted in exploded_nonfinite; the run fails without this flag)");
  sub->add_flag("--json", args->json, "print JSON only");
  sub->callback([args, &exit_code] { exit_code = run_simulate(*args); });
}

}  // namespace nhdiff::cli
