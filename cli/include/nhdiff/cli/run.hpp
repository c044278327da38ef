#pragma once
// The whole `nhdiff` command line as a library call (target nhdiff::cli).
//
// A program that defines its own systems gets every subcommand around them:
//
//   #include <nhdiff/cli/run.hpp>
//   int main(int argc, char** argv) { return nhdiff::cli::run(argc, argv, {my_system}); }
//
// `extra` entries join the built-in ones (mechanics::system_registry()) for
// this run: `systems` lists them with their capabilities, and `drift`,
// `measure`, `simulate`, `plan` dispatch on their hooks, exactly as for a
// built-in system.  mechanics/system_info.hpp builds such an entry from a
// user's G-Chaplygin system type.
#include <vector>

#include "nhdiff/mechanics/system_registry.hpp"

namespace nhdiff::cli {

/// Parse argv and run one subcommand; returns the process exit status
/// (0 ok, 1 a claim or run failed, 2 usage or input error, with one line
/// on stderr).  An `extra` entry whose name is already taken is a usage
/// error naming it.
int run(int argc, char** argv, std::vector<mechanics::SystemInfo> extra = {});

}  // namespace nhdiff::cli
