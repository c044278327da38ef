// chaplygin_system_info (system_info.hpp): a registry entry from an erased
// Chaplygin system; the constructions it calls are compiled once, in
// system_info_model.cpp and system_info_simulate.cpp.
#include "nhdiff/mechanics/system_info.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "erased_constructions.hpp"
#include "nhdiff/mechanics/measure.hpp"
#include "nhdiff/mechanics/nh_model.hpp"

namespace nhdiff::mechanics {

void ErasedChaplygin::throw_no_lanes() const {
  throw std::logic_error(
      "ErasedChaplygin: the held system does not declare simd_lanes, so its functions were not "
      "compiled for SIMD lanes (the batch engine was asked for them)");
}

/// "T^k x R^j" for a base chart whose periodic coordinates come first, else
/// the periods listed per coordinate.
std::string base_label(const BaseTopology& b) {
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

SystemInfo chaplygin_system_info(ChaplyginDescription d,
                                 std::function<ErasedChaplygin(const ParamMap&)> make) {
  const std::string name = d.name;
  auto build = [name, make = std::move(make)](const ParamMap& params) {
    for (const auto& [k, v] : params)
      if (!std::isfinite(v))
        throw InputError("parameter " + k + " of system " + name + " must be a finite number");
    return make(params);
  };
  ParamMap defaults;
  for (const auto& p : d.params) defaults[p.name] = p.default_value;
  const ErasedChaplygin sys0 = build(defaults);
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
  if (!(std::isfinite(d.base.box) && d.base.box > 0))
    throw std::invalid_argument("chaplygin_system_info(" + name +
                                "): base.box must be a positive finite half-width");
  info.base_topology = d.base;
  info.group = std::move(d.group);
  auto point = [names = info.base_coords](const ParamMap& at) {
    VecX x(static_cast<int>(names.size()));
    for (size_t i = 0; i < names.size(); ++i) x(static_cast<int>(i)) = at.at(names[i]);
    return x;
  };
  // The model itself (μ, μ0, β, Christoffel symbols: what the Python
  // module's System offers beside drift and measure).
  info.nh_model = [build](const ParamMap& params) {
    return std::shared_ptr<const NonholonomicModel>(make_chaplygin_nh_model(build(params)));
  };
  info.model = [build](const ParamMap& params) {
    return std::shared_ptr<const ChaplyginModel>(detail::erased_chaplygin_model(build(params)));
  };
  info.drift = [build, point, names = info.base_coords](const ParamMap& params,
                                                        const ParamMap& at) {
    auto model = detail::erased_chaplygin_model(build(params));
    const VecX x = point(at);
    return drift_result(*model, x, names);
  };
  info.measure = [build, point, base = d.base](const ParamMap& params,
                                               const std::vector<ParamMap>& at) {
    auto model = detail::erased_chaplygin_model(build(params));
    std::vector<VecX> pts;
    for (const auto& p : at) pts.push_back(point(p));
    MeasureResult r = measure_verdict(*model, base, pts);
    r.points = at;
    return r;
  };
  info.simulate = [build, name, coords = d.coords](const ParamMap& params, const ParamMap& start) {
    return detail::erased_chaplygin_simulation(build(params), name, coords, start);
  };
  return info;
}

}  // namespace nhdiff::mechanics
