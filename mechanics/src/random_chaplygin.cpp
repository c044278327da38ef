#include "nhdiff/mechanics/systems/random_chaplygin.hpp"

#include "nhdiff/mechanics/chaplygin_model.hpp"

namespace nhdiff::mechanics {

std::unique_ptr<ChaplyginModel> make_random_chaplygin_model(std::uint64_t seed, double eps) {
  if (!(eps >= 0.0 && eps <= 0.8))
    throw InputError(
        "random_chaplygin: parameter eps must lie in [0, 0.8] (metric stays positive definite)");
  return make_chaplygin_model(RandomChaplyginSystem::sample(seed, eps));
}

}  // namespace nhdiff::mechanics
