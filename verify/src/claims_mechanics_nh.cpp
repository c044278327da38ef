// Mechanics claims, part: nh (registered from register_mechanics_claims).
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {

void register_mechanics_section2_claims(Registry& r) { (void)r; }

}  // namespace nhdiff::verify
