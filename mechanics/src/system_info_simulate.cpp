// Constrained Brownian motion of a user's system (both engines), compiled
// once for ErasedChaplygin.
#include "chaplygin_simulation.hpp"
#include "erased_constructions.hpp"

namespace nhdiff::mechanics::detail {

SimulationSpec erased_chaplygin_simulation(const ErasedChaplygin& sys, const std::string& name,
                                           const std::vector<std::string>& coords,
                                           const ParamMap& start) {
  return chaplygin_simulation<>(sys, name, coords, start);
}

}  // namespace nhdiff::mechanics::detail
