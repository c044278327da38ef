#pragma once
// Work–precision of SDE schemes on a problem with a known answer: for each
// scheme and step count, the weak error |E f(X_T) − exact| (Monte Carlo on
// the engine, with its standard error), optionally the strong error
// (RMS |X_T − X_T^exact| on the same Brownian paths), against the cost in
// nanoseconds per path (wall clock of the ensemble on one thread).  A user
// reads off the cheapest scheme for a tolerance:
//
//   WorkPrecisionProblem p;
//   p.name = "my SDE";  p.system = &sys;  p.x0 = x0;  p.t_end = 1.0;
//   p.observe = [](const VecX& x, VecX& y) { y = x; };  p.observe_dim = 2;
//   p.exact_mean = exact;                    // E f(X_T)
//   WorkPrecisionOptions o;  o.schemes = {"euler-maruyama", "euler-heun", "srk15"};
//   auto rows = work_precision(p, o);
//   auto best = cheapest(rows, 1e-3);        // smallest cost with error + 2 se ≤ 1e-3
//   std::cout << work_precision_markdown(rows);
//
// A scheme that refuses the system (Milstein on non-commutative noise, a
// Euclidean scheme on a Lie group) gives one row with `refused` set.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "nhdiff/stochastic/convergence.hpp"
#include "nhdiff/stochastic/ensemble.hpp"

namespace nhdiff::stochastic {

struct WorkPrecisionProblem {
  std::string name;
  const System* system = nullptr;
  VecX x0;
  double t_end = 1.0;
  /// f(X_T) (default: X_T itself).
  std::function<void(const VecX& x, VecX& y)> observe;
  int observe_dim = -1;
  VecX exact_mean;  ///< E f(X_T), exactly
  /// Optional: X_T on a Brownian path (strong error); empty → no strong column.
  ExactOnPath exact_path;
};

struct WorkPrecisionOptions {
  std::vector<std::string> schemes{"euler-maruyama", "euler-heun", "milstein", "srk15", "weak2"};
  std::vector<int> steps{4, 8, 16, 32, 64};
  std::int64_t paths = 20000;  ///< weak error
  int strong_paths = 500;      ///< strong error (when exact_path is given)
  std::uint64_t seed = 1;
};

struct WorkPrecisionRow {
  std::string problem, scheme;
  int steps = 0;
  double ns_per_path = 0;  ///< wall clock per path, one thread
  double weak_error = 0;   ///< max over components of |mean − exact|
  double weak_se = 0;      ///< its standard error
  double strong_error = std::numeric_limits<double>::quiet_NaN();  ///< RMS; NaN without exact_path
  std::string refused;  ///< non-empty: the scheme refused the system (why)
};

std::vector<WorkPrecisionRow> work_precision(const WorkPrecisionProblem& problem,
                                             const WorkPrecisionOptions& opt = {});

/// The cheapest row whose weak error + 2·se is at most `tolerance` (so the
/// error is below it with ~97.7 % confidence); none if no row reaches it.
std::optional<WorkPrecisionRow> cheapest(const std::vector<WorkPrecisionRow>& rows,
                                         double tolerance);

/// Markdown table of the rows.
std::string work_precision_markdown(const std::vector<WorkPrecisionRow>& rows);

}  // namespace nhdiff::stochastic
