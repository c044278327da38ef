#pragma once
// Monte Carlo ensembles with standard errors.
//
// How to run an ensemble of a system with a scheme and get means/stderr at
// output times:
//
//   #include "nhdiff/stochastic/ensemble.hpp"
//   using namespace nhdiff::stochastic;
//   System sys = erase(my_sde, "mine");            // sde.hpp
//   auto scheme = make_scheme("euler-heun");        // schemes.hpp
//   EnsembleOptions o;
//   o.paths = 10000; o.steps = 400; o.t0 = 0; o.t_end = 2.0;
//   o.times = {0.5, 1.0, 2.0};                      // grid gets these points
//   o.seed = 42; o.threads = 2;                     // results independent of threads
//   o.observe = [](double t, const VecX& x, VecX& y) { y = x; };   // optional
//   EnsembleResult r = run_ensemble(sys, *scheme, x0, o);
//   r.mean(i, c), r.stderr_(i, c): mean and standard error of observable c
//   at r.times[i], over the paths still alive (conditional on survival);
//   r.cov[i] the covariance matrix; r.p_stopped[i] ± r.p_stopped_stderr[i]
//   the fraction of paths stopped by times[i] (left the domain or turned
//   non-finite).  Never NaN: with no survivors means are reported as 0 with
//   survivors(i) = 0.
//
// Determinism: path p uses Philox counters (p, step) only; paths are
// grouped in blocks of `batch` consecutive indices, statistics of a block
// are accumulated in index order, and blocks are merged in a fixed binary
// tree over block index.  Hence results are bitwise identical for any
// thread count; different batch sizes change only the rounding of the
// merges (|Δ| ≲ 1e-14·(|mean| + stderr)).
//
// Cancellation: with EnsembleOptions::cancel set, the calling thread does
// no path work; it polls cancel() every ≤ 50 ms while the workers run (so a
// hook that must run on the caller's thread, such as Python's signal check,
// can), and when it returns true no further block starts and Cancelled is
// thrown once the blocks in flight have finished.
//
// Layout: a block's states are held as a dim × batch matrix and stepped
// time-outer, path-inner (structure of arrays over paths).
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "nhdiff/stochastic/schemes.hpp"
#include "nhdiff/stochastic/welford.hpp"

namespace nhdiff::stochastic {

/// Running mean and co-moment matrix (Welford), mergeable (Chan et al.);
/// the arithmetic is welford.hpp's.
class RunningStats {
 public:
  RunningStats() = default;
  explicit RunningStats(int dim);
  void add(const VecX& y);
  void merge(const RunningStats& o);
  std::int64_t count() const { return n_; }
  const VecX& mean() const { return mean_; }
  /// Sample covariance (n − 1 denominator); zero when n < 2.
  MatX covariance() const;
  /// Standard error of each mean component, sqrt(var/n).
  VecX stderr_of_mean() const;
  int dim() const { return static_cast<int>(mean_.size()); }
  /// The exact state (count, mean, co-moment matrix), for checkpoints.
  const MatX& comoment() const { return m2_; }
  static RunningStats from_state(std::int64_t n, VecX mean, MatX m2);

 private:
  std::int64_t n_ = 0;
  VecX mean_;
  MatX m2_;
  VecX scratch_;
};

/// Thrown by run_ensemble / run_batch_ensemble when their cancel hook fired.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("run cancelled") {}
};

struct EnsembleOptions {
  std::int64_t paths = 1000;
  int steps = 100;  ///< uniform steps of [t0, t_end] before the grid is refined
  double t0 = 0.0;
  double t_end = 1.0;
  /// Output times in (t0, t_end]; empty = {t_end}.  The grid contains them.
  std::vector<double> times;
  std::uint64_t seed = 0;
  int threads = 1;  ///< ≤ 0: std::thread::hardware_concurrency()
  int batch = 64;   ///< paths per block
  SchemeOptions scheme_options;
  /// Observables y = φ(t, x) (default identity); names for reports.
  std::function<void(double t, const VecX& x, VecX& y)> observe;
  int observe_dim = -1;  ///< required when observe is set
  /// Progress line on stderr (the CLI sets it when stderr is a terminal and
  /// the run is long).
  bool progress = false;
  /// Optional cancellation hook, called on the calling thread only (see
  /// "Cancellation" above); true → stop and throw Cancelled.
  std::function<bool()> cancel;
  /// Track the Lie-group defect (System::lie->defect) max over paths.
  bool track_defect = false;
  /// Keep the observables of paths 0 .. record_paths − 1 at the output
  /// times (EnsembleResult::sample_paths), for plotting; the statistics do
  /// not change.
  std::int64_t record_paths = 0;
  /// Checkpoint file (empty: none).  After each finished group of blocks the
  /// merged statistics of every finished block are written to it by atomic
  /// rename (write FILE.tmp, rename to FILE), so a run killed at any moment
  /// loses at most the blocks in flight.  With `resume`, the blocks the file
  /// holds are not run again and the run ends with the same numbers as an
  /// uninterrupted one (the merge tree is fixed by the block index).  The
  /// file records `checkpoint_key` (the caller's description of the run:
  /// system, parameters, scheme, paths, steps, seed, ...); resuming from a
  /// file with another key, or with another number of blocks or output
  /// shape, throws InputError naming the difference.  Not with record_paths.
  std::string checkpoint;
  std::string checkpoint_key;
  bool resume = false;
  /// Blocks per checkpoint group (≤ 0: 4 × threads, at least 64 blocks).
  int checkpoint_group = 0;
  /// Split over processes (MPI ranks, `mpirun -np K nhdiff simulate`): this
  /// process runs part `part` of `parts` (contiguous equal shares of the
  /// blocks) and then calls `gather` once with its finished merge-tree
  /// nodes, serialized; `gather` returns every part's serialized nodes on
  /// the process that reports (rank 0) and an empty list elsewhere.  The
  /// reporting process merges them in the same fixed tree, so the numbers
  /// are bitwise those of one process; the others return a result with
  /// paths = 0 and no statistics.  Not with checkpoint or record_paths.
  int parts = 1;
  int part = 0;
  std::function<std::vector<std::string>(const std::string&)> gather;
};

/// Limits checked before any work (issue 24 item 4), shared by the command
/// line, Python and the engines.  Paths: block arithmetic and the merged
/// counts stay exact in int64 and double far below 2^50 (and 2^50 paths of
/// one step at 10 ns each would take 130 days).  Steps: the time grid and
/// its per-step bookkeeping are held in memory, about 24 B per step, so
/// 10^8 steps need about 2.4 GB.
inline constexpr std::int64_t kMaxPaths = std::int64_t{1} << 50;
inline constexpr int kMaxSteps = 100'000'000;
/// Largest |observable| the statistics take (issue 24 item 4): the running
/// co-moments sum products y_i y_j over up to kMaxPaths paths, and
/// (1e140)² × 2^50 ≈ 1e295 stays below DBL_MAX ≈ 1.8e308.  A path whose
/// observable is larger, or not finite, is stopped and counted as
/// non-finite (p_nonfinite): its statistics would overflow.
inline constexpr double kMaxObservable = 1e140;
/// Whether every entry of y is finite and at most kMaxObservable in size.
inline bool observable_ok(const VecX& y) {
  for (int i = 0; i < y.size(); ++i)
    if (!(std::abs(y(i)) <= kMaxObservable)) return false;
  return true;
}

struct EnsembleResult {
  std::vector<double> times;
  std::vector<double> grid;  ///< the step grid actually used
  std::int64_t paths = 0;
  MatX mean;     ///< times × observables (conditional on survival)
  MatX stderr_;  ///< times × observables
  std::vector<MatX> cov;
  std::vector<std::int64_t> survivors;
  VecX p_stopped, p_stopped_stderr;  ///< P(τ ≤ t_i) and its standard error
  /// Of p_stopped, the share stopped because the state or the observable
  /// turned non-finite (an explosion, a singular solve, a lane whose
  /// implicit equation had no root); the rest, p_stopped − p_nonfinite,
  /// left the declared domain.
  VecX p_nonfinite;
  double max_defect = 0.0;  ///< when track_defect
  /// With record_paths: one times × observables matrix per kept path; the
  /// rows from the first output time at which the path was stopped are NaN.
  std::vector<MatX> sample_paths;
  /// Worker threads that ran (opt.threads capped by the number of blocks
  /// of this process; 0 on a rank that does not report).
  int threads = 0;
};

/// Uniform grid of [t0, t_end] with `steps` steps, with every point of
/// `must_contain` inside (t0, t_end] inserted (points closer than
/// 1e-12·(t_end − t0) to a grid point are merged into it).
std::vector<double> make_grid(double t0, double t_end, int steps,
                              const std::vector<double>& must_contain);

/// Run the ensemble (check()s the scheme first: refusals throw InputError).
/// The one-member case of run_coupled_ensemble (bitwise the same numbers).
EnsembleResult run_ensemble(const System& sys, const Scheme& scheme, const VecX& x0,
                            const EnsembleOptions& opt);

// ---------------------------------------------------------------------------
// Coupled ensembles: several processes driven by the same Brownian path
// ---------------------------------------------------------------------------
//
// A coupled ensemble steps K members together, path by path, all driven by
// the SAME Brownian increments (common random numbers, the strong coupling
// that makes differences between members cheap to estimate):
//   * different systems or schemes on one path (a process and its printed
//     alternative; a Lie-group scheme and a chart scheme of the same law);
//   * the same system at two step sizes: a member with coarsen = c takes one
//     step per c fine steps with the summed increments ΔW = Σ ΔW_i (and
//     ΔZ = ΔZ₁ + ΔZ₂ + ΔW₁ h₂, applied pairwise, when a scheme needs it), so
//     fine − coarse estimates the discretisation bias with a small error bar;
//   * path functionals: a member may carry a running integral acc (a vector,
//     zero at t0) updated after each of its steps from the state before and
//     after and the increment used (∫ f dt, Itô sums ∫ g dW, Lévy areas, ...).
// A joint path is stopped (counted in p_stopped) as soon as any member
// leaves its domain or turns non-finite, or an observable is non-finite.
// Observables see every member's state and integral at the output times.
//
// Randomness is exactly run_ensemble's: the fine increments of path p at
// step s are a pure function of (seed, p, s); members share them.  All
// members must have the same noise dimension.  Kinds: if any member's
// scheme needs ΔZ, ΔZ is drawn for all (ΔW is the same either way);
// discrete (three-point) increments cannot be summed, so a weak2 member
// must have coarsen = 1 and every member must then use them.
//
//   CoupledMember fine(sys, *heun, x0), coarse(sys, *heun, x0, 2);
//   auto r = run_coupled_ensemble({fine, coarse},
//       [](double, const std::vector<VecX>& x, const std::vector<VecX>&, VecX& y) {
//         y.resize(2); y << x[0](0), x[1](0) - x[0](0); }, 2, opt);
//   // r.mean(i, 0) ± r.stderr_(i, 0): E f at h; r.mean(i, 1) ± …: coarse − fine

/// acc += contribution of one step [t, t + h] of a member (see above).
using PathIntegral = std::function<void(double t, double h, const VecX& before,
                                        const Increment& inc, const VecX& after, VecX& acc)>;

struct CoupledMember {
  CoupledMember() = default;
  CoupledMember(const System& sys, const Scheme& sch, VecX start, int coarsen_by = 1)
      : system(&sys), scheme(&sch), x0(std::move(start)), coarsen(coarsen_by) {}
  const System* system = nullptr;
  const Scheme* scheme = nullptr;
  VecX x0;
  /// Steps of this member span `coarsen` fine steps (≥ 1).  Output times
  /// and breakpoints must fall on its grid (InputError otherwise).
  int coarsen = 1;
  SchemeOptions scheme_options;
  /// Optional running integral of dimension integral_dim.
  int integral_dim = 0;
  PathIntegral integral;
  /// Optional per-path initial state: path p starts at x with x = x0 and
  /// then start(p, x) (a draw from an initial law, e.g. a stationary one).
  /// It must be a pure function of p (a generator seeded from p, never a
  /// shared one): it runs on the worker threads, and results stay
  /// independent of the thread count.  Its result must keep x0's dimension
  /// (InputError otherwise).  Empty = every path starts at x0.
  std::function<void(std::int64_t path, VecX& x)> start;
};

/// y = φ(t, states, integrals); empty = the members' states stacked.
using CoupledObserve = std::function<void(double t, const std::vector<VecX>& states,
                                          const std::vector<VecX>& integrals, VecX& y)>;

/// Run a coupled ensemble.  opt.observe, opt.observe_dim and
/// opt.scheme_options are not used (observables and scheme options are the
/// arguments and the members'); everything else of EnsembleOptions applies.
/// observe_dim is required when observe is set.
EnsembleResult run_coupled_ensemble(const std::vector<CoupledMember>& members,
                                    const CoupledObserve& observe, int observe_dim,
                                    const EnsembleOptions& opt);

namespace detail {
/// Statistics of one block (or of a node of the merge tree) at every
/// output time.
struct BlockStats {
  std::vector<RunningStats> at;       ///< per output time
  std::vector<std::int64_t> stopped;  ///< per output time, every reason
  std::vector<std::int64_t>
      nonfinite;  ///< per output time, of those: state or observable non-finite
  double max_defect = 0.0;
};

/// The shape of a run, for drive_blocks.
struct BlockPlan {
  std::int64_t paths = 0;
  std::int64_t block_size = 0;  ///< paths per block (the last block may be short)
  std::vector<double> times;    ///< sorted output times
  std::vector<double> grid;     ///< the step grid (reported in the result)
  int odim = 0;                 ///< observables per path
};

/// The engine's driver, shared by run_coupled_ensemble and the batch engine
/// (batch_engine.hpp): hands out blocks to opt.threads workers, merges the
/// finished blocks in the fixed tree, writes and resumes checkpoints, splits
/// over processes (opt.parts / part / gather), polls opt.cancel, prints
/// opt.progress, and assembles the result.  run_block(b, out) runs block b
/// (paths [b·block_size, …)) and fills `out` (sized: times × odim, zero);
/// it is called concurrently from the worker threads, once per block — the
/// one type-erased call per block.  opt.paths, steps, times, seed and
/// observe are not read here: the caller has used them to build the plan.
EnsembleResult drive_blocks(
    const BlockPlan& plan, const EnsembleOptions& opt,
    const std::function<void(std::int64_t block, BlockStats& out)>& run_block);
}  // namespace detail

}  // namespace nhdiff::stochastic
