// Checks of the claims owned by the stochastic layer.
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {

void register_stochastic_claims(Registry& r) { (void)r; }

}  // namespace nhdiff::verify
