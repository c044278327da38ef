// Constrained Brownian motion of the seeded random Chaplygin system.
#include "chaplygin_simulation.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"

namespace nhdiff::mechanics {

SimulationSpec random_chaplygin_simulation(std::uint64_t seed, double eps,
                                           const std::vector<std::string>& coords,
                                           const ParamMap& start) {
  if (!(eps >= 0.0 && eps <= 0.8))
    throw InputError(
        "random_chaplygin: parameter eps must lie in [0, 0.8] (metric stays positive definite)");
  return detail::chaplygin_simulation<4, 2>(RandomChaplyginSystem::sample(seed, eps),
                                            "random_chaplygin", coords, start);
}

}  // namespace nhdiff::mechanics
