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
// Compile time: the user's translation unit instantiates only the system's
// own metric, connection and generators, at the library's scalars
// (erase_chaplygin, erased_chaplygin.hpp); the hooks' constructions (the
// Chaplygin model, the measure verdict, constrained Brownian motion on both
// engines) are compiled inside the library for ErasedChaplygin
// (mechanics/src/system_info*.cpp), issue 21 item 5.  A system that declares
// `static constexpr bool simd_lanes = true;` (its functions compile for
// simd::Batch and its duals: no branch on a coordinate value) is simulated on
// the batch engine for euler-heun, euler-maruyama and weak2.
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "nhdiff/mechanics/erased_chaplygin.hpp"
#include "nhdiff/mechanics/system_registry.hpp"

namespace nhdiff::mechanics {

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
std::string base_label(const BaseTopology& b);

/// The registry entry of a Chaplygin system.  `make(params)` returns the
/// system (a value of the type described above) for parameter values by
/// name; it may throw InputError for values it rejects.  Every parameter
/// must be finite (InputError naming it otherwise).  The description is
/// checked against the system built from the defaults: coords.size() =
/// dim_q() and base.periods.size() = dim_base() (std::invalid_argument
/// naming the system otherwise, when the entry is built).
SystemInfo chaplygin_system_info(ChaplyginDescription d,
                                 std::function<ErasedChaplygin(const ParamMap&)> make);

template <class Make>
requires(!std::is_convertible_v<Make, std::function<ErasedChaplygin(const ParamMap&)>>) SystemInfo
    chaplygin_system_info(ChaplyginDescription d, Make make) {
  using Sys = std::decay_t<decltype(make(std::declval<const ParamMap&>()))>;
  static_assert(ChaplyginSystem<Sys>,
                "chaplygin_system_info: make(params) must return a type modelling "
                "mechanics::ChaplyginSystem (concepts.hpp)");
  return chaplygin_system_info(std::move(d),
                               std::function<ErasedChaplygin(const ParamMap&)>(
                                   [make](const ParamMap& p) { return erase_chaplygin(make(p)); }));
}

}  // namespace nhdiff::mechanics
