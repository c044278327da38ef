#pragma once
// Subcommands of the `nhdiff` program.  Each add_* function registers one or
// more subcommands on the CLI11 app; the callback stores the process exit
// status in `exit_code` (0 ok, 1 a claim failed / a run failed, 2 usage or
// input error).  Errors go to stderr as one line naming the bad argument.
#include <CLI/CLI.hpp>
#include <string>

#include "nhdiff/mechanics/system_registry.hpp"

namespace nhdiff::cli {

void add_verify_command(CLI::App& app, int& exit_code);
void add_report_command(CLI::App& app, int& exit_code);
/// systems, drift, measure (mechanics layer).
void add_system_commands(CLI::App& app, int& exit_code);
/// simulate (stochastic layer, built-in systems).
void add_simulate_command(CLI::App& app, int& exit_code);
/// plan (planning under noise, systems with a `plan` hook).
void add_plan_command(CLI::App& app, int& exit_code);

/// The systems of this run: the built-in ones and those given to run().
const mechanics::SystemRegistry& registry();

/// Print "nhdiff: <msg>" on stderr and return 2.
int usage_error(const std::string& msg);

/// Write `contents` to `path`, checked: a regular file (or a new one) is
/// written to a temp file of this process in the same directory and renamed
/// over it, so a failure leaves the previous file intact; anything else (a
/// device, a pipe) is written in place.  Every failure — open, write,
/// flush, close, rename; a full disk, a file-size limit — is an InputError
/// naming `what` and the path, with the system's reason.  An empty path is
/// an InputError too.
void write_file_checked(const std::string& what, const std::string& path,
                        const std::string& contents);

/// Whether `path` names something other than a regular file that exists
/// (a device, a pipe): no checkpoint is put beside such an --out.
bool is_special_file(const std::string& path);

}  // namespace nhdiff::cli
