#pragma once
// Work–precision rows (work_precision.hpp) for the batch engine's kernels on
// a user's StaticSde: the same problem description and row type as
// work_precision(), the cost measured on run_batch_ensemble (wall clock per
// path, one thread) and the strong error on the kernels themselves
// (kernel_scheme through strong_order, same Brownian paths at every level).
//
//   WorkPrecisionProblem p;                 // name, x0, t_end, observe, exact_mean, exact_path
//   auto rows = batch_work_precision(model, p, {BatchScheme::euler_heun, BatchScheme::srk15}, o);
//   rows.insert(rows.end(), erased_rows.begin(), erased_rows.end());   // one table, both engines
//
// problem.system is not read.  A scheme the kernels refuse (srk15 on general
// noise) gives one row with `refused` set.  The strong column needs dyadic
// step counts (o.steps[i] = o.steps[0]·2^i, at least three of them) and is
// skipped for weak2 (not a pathwise scheme).
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "nhdiff/stochastic/batch_engine.hpp"
#include "nhdiff/stochastic/batch_kernel_scheme.hpp"
#include "nhdiff/stochastic/convergence.hpp"
#include "nhdiff/stochastic/work_precision.hpp"

namespace nhdiff::stochastic {

template <SdeModel M>
std::vector<WorkPrecisionRow> batch_work_precision(const M& m, const WorkPrecisionProblem& problem,
                                                   const std::vector<BatchScheme>& schemes,
                                                   const WorkPrecisionOptions& opt = {}) {
  if (problem.x0.size() != dim_of(m))
    throw InputError("batch_work_precision: x0 has " + std::to_string(problem.x0.size()) +
                     " coordinates; the model has " + std::to_string(dim_of(m)));
  if (opt.steps.empty()) throw InputError("batch_work_precision: no step counts");
  const int odim = problem.observe ? problem.observe_dim : dim_of(m);
  if (problem.exact_mean.size() != odim)
    throw InputError("batch_work_precision: exact_mean has " +
                     std::to_string(problem.exact_mean.size()) + " entries; the observable has " +
                     std::to_string(odim));
  bool dyadic = opt.steps.size() >= 3;
  for (std::size_t i = 1; i < opt.steps.size(); ++i)
    dyadic = dyadic && opt.steps[i] == 2 * opt.steps[i - 1];
  const StateOf<M, double> x0 = problem.x0;
  std::vector<WorkPrecisionRow> rows;
  for (BatchScheme s : schemes) {
    const std::string name = to_string(s) + " (batch)";
    try {
      (void)resolve_scheme<M>(s);
    } catch (const InputError& e) {
      WorkPrecisionRow r;
      r.problem = problem.name;
      r.scheme = name;
      r.refused = e.what();
      rows.push_back(r);
      continue;
    }
    std::vector<double> strong;
    if (problem.exact_path && dyadic && s != BatchScheme::weak2) {
      StrongOrderOptions so;
      so.paths = opt.strong_paths;
      so.base_steps = opt.steps.front();
      so.levels = static_cast<int>(opt.steps.size());
      so.t_end = problem.t_end;
      so.seed = opt.seed;
      so.bootstrap = 100;
      strong =
          strong_order(kernel_system(m), *kernel_scheme(m, s), problem.x0, problem.exact_path, so)
              .rms_error;
    }
    for (std::size_t i = 0; i < opt.steps.size(); ++i) {
      EnsembleOptions o;
      o.paths = opt.paths;
      o.steps = opt.steps[i];
      o.t_end = problem.t_end;
      o.seed = opt.seed;
      o.threads = 1;
      if (problem.observe) {
        o.observe_dim = problem.observe_dim;
        o.observe = [f = problem.observe](double, const VecX& x, VecX& y) { f(x, y); };
      }
      const auto t0 = std::chrono::steady_clock::now();
      const EnsembleResult e = run_batch_ensemble(m, x0, o, s);
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      WorkPrecisionRow r;
      r.problem = problem.name;
      r.scheme = name;
      r.steps = opt.steps[i];
      r.ns_per_path = 1e9 * sec / static_cast<double>(opt.paths);
      const int nt = static_cast<int>(e.times.size()) - 1;
      r.weak_error = 0;
      for (int c = 0; c < problem.exact_mean.size(); ++c) {
        const double err = std::abs(e.mean(nt, c) - problem.exact_mean(c));
        if (std::isnan(err)) {  // a non-finite component makes the row NaN
          r.weak_error = r.weak_se = err;
          break;
        }
        if (err >= r.weak_error) {
          r.weak_error = err;
          r.weak_se = e.stderr_(nt, c);
        }
      }
      if (i < strong.size()) r.strong_error = strong[i];
      rows.push_back(r);
    }
  }
  return rows;
}

}  // namespace nhdiff::stochastic
