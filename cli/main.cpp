// The `nhdiff` command line program (contract: README.md, DESIGN.md).
#include "nhdiff/cli/run.hpp"
#include "nhdiff/mutation.hpp"

int main(int argc, char** argv) {
#if defined(NHDIFF_MUTANTS)
  ::nhdiff::mutation::announce();
#endif
  return nhdiff::cli::run(argc, argv);
}
