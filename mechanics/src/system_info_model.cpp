// The Chaplygin model (β, b, the curvature, the density: chaplygin_model.hpp)
// of a user's system, compiled once for ErasedChaplygin.
#include "erased_constructions.hpp"

namespace nhdiff::mechanics::detail {

std::unique_ptr<ChaplyginModel> erased_chaplygin_model(const ErasedChaplygin& sys) {
  return make_chaplygin_model(sys);
}

}  // namespace nhdiff::mechanics::detail
