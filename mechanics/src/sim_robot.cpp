// Constrained Brownian motion of the robot (Section 5.1's noisy cart).
#include "chaplygin_simulation.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"

namespace nhdiff::mechanics {

SimulationSpec robot_simulation(const RobotParams& p, const std::vector<std::string>& coords,
                                const ParamMap& start) {
  validate(p);
  return detail::chaplygin_simulation<5, 2>(RobotSystem{p}, "robot", coords, start);
}

}  // namespace nhdiff::mechanics
