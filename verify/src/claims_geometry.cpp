// Checks of the claims owned by the geometry layer.
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {

void register_geometry_claims(Registry& r) { (void)r; }

}  // namespace nhdiff::verify
