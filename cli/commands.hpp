#pragma once
// Subcommands of the `nhdiff` program.  Each add_* function registers one or
// more subcommands on the CLI11 app; the callback stores the process exit
// status in `exit_code` (0 ok, 1 a claim failed / a run failed, 2 usage or
// input error).  Errors go to stderr as one line naming the bad argument.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "nhdiff/geometry/files.hpp"
#include "nhdiff/geometry/types.hpp"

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

/// Numeric options, read by the one strict rule of nhdiff/geometry/numbers.hpp
/// (whole text, no wrap-around, finite reals, the range in the message).
/// `shown_default` is what --help prints as the default (empty: the value).
CLI::Option* add_integer_option(CLI::App* sub, const std::string& name, int& target, int lo, int hi,
                                const std::string& desc, const std::string& shown_default = "");
CLI::Option* add_integer_option(CLI::App* sub, const std::string& name, long long& target,
                                long long lo, long long hi, const std::string& desc,
                                const std::string& shown_default = "");
/// A seed: any integer in [0, 2^64 − 1].
CLI::Option* add_seed_option(CLI::App* sub, const std::string& name, std::uint64_t& target,
                             const std::string& desc);
/// A finite real; `positive`: > 0 as well.  The target keeps its value
/// (e.g. NaN for "the system's default") unless the option is given.
CLI::Option* add_real_option(CLI::App* sub, const std::string& name, double& target, bool positive,
                             const std::string& desc);

/// Whether `word` occurs in `text` as a whole word (not inside a longer name).
bool names_word(const std::string& text, const std::string& word);

/// Runs f; an error from inside it (a singular metric, a non-finite entry,
/// a degenerate lift) gets `inputs`, the user's inputs that led to it, appended
/// in parentheses: "metric: non-finite entry (at point 1: psi1=0 psi2=0;
/// --param R=1e300)" (issue 24 item 3).  A message that already starts with
/// an option ("--") or already names one of `names` (the parameters and
/// options given) is left alone: it says what caused it.
template <class F>
auto with_inputs(const std::string& inputs, const std::vector<std::string>& names, F&& f) {
  auto add = [&](const char* what) {
    const std::string m = what;
    if (inputs.empty() || m.rfind("--", 0) == 0) return m;
    for (const auto& n : names)
      if (names_word(m, n)) return m;
    return m + " (" + inputs + ")";
  };
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(add(e.what()));
  } catch (const DomainError& e) {
    throw DomainError(add(e.what()));
  }
}

/// The shortest decimal text that reads back as exactly x (at most 17
/// significant digits): full precision without "0.29999999999999999".
std::string round_trip(double x);
/// A stream manipulator-free way to print doubles at full precision.
struct Full {
  double x;
};
std::ostream& operator<<(std::ostream& os, Full f);

/// "--param a=1, --param b=2" for the --param items the user gave.
std::string given_params(const std::vector<std::string>& params);
/// The parameter names of --param items ("R=1e300" → "R").
std::vector<std::string> param_names(const std::vector<std::string>& params);

/// The systems of this run: the built-in ones and those given to run().
const mechanics::SystemRegistry& registry();

/// Print "nhdiff: <msg>" on stderr and return 2.
int usage_error(const std::string& msg);

/// Checked writes and special files (nhdiff/geometry/files.hpp): no
/// checkpoint is put beside an --out that is a device or pipe.
using nhdiff::is_special_file;
using nhdiff::write_file_checked;

}  // namespace nhdiff::cli
