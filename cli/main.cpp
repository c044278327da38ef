// The `nhdiff` command line program (contract: README.md, DESIGN.md).
#include "nhdiff/cli/run.hpp"

int main(int argc, char** argv) { return nhdiff::cli::run(argc, argv); }
