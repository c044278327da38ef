#include "nhdiff/stochastic/work_precision.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace nhdiff::stochastic {

std::vector<WorkPrecisionRow> work_precision(const WorkPrecisionProblem& p,
                                             const WorkPrecisionOptions& opt) {
  if (!p.system) throw InputError("work_precision: problem.system is not set");
  const System& sys = *p.system;
  if (p.x0.size() != sys.dim) throw InputError("work_precision: x0 has the wrong dimension");
  if (!(p.t_end > 0)) throw InputError("work_precision: t_end must be positive");
  const int odim = p.observe ? p.observe_dim : sys.dim;
  if (p.observe && p.observe_dim < 1)
    throw InputError("work_precision: observe_dim must be set with observe");
  if (p.exact_mean.size() != odim)
    throw InputError("work_precision: exact_mean has " + std::to_string(p.exact_mean.size()) +
                     " components, the observable " + std::to_string(odim));
  if (opt.paths < 2) throw InputError("work_precision: paths must be >= 2");
  for (int n : opt.steps)
    if (n < 1) throw InputError("work_precision: every step count must be >= 1");
  std::vector<WorkPrecisionRow> rows;
  for (const std::string& name : opt.schemes) {
    std::unique_ptr<Scheme> sch = make_scheme(name);
    WorkPrecisionRow base;
    base.problem = p.name;
    base.scheme = sch->name();
    try {
      sch->check(sys);
    } catch (const InputError& e) {
      base.refused = e.what();
      rows.push_back(base);
      continue;
    }
    for (int n : opt.steps) {
      WorkPrecisionRow r = base;
      r.steps = n;
      EnsembleOptions o;
      o.paths = opt.paths;
      o.steps = n;
      o.t_end = p.t_end;
      o.seed = opt.seed;
      o.threads = 1;
      if (p.observe) {
        o.observe = [&p](double, const VecX& x, VecX& y) { p.observe(x, y); };
        o.observe_dim = odim;
      }
      const auto t0 = std::chrono::steady_clock::now();
      const EnsembleResult e = run_ensemble(sys, *sch, p.x0, o);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r.ns_per_path = 1e9 * secs / static_cast<double>(opt.paths);
      double worst = -1;
      for (int c = 0; c < odim; ++c) {
        const double err = std::abs(e.mean(0, c) - p.exact_mean(c));
        // NaN-keeping: a non-finite error becomes the row's error.
        if (!(err <= worst)) {
          worst = err;
          r.weak_error = err;
          r.weak_se = e.stderr_(0, c);
        }
      }
      if (p.exact_path) {
        Philox rng(opt.seed ^ 0x5eedULL);
        double s2 = 0;
        for (int q = 0; q < opt.strong_paths; ++q) {
          BrownianPath path(rng, static_cast<std::uint64_t>(q), sys.noise_dim, 0.0, p.t_end, n);
          const VecX x = solve_on_path(sys, *sch, {}, p.x0, path, 0, 0.0);
          s2 += (x - p.exact_path(path)).squaredNorm();
        }
        r.strong_error = std::sqrt(s2 / std::max(1, opt.strong_paths));
      }
      rows.push_back(r);
    }
  }
  return rows;
}

std::optional<WorkPrecisionRow> cheapest(const std::vector<WorkPrecisionRow>& rows,
                                         double tolerance) {
  std::optional<WorkPrecisionRow> best;
  for (const auto& r : rows) {
    if (!r.refused.empty()) continue;
    if (!(r.weak_error + 2 * r.weak_se <= tolerance)) continue;
    if (!best || r.ns_per_path < best->ns_per_path) best = r;
  }
  return best;
}

std::string work_precision_markdown(const std::vector<WorkPrecisionRow>& rows) {
  std::ostringstream os;
  os.precision(4);
  os << "| problem | scheme | steps | ns / path | weak error | se | strong error (RMS) |\n"
        "|---|---|---:|---:|---:|---:|---:|\n";
  for (const auto& r : rows) {
    if (!r.refused.empty()) {
      os << "| " << r.problem << " | " << r.scheme << " | – | – | refused: " << r.refused
         << " | | |\n";
      continue;
    }
    os << "| " << r.problem << " | " << r.scheme << " | " << r.steps << " | " << r.ns_per_path
       << " | " << r.weak_error << " | " << r.weak_se << " | ";
    if (std::isnan(r.strong_error))
      os << "– |\n";
    else
      os << r.strong_error << " |\n";
  }
  return os.str();
}

}  // namespace nhdiff::stochastic
