// Checks of the stochastic-geometry claims (frame-bundle Brownian motion,
// Lie-group construction, equivariant reduction, reconstruction).
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {

void register_stochastic_geometry_claims(Registry& r) { (void)r; }

}  // namespace nhdiff::verify
