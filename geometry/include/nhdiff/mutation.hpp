#pragma once
// Mutation-testing hooks (issue #8 item 2).
//
//   if (NHDIFF_MUTANT("name")) <the plausible mistake>;
//
// In the normal (shipped) build NHDIFF_MUTANT(name) is the constant `false`:
// the branch is dead code, no symbol is referenced and nhdiff::mutation is
// not even declared (geometry/tests/test_mutation.cpp checks this).  In the
// instrumented build (CMake option NHDIFF_MUTANTS=ON, never installed) it is
// ::nhdiff::mutation::active("name"), true exactly when the environment
// variable NHDIFF_MUTANT (read once) names this mutant; each such call is
// counted, so a mutant whose hook is never reached is reported as a harness
// bug rather than as a survivor.
//
// The list of mutants with their descriptions is verify/mutants/mutants.tsv;
// `make mutants` (scripts/mutants.py) runs the quick claims under each.
//
// The switch lives in the generated header nhdiff/mutation_config.hpp
// (${CMAKE_BINARY_DIR}/generated, empty in the normal build), so that only
// the translation units that include this header differ between the two
// builds and ccache hits for all others.
#include "nhdiff/mutation_config.hpp"

#if defined(NHDIFF_MUTANTS)
namespace nhdiff::mutation {
/// True when NHDIFF_MUTANT equals `name`; counts the call when it does.
bool active(const char* name) noexcept;
/// The active mutant's name ("" when none) and how often its hook was reached.
const char* active_name() noexcept;
long long hits() noexcept;
/// One line on stderr: this is an instrumented build, and which mutant is
/// active; at exit one more line with the hook count (scripts/mutants.py
/// reads it).
void announce() noexcept;
}  // namespace nhdiff::mutation
#define NHDIFF_MUTANT(name) (::nhdiff::mutation::active(name))
#else
#define NHDIFF_MUTANT(name) false
#endif
