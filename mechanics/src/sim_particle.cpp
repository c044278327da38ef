// Constrained Brownian motion of the non-holonomic particle ż = f(y) ẋ.
#include "chaplygin_simulation.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"

namespace nhdiff::mechanics {

SimulationSpec particle_simulation(double a, double eps, const std::vector<std::string>& coords,
                                   const ParamMap& start) {
  return detail::chaplygin_simulation<3, 2>(NonholonomicParticleSystem{a, eps}, "particle", coords,
                                            start);
}

}  // namespace nhdiff::mechanics
