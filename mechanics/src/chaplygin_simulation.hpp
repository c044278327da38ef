#pragma once
// Private: the one template behind robot_simulation & co. (simulation.hpp);
// included by one .cpp per system so that the AD instantiations of erase()
// compile in parallel and once.  The template itself is public
// (system_info.hpp: constrained_brownian_simulation).
#include "nhdiff/mechanics/system_info.hpp"

namespace nhdiff::mechanics::detail {

template <class Sys>
SimulationSpec chaplygin_simulation(const Sys& sys, const std::string& name,
                                    const std::vector<std::string>& coords, const ParamMap& start) {
  return constrained_brownian_simulation(sys, name, coords, start);
}

}  // namespace nhdiff::mechanics::detail
