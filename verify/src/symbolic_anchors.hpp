#pragma once
// The committed results of the SymPy anchors (verify/symbolic/out/*.json),
// embedded in the program at configure time (verify/CMakeLists.txt), so that
// a claim reads the derivation's numbers instead of re-typing a formula and
// works wherever the binary is run.  Which anchors are embedded is listed in
// verify/CMakeLists.txt (NHDIFF_EMBEDDED_ANCHORS); editing one of those JSON
// files re-runs the configure step.
#include <string>

namespace nhdiff::verify {

/// The JSON text of anchor `name` (e.g. "nh_particle_torus"); throws
/// std::runtime_error naming the anchor when it is not embedded.
const std::string& symbolic_anchor_json(const std::string& name);

}  // namespace nhdiff::verify
