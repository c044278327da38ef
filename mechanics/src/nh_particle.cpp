#include "nhdiff/mechanics/systems/nh_particle.hpp"

#include <sstream>

#include "nhdiff/mechanics/chaplygin_model.hpp"

namespace nhdiff::mechanics {

std::unique_ptr<ChaplyginModel> make_nh_particle_model(double a, double eps) {
  if (!std::isfinite(a) || !std::isfinite(eps)) {
    std::ostringstream os;
    os << "nh_particle: parameters a = " << a << ", eps = " << eps << " must be finite";
    throw InputError(os.str());
  }
  return make_chaplygin_model(NonholonomicParticleSystem{a, eps});
}

}  // namespace nhdiff::mechanics
