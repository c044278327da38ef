// Constrained Brownian motion of the vertical rolling disk.
#include "chaplygin_simulation.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"

namespace nhdiff::mechanics {

SimulationSpec rolling_disk_simulation(const RollingDiskParams& p,
                                       const std::vector<std::string>& coords,
                                       const ParamMap& start) {
  validate(p);
  return detail::chaplygin_simulation<4, 2>(RollingDiskSystem{p}, "rolling_disk", coords, start);
}

}  // namespace nhdiff::mechanics
