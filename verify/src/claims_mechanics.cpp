// Checks of the claims owned by the mechanics layer.
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {

void register_mechanics_claims(Registry& r) { (void)r; }

}  // namespace nhdiff::verify
