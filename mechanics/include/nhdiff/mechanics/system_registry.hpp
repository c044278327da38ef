#pragma once
// The list of built-in systems that `nhdiff systems` prints and that
// `nhdiff drift / measure / simulate` look up by name.
//
// Adding a built-in system = one function in your own file that calls
// `reg.add(SystemInfo{...})`, plus ONE line calling it in
// mechanics/src/system_registry.cpp (function build_registry).  A program's
// own system needs no edit here: pass its SystemInfo to nhdiff::cli::run
// (cli/run.hpp); mechanics/system_info.hpp builds one from a Chaplygin
// system type.  Entries are
// plain data; the optional `drift` / `measure` hooks are filled by systems
// that are G-Chaplygin (the mechanics layer fills them for its systems).
// The stochastic layer's systems (wheels, sphere) add their entries the same
// way (see add_wheels_systems below).
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mechanics/simulation.hpp"

namespace nhdiff::mechanics {

/// The topology of a base chart T^k × R^j: periods[i] > 0 is the period of
/// coordinate i (2π for an angle), 0 marks a coordinate ranging over R.
struct BaseTopology {
  std::vector<double> periods;
  /// Half-width of the box [−box, box] that `verify --system` draws the
  /// non-periodic base coordinates and the fibre coordinates from (periodic
  /// ones are drawn from [0, period)).  A system whose data are only
  /// meaningful near the origin declares a smaller one.
  double box = 1.0;
  static BaseTopology torus(int m) { return {std::vector<double>(m, 2.0 * M_PI)}; }
  static BaseTopology plane(int m) { return {std::vector<double>(m, 0.0)}; }
};

class ChaplyginModel;     // chaplygin_model.hpp
class NonholonomicModel;  // nh_model.hpp

struct SystemParam {
  std::string name;
  double default_value = 0.0;
  std::string description;
};

/// Parameter values (or --at coordinates) by name.
using ParamMap = std::map<std::string, double>;

/// Result of `nhdiff drift`: b = Σ_a(∇^{μ0}_{u_a}u_a − ∇^M_{u_a}u_a) (e:AM)
/// in the coordinates (or frame) named in `coords`.
struct DriftResult {
  std::vector<std::string> coords;
  VecX b;
  /// b = μ0^{-1}β computed independently (lem:b), for cross-checking.
  VecX b_from_beta;
  /// The reduced metric μ0 at the point (m×m; empty where the hook does not
  /// give it) and β by its two routes: e:beta2 (from the curvature and the
  /// momentum map) and e:beta1 (from the divergence of the non-holonomic
  /// field); empty where not given.
  MatX mu0;
  VecX beta, beta_by_divergence;
};

/// Every DriftResult field of a Chaplygin model at the base point x (the
/// one fill that the drift hooks share), components named by `coords`.
DriftResult drift_result(const ChaplyginModel& m, const VecX& x, std::vector<std::string> coords);

/// Result of `nhdiff measure` (prop:pm).
struct MeasureResult {
  bool beta_closed = false;
  bool beta_exact = false;
  std::vector<double> periods;  // ∮β over a basis of H1(M) (empty: H1 = 0)
  bool preserved_measure = false;
  std::optional<std::vector<double>> log_density;  // log N at the --at points
  std::optional<double> div_residual;              // max |div(N X)| over sampled points of TM
  double closed_residual = 0.0;                    // max |dβ| over sampled points
  std::string density;                             // human-readable density (relative to Ω^m)
  std::vector<ParamMap> points;                    // the --at points used (in at-coordinates)
};

/// Options of `nhdiff plan` for the independent Monte Carlo of the plan.
struct PlanOptions {
  std::int64_t paths = 10000;
  int steps = 480;
  std::uint64_t seed = 1;
  int threads = 1;
};

/// Result of `nhdiff plan`: open-loop controls whose MEAN path follows the
/// nominal one (DESIGN.md: plan --json).
struct PlanResult {
  std::string nominal;       ///< what the nominal path c(t) is
  std::string control_kind;  ///< how the controls are parametrised
  std::vector<double> control_times;
  /// Control name → values at control_times (e.g. wheel speeds u1, u2).
  std::vector<std::pair<std::string, std::vector<double>>> controls;
  /// Further named numbers about the controls (bounds, ...).
  std::vector<std::pair<std::string, double>> control_numbers;
  /// RMS over t of |E[position_t] − c(t)| for the unplanned and the planned control.
  double rms_before = 0.0;
  double rms_after = 0.0;
  struct MonteCarlo {
    std::int64_t paths = 0;
    int steps = 0;
    std::uint64_t seed = 0;
    int batches = 0;
    std::string scheme;
    double rms = 0.0;           ///< RMS of |MC mean − c(t)| for the planned control
    double stderr = 0.0;        ///< its standard error
    double noise_bias = 0.0;    ///< expected excess of rms² from the sampling noise
    double rms_debiased = 0.0;  ///< √(rms² − noise_bias)
    double max_z = 0.0;         ///< max over t of |MC mean − planned mean| / se
  } monte_carlo;
  /// Further named results (the cost of the bound, solver data, ...).
  std::vector<std::pair<std::string, double>> numbers;
  std::string solver;  ///< the solver's termination line
  /// Times, nominal path and mean paths (x, y) before and after planning.
  std::vector<double> times;
  std::vector<std::pair<double, double>> nominal_path, mean_before, mean_after;
};

struct SystemInfo {
  std::string name;
  std::string description;
  std::vector<SystemParam> params;
  std::vector<std::string> coords;       // coordinates of Q
  std::vector<std::string> base_coords;  // coordinates of M (or frame names on a group base)
  std::vector<std::string> at_coords;    // names `--at` accepts (base coordinates, or w x y z)
  std::string base;                      // "T^2", "SO(3)", ...
  std::string group;                     // "SE(2)", "R^2", ...
  /// Periods and sampling box of the base coordinates `base_coords` where
  /// they are a global chart of M (periods empty otherwise, e.g. SO(3)).
  BaseTopology base_topology;
  /// Optional hooks; empty when the system has no such computation.
  std::function<DriftResult(const ParamMap& params, const ParamMap& at)> drift;
  std::function<MeasureResult(const ParamMap& params, const std::vector<ParamMap>& at)> measure;
  /// A stochastic model for `simulate`: the spec for these parameters,
  /// started at the default start overridden by `start` (coordinate → value;
  /// an unknown coordinate is an InputError naming it).
  std::function<SimulationSpec(const ParamMap& params, const ParamMap& start)> simulate;
  /// Why there is no `simulate` hook (one line), for the error message.
  std::string simulate_unavailable;
  /// Planning under noise (`plan`): controls whose mean equations close,
  /// solved for a mean path that follows the nominal one.  `params` hold
  /// the entries of `params` and of `plan_params` (planning-only knobs).
  std::function<PlanResult(const ParamMap& params, const PlanOptions& opt)> plan;
  std::vector<SystemParam> plan_params;
  /// The system as a G-Chaplygin model (μ on Q, μ0 and β on M, ...;
  /// chaplygin_model.hpp) for these parameters, in the coordinates `coords`
  /// and `base_coords`; empty where there is none in global coordinates.
  /// Used by the Python module; not one of capabilities().
  std::function<std::shared_ptr<const ChaplyginModel>(const ParamMap& params)> model;
  /// The same system as a non-holonomic system on Q (D = ker A; nh_model.hpp:
  /// C, Ω on C, P X_H), for the claims about TQ under verify --system; empty
  /// where there is none.
  std::function<std::shared_ptr<const NonholonomicModel>(const ParamMap& params)> nh_model;
};

/// What an entry provides, from its hooks (never its name): a subset of
/// "drift", "measure", "simulate", "plan", in that order.
std::vector<std::string> capabilities(const SystemInfo& info);

class SystemRegistry {
 public:
  /// Add an entry; throws std::logic_error on a duplicate name.
  void add(SystemInfo info);
  const SystemInfo* find(const std::string& name) const;
  /// Like find, but an unknown name is an InputError listing the known ones.
  const SystemInfo& at(const std::string& name) const;
  const std::vector<SystemInfo>& all() const { return systems_; }

 private:
  std::vector<SystemInfo> systems_;
};

/// The registry with every built-in system.
const SystemRegistry& system_registry();

/// Defaults of `info`, overridden by "k=v" strings; an unknown name or a
/// value that is not a number is an InputError naming it.
ParamMap resolve_params(const SystemInfo& info, const std::vector<std::string>& kv);
/// Defaults of `info` overridden by `values` (same unknown-name error).
ParamMap resolve_param_values(const SystemInfo& info, const ParamMap& values);

/// Parse "--at" strings ("coord=v" with coord in info.at_coords; on a group
/// base four bare numbers "w x y z" are also accepted) into points.  Every
/// "coord=v" list gives ONE point; a coordinate given twice starts a new
/// point.  Missing coordinates are an InputError.
std::vector<ParamMap> parse_at_points(const SystemInfo& info, const std::vector<std::string>& at);

/// The entry's `simulate` hook for these parameters and start; InputError
/// for an entry without one (naming the reason the entry gives).
SimulationSpec simulation_for(const SystemInfo& info, const ParamMap& params,
                              const ParamMap& start = {});

/// Registration functions (one per file that defines systems).
void add_mechanics_systems(SystemRegistry& reg);  // robot, rolling_disk, chaplygin_ball, ...
void add_wheels_systems(SystemRegistry& reg);     // wheels, sphere (systems/wheels.hpp)

}  // namespace nhdiff::mechanics
