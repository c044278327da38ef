// Mechanics claims, part: examples (registered from register_mechanics_claims).
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {

void register_mechanics_examples_claims(Registry& r) { (void)r; }

}  // namespace nhdiff::verify
