// The normal build carries no mutants (mutation.hpp, issue #8 item 2): the
// hook is the constant false, and nhdiff::mutation::active is not declared
// at all (the variable below would clash with it otherwise), so no mutant
// code can be reached whatever NHDIFF_MUTANT says (ctest sets it).
#include "nhdiff/mutation.hpp"

#if defined(NHDIFF_MUTANTS)
#error \
    "the normal build defines NHDIFF_MUTANTS: mutation_config.hpp of the instrumented build leaked in"
#endif

namespace nhdiff::mutation {
[[maybe_unused]] inline constexpr int active = 0;  // clashes with the instrumented declaration
}

static_assert(!NHDIFF_MUTANT("pi_identity"), "NHDIFF_MUTANT must be the constant false");
static_assert(noexcept(NHDIFF_MUTANT("any")), "NHDIFF_MUTANT must be a plain constant");

int main() {
  if (NHDIFF_MUTANT("pi_identity")) return 1;
  return 0;
}
