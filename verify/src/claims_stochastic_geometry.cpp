// Checks of the stochastic-geometry claims (frame-bundle Brownian motion,
// Lie-group construction, equivariant reduction, reconstruction).  Each
// group lives in its own claims_sg_*.cpp (compile time); this file only
// registers them.
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {
namespace sg {
void register_frame_claims(Registry& r);
void register_group_claims(Registry& r);
void register_reduction_claims(Registry& r);
void register_reconstruction_claims(Registry& r);
}  // namespace sg

void register_stochastic_geometry_claims(Registry& r) {
  sg::register_frame_claims(r);
  sg::register_group_claims(r);
  sg::register_reduction_claims(r);
  sg::register_reconstruction_claims(r);
}

}  // namespace nhdiff::verify
