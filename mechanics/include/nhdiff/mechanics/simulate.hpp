#pragma once
// One Monte Carlo run of a built-in system by registry name: what
// `nhdiff simulate` does between parsing its options and printing, shared
// with the Python module (python/) so that both give bitwise the same
// numbers for the same arguments.
//
//   SimulateRequest q;
//   q.system = "wheels";
//   q.params = resolve_params(system_registry().at("wheels"), {"D1=0.1"});
//   q.paths = 1000; q.steps = 200; q.seed = 7;
//   SimulateRun r = run_simulation(q);   // r.result: means, stderr, cov, ...
//
// Validation (one-line InputError naming the option): unknown system or one
// without a stochastic model, paths/steps/threads < 1, t_end not positive,
// an unknown scheme or one refused for the system's noise class, output
// times outside (0, t_end].  Output times are kept in the given order only
// up to run_ensemble's sorting.
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "nhdiff/mechanics/simulation.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/stochastic/ensemble.hpp"

namespace nhdiff::mechanics {

struct SimulateRequest {
  std::string system;
  /// Resolved parameters (defaults overridden; see resolve_params).
  ParamMap params;
  /// Start coordinates overriding the system's default start.
  ParamMap start;
  std::int64_t paths = 10000;
  int steps = 1000;
  /// NaN: the system's default final time.
  double t_end = std::numeric_limits<double>::quiet_NaN();
  /// Empty: the system's default scheme.
  std::string scheme;
  std::uint64_t seed = 1;
  int threads = 1;
  /// Output times in (0, t_end]; empty = {t_end}.
  std::vector<double> times;
  /// Keep this many sample paths (EnsembleOptions::record_paths).
  std::int64_t record_paths = 0;
  /// Progress line on stderr (EnsembleOptions::progress).
  bool progress = false;
  /// Polled by the calling thread while the run is in flight
  /// (EnsembleOptions::cancel); true → stochastic::Cancelled is thrown.
  std::function<bool()> cancel;
  /// Checkpoint file of the mergeable statistics (EnsembleOptions::
  /// checkpoint; empty: none) and whether to continue from it.  The
  /// checkpoint's key is this request minus threads, progress and cancel
  /// (which do not change the numbers), so a resume with other arguments
  /// is refused in one line.
  std::string checkpoint;
  bool resume = false;
  /// "auto" (default): the batch kernels when the system has them
  /// (SimulationSpec::batch) for this scheme and no sample paths are kept,
  /// else the type-erased engine; "batch": the kernels or an InputError
  /// saying why not; "ensemble": always the type-erased engine.  The two
  /// engines draw different (equally valid) normals, so their numbers agree
  /// in law, not bitwise.
  std::string engine = "auto";
  /// Split over processes (EnsembleOptions::parts/part/gather; mpirun).
  int parts = 1;
  int part = 0;
  std::function<std::vector<std::string>(const std::string&)> gather;
};

struct SimulateRun {
  const SystemInfo* info = nullptr;
  SimulationSpec spec;
  std::string scheme;  ///< the scheme's name as run
  std::string engine;  ///< "batch" or "ensemble": the engine that ran
  double t_end = 0.0;
  stochastic::EnsembleResult result;
};

SimulateRun run_simulation(const SimulateRequest& q);
/// The same for a given registry entry (a user's system registered through
/// nhdiff::cli::run is not in the global registry); q.system is not used
/// for the lookup.
SimulateRun run_simulation(const SystemInfo& info, const SimulateRequest& q);

}  // namespace nhdiff::mechanics
