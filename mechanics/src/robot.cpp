// The robot's instantiation of the Chaplygin machinery (one TU per system
// keeps the template instantiations out of every caller).
#include "nhdiff/mechanics/systems/robot.hpp"

#include "nhdiff/mechanics/chaplygin_model.hpp"

namespace nhdiff::mechanics {

std::unique_ptr<ChaplyginModel> make_robot_model(const RobotParams& p) {
  validate(p);
  return make_chaplygin_model(RobotSystem{p});
}

}  // namespace nhdiff::mechanics
