#pragma once
// A registry entry (SystemInfo) from a user's own G-Chaplygin system type, so
// that `nhdiff::cli::run(argc, argv, {entry})` (cli/run.hpp) offers
// `systems`, `drift`, `measure` and `simulate` for it with no edit of the
// library.
//
// The system type is the generic interface of chaplygin.hpp
// (docs/mechanics.md): dim_q(), dim_base(), dim_group() and the templates
// metric<S>(q) (μ, n×n), connection<S>(q) (A, k×n, D = ker A) and
// generators<S>(q) (ξ_Q, n×k), in the chart q = (x, f) with x the first
// dim_base() coordinates.  From it the hooks are filled:
//   drift    b of e:AM and μ0⁻¹β (lem:b), through make_chaplygin_model;
//   measure  the verdict of prop:pm on the declared base topology
//            (measure_verdict, measure.hpp);
//   simulate constrained Brownian motion on Q (constrained_brownian.hpp),
//            started at q = 0 overridden by --start;
//   model    the ChaplyginModel itself (the Python module's metric,
//            reduced_metric, beta and christoffel).
// The capabilities `systems --json` lists follow from these hooks
// (capabilities(info)), never from the name.
//
// Compile time: the hooks instantiate the AD templates of chaplygin.hpp and
// of the SDE erasure for Sys, so a file using this header is one heavy TU
// (about a minute); keep one system per file.
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/measure.hpp"
#include "nhdiff/mechanics/simulation.hpp"
#include "nhdiff/mechanics/system_registry.hpp"

namespace nhdiff::mechanics {

/// Constrained Brownian motion of the Chaplygin system `sys` on Q as what
/// `simulate` runs: Stratonovich, default scheme euler-heun, start q0 = 0
/// with the entries named in `start` replaced (names = `coords`, the Q
/// coordinates), t_end = 1.  No weak2 terms (they would need third-order
/// nested duals through the horizontal lift); the weak2 scheme refuses it.
template <class Sys>
SimulationSpec constrained_brownian_simulation(const Sys& sys, const std::string& name,
                                               const std::vector<std::string>& coords,
                                               const ParamMap& start = {}) {
  SimulationSpec s;
  s.system = stochastic::erase<false>(constrained_brownian_sde(sys), name);
  s.x0 = apply_start(name, coords, VecX::Zero(sys.dim_q()), start);
  s.t_end = 1.0;
  s.coords = coords;
  s.start_coords = coords;
  s.start = s.x0;
  return s;
}

/// What a user states about a Chaplygin system besides its type.
struct ChaplyginDescription {
  std::string name;
  std::string description;
  std::vector<SystemParam> params;  ///< names, defaults, one-line descriptions
  std::vector<std::string> coords;  ///< the n coordinates of Q; the first dim_base are M's
  BaseTopology base;                ///< periods of the base coordinates (0: a line)
  std::string group;                ///< shown by `systems`, e.g. "R", "SE(2)"
};

/// "T^k x R^j" for a base chart whose periodic coordinates come first, else
/// the periods listed per coordinate.
inline std::string base_label(const BaseTopology& b) {
  int k = 0, j = 0;
  bool ordered = true;
  for (double p : b.periods) {
    if (p > 0) {
      ordered = ordered && j == 0;
      ++k;
    } else {
      ++j;
    }
  }
  std::ostringstream os;
  if (ordered) {
    if (k) os << "T^" << k;
    if (k && j) os << " x ";
    if (j) os << "R^" << j;
    return os.str();
  }
  os << "chart with periods (";
  for (size_t i = 0; i < b.periods.size(); ++i) os << (i ? ", " : "") << b.periods[i];
  os << ")";
  return os.str();
}

/// The registry entry of a Chaplygin system.  `make(params)` returns the
/// system (a value of the type described above) for parameter values by
/// name; it may throw InputError for values it rejects.  Every parameter
/// must be finite (InputError naming it otherwise).  The description is
/// checked against the system built from the defaults: coords.size() =
/// dim_q() and base.periods.size() = dim_base() (std::invalid_argument
/// naming the system otherwise, when the entry is built).
template <class Make>
SystemInfo chaplygin_system_info(ChaplyginDescription d, Make make) {
  const std::string name = d.name;
  auto build = [name, make](const ParamMap& params) {
    for (const auto& [k, v] : params)
      if (!std::isfinite(v))
        throw InputError("parameter " + k + " of system " + name + " must be a finite number");
    return make(params);
  };
  ParamMap defaults;
  for (const auto& p : d.params) defaults[p.name] = p.default_value;
  const auto sys0 = build(defaults);
  static_assert(ChaplyginSystem<std::decay_t<decltype(sys0)>>,
                "chaplygin_system_info: make(params) must return a type modelling "
                "mechanics::ChaplyginSystem (concepts.hpp)");
  const int m = sys0.dim_base();
  if (static_cast<int>(d.coords.size()) != sys0.dim_q() ||
      static_cast<int>(d.base.periods.size()) != m || m > sys0.dim_q())
    throw std::invalid_argument("chaplygin_system_info(" + name +
                                "): " + std::to_string(d.coords.size()) + " coords and " +
                                std::to_string(d.base.periods.size()) +
                                " base periods for dim_q = " + std::to_string(sys0.dim_q()) +
                                ", dim_base = " + std::to_string(m));
  SystemInfo info;
  info.name = name;
  info.description = std::move(d.description);
  info.params = std::move(d.params);
  info.coords = d.coords;
  info.base_coords.assign(d.coords.begin(), d.coords.begin() + m);
  info.at_coords = info.base_coords;
  info.base = base_label(d.base);
  info.group = std::move(d.group);
  auto point = [names = info.base_coords](const ParamMap& at) {
    VecX x(static_cast<int>(names.size()));
    for (size_t i = 0; i < names.size(); ++i) x(static_cast<int>(i)) = at.at(names[i]);
    return x;
  };
  // The model itself (μ, μ0, β, Christoffel symbols: what the Python
  // module's System offers beside drift and measure).
  info.model = [build](const ParamMap& params) {
    return std::shared_ptr<const ChaplyginModel>(make_chaplygin_model(build(params)));
  };
  info.drift = [build, point, names = info.base_coords](const ParamMap& params,
                                                        const ParamMap& at) {
    auto model = make_chaplygin_model(build(params));
    const VecX x = point(at);
    return drift_result(*model, x, names);
  };
  info.measure = [build, point, base = d.base](const ParamMap& params,
                                               const std::vector<ParamMap>& at) {
    auto model = make_chaplygin_model(build(params));
    std::vector<VecX> pts;
    for (const auto& p : at) pts.push_back(point(p));
    MeasureResult r = measure_verdict(*model, base, pts);
    r.points = at;
    return r;
  };
  info.simulate = [build, name, coords = d.coords](const ParamMap& params, const ParamMap& start) {
    return constrained_brownian_simulation(build(params), name, coords, start);
  };
  return info;
}

}  // namespace nhdiff::mechanics
