#pragma once
// What `nhdiff simulate` needs to run one system: the type-erased SDE, its
// start, output map and coordinate names.  A registry entry that can be
// simulated fills SystemInfo::simulate with a function returning this.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "nhdiff/geometry/types.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/sde.hpp"

namespace nhdiff::mechanics {

using ParamMap = std::map<std::string, double>;

/// Everything `simulate` needs to run one built-in system.
struct SimulationSpec {
  stochastic::System system;
  VecX x0;
  double t_end = 1.0;
  std::vector<std::string> coords;  ///< names of the output coordinates
  /// Output map (empty = the state itself).
  std::function<void(double t, const VecX& x, VecX& y)> observe;
  int observe_dim = -1;
  std::string default_scheme = "euler-heun";
  /// Only the Lie-group schemes may run it (the state is a group element
  /// that an embedding scheme would leave); simulate refuses the others.
  bool lie_group_only = false;
  /// The start point in the coordinates `--start` names (echoed by
  /// simulate --json as "start"): names and values, same length.
  std::vector<std::string> start_coords;
  VecX start;
  /// Optional: the same system compiled for the batch engine
  /// (stochastic/batch_engine.hpp; a StaticSde run by run_batch_ensemble from
  /// x0 with the observe map above), called with the scheme's name.
  /// simulate uses it for runs with a scheme in `batch_schemes` that keep no
  /// sample paths (SimulateRequest::engine chooses otherwise).  The batch
  /// srk15 and weak2 are the derivative-free members of those orders
  /// (docs/sde.md), not the type-erased engine's schemes of the same name.
  std::function<stochastic::EnsembleResult(const stochastic::EnsembleOptions&,
                                           const std::string& scheme)>
      batch;
  std::vector<std::string> batch_schemes;
  /// Optional, with `batch`: the same model at two step sizes on one
  /// Brownian path (stochastic::run_batch_step_pair): a member on o's grid
  /// and one coarsened by `coarsen`, from x0, under the named batch scheme;
  /// observe(t, {fine state, coarse state}, {}, y) per path, observe_dim
  /// values (the spec's own observe map is not applied).  The claims' bias
  /// budgets |coarse − fine| + 2 se(coarse − fine) come from it.
  std::function<stochastic::EnsembleResult(
      const stochastic::EnsembleOptions&, const std::string& scheme, int coarsen,
      const stochastic::CoupledObserve& observe, int observe_dim)>
      batch_pair;
};

/// The engine that runs `spec` with the scheme named `scheme`: "batch" when
/// the spec has batch kernels for that scheme, no sample paths are kept
/// (record_paths = 0) and `engine` is "auto" or "batch"; "ensemble"
/// otherwise.  InputError, with the reason, for engine "batch" when the
/// kernels cannot run the request, and for an engine other than auto, batch
/// or ensemble.  `nhdiff simulate --engine` and the claims decide by it.
std::string choose_engine(const SimulationSpec& spec, const std::string& scheme,
                          std::int64_t record_paths, const std::string& engine = "auto");

/// The ensemble of `spec` from spec.x0 on `engine` (choose_engine's result):
/// spec.batch(o), or run_ensemble(spec.system, scheme, spec.x0, o).
stochastic::EnsembleResult run_spec_ensemble(const SimulationSpec& spec,
                                             const stochastic::Scheme& scheme,
                                             const std::string& engine,
                                             const stochastic::EnsembleOptions& o);

/// x0 with the entries named in `start` replaced; `names[i]` names entry i.
/// An unknown name is an InputError naming it and listing the known ones.
VecX apply_start(const std::string& system, const std::vector<std::string>& names, VecX x0,
                 const ParamMap& start);

/// Constrained Brownian motion (constrained_brownian.hpp) of the built-in
/// Chaplygin systems on Q, started at q0 = 0 overridden by `start` (names
/// `coords`, the system's Q coordinates).  One TU per system.
struct RobotParams;
struct RollingDiskParams;
SimulationSpec robot_simulation(const RobotParams& p, const std::vector<std::string>& coords,
                                const ParamMap& start);
SimulationSpec rolling_disk_simulation(const RollingDiskParams& p,
                                       const std::vector<std::string>& coords,
                                       const ParamMap& start);
/// Γ^u of the snakeboard (snakeboard_sde.hpp) from the paper's start
/// (0, 0, 0, 0, 0.5) overridden by `start`; stopped at |cos φ| < delta.
struct SnakeboardParams;
SimulationSpec snakeboard_simulation(const SnakeboardParams& p, const ParamMap& start);
/// Constrained Brownian motion of Chaplygin's ball on SO(3) × R² through
/// the Lie-group schemes (sim_chaplygin_ball.cpp); start = unit quaternion
/// w x y z (default 1 0 0 0) and fibre a b (default 0 0).
struct ChaplyginBallParams;
SimulationSpec chaplygin_ball_simulation(const ChaplyginBallParams& p, const ParamMap& start);
SimulationSpec random_chaplygin_simulation(std::uint64_t seed, double eps,
                                           const std::vector<std::string>& coords,
                                           const ParamMap& start);
/// The non-holonomic particle ż = f(y) ẋ, f = a y + ε sin y
/// (systems/nh_particle.hpp; sim_particle.cpp).
SimulationSpec particle_simulation(double a, double eps, const std::vector<std::string>& coords,
                                   const ParamMap& start);

}  // namespace nhdiff::mechanics
