// nhdiff::cli::run: the `nhdiff` command line (contract: README.md,
// DESIGN.md) around the built-in systems and a program's own.
#include "nhdiff/cli/run.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <iostream>
#include <stdexcept>

#include <cstdio>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "mpi.hpp"
#include "nhdiff/geometry/numbers.hpp"
#include "nhdiff/geometry/types.hpp"

namespace nhdiff::cli {

namespace {
const mechanics::SystemRegistry* active_registry = nullptr;
std::vector<std::string> own_system_names;  ///< the systems given to run() (this program's own)

/// The --help footer: every system of this program with its parameters,
/// their defaults and the default final time of `simulate`; a program's own
/// systems are marked as such (issue 23 item 3).
std::string systems_help() {
  std::ostringstream os;
  os.precision(17);
  os << "\nSystems of this program (`nhdiff systems --json` lists them in full):\n";
  for (const auto& s : registry().all()) {
    const bool own = std::find(own_system_names.begin(), own_system_names.end(), s.name) !=
                     own_system_names.end();
    os << "  " << s.name << (own ? " (this program's own)" : "") << ": " << s.description << "\n";
    os << "      params:";
    if (s.params.empty()) os << " none";
    for (const auto& p : s.params) os << " " << p.name << "=" << p.default_value;
    if (s.simulate) {
      try {
        const auto spec =
            mechanics::simulation_for(s, mechanics::resolve_params(s, {}), mechanics::ParamMap{});
        os << "; simulate t_end default " << spec.t_end;
      } catch (const std::exception&) {
        os << "; simulate t_end: the system's (not computable at the defaults)";
      }
    }
    os << "\n";
  }
  return os.str();
}
}  // namespace

int usage_error(const std::string& msg) {
  std::cerr << "nhdiff: " << msg << "\n";
  return 2;
}

namespace {
template <class I>
CLI::Option* add_int_like(CLI::App* sub, const std::string& name, I& target, long long lo,
                          long long hi, const std::string& desc, const std::string& shown) {
  auto* opt = sub->add_option_function<std::string>(
      name,
      [&target, name, lo, hi](const std::string& v) {
        target = static_cast<I>(parse_integer(v, name, lo, hi));
      },
      desc + " (an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "])");
  opt->default_str(shown.empty() ? std::to_string(target) : shown);
  return opt;
}
}  // namespace

CLI::Option* add_integer_option(CLI::App* sub, const std::string& name, int& target, int lo, int hi,
                                const std::string& desc, const std::string& shown_default) {
  return add_int_like(sub, name, target, lo, hi, desc, shown_default);
}
CLI::Option* add_integer_option(CLI::App* sub, const std::string& name, long long& target,
                                long long lo, long long hi, const std::string& desc,
                                const std::string& shown_default) {
  return add_int_like(sub, name, target, lo, hi, desc, shown_default);
}
CLI::Option* add_seed_option(CLI::App* sub, const std::string& name, std::uint64_t& target,
                             const std::string& desc) {
  auto* opt = sub->add_option_function<std::string>(
      name, [&target, name](const std::string& v) { target = parse_unsigned(v, name); },
      desc + " (an integer in [0, 18446744073709551615])");
  opt->default_str(std::to_string(target));
  return opt;
}
CLI::Option* add_real_option(CLI::App* sub, const std::string& name, double& target, bool positive,
                             const std::string& desc) {
  return sub->add_option_function<std::string>(
      name,
      [&target, name, positive](const std::string& v) {
        target = positive ? parse_positive_real(v, name) : parse_real(v, name);
      },
      desc);
}

std::string round_trip(double x) {
  char buf[40];
  for (int p = 15; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, x);
    if (std::strtod(buf, nullptr) == x || !std::isfinite(x)) break;
  }
  return buf;
}

std::ostream& operator<<(std::ostream& os, Full f) { return os << round_trip(f.x); }

bool names_word(const std::string& text, const std::string& word) {
  if (word.empty()) return false;
  auto is_name = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const bool left = at == 0 || !is_name(text[at - 1]);
    const std::size_t end = at + word.size();
    const bool right = end >= text.size() || !is_name(text[end]);
    if (left && right) return true;
  }
  return false;
}

std::vector<std::string> param_names(const std::vector<std::string>& params) {
  std::vector<std::string> out;
  for (const auto& p : params) out.push_back(p.substr(0, p.find('=')));
  return out;
}

std::string given_params(const std::vector<std::string>& params) {
  std::string s;
  for (const auto& p : params) s += (s.empty() ? "--param " : ", --param ") + p;
  return s;
}

const mechanics::SystemRegistry& registry() {
  return active_registry ? *active_registry : mechanics::system_registry();
}

int run(int argc, char** argv, std::vector<mechanics::SystemInfo> extra) {
  // The built-in entries, then the program's own, for this run.
  own_system_names.clear();
  mechanics::SystemRegistry reg = mechanics::system_registry();
  for (auto& info : extra) {
    if (info.name.empty()) return usage_error("a system given to nhdiff::cli::run has no name");
    if (reg.find(info.name))
      return usage_error("system '" + info.name +
                         "' given to nhdiff::cli::run is already registered");
    own_system_names.push_back(info.name);
    reg.add(std::move(info));
  }
  struct Activate {
    const mechanics::SystemRegistry* prev;
    explicit Activate(const mechanics::SystemRegistry* r) : prev(active_registry) {
      active_registry = r;
    }
    ~Activate() { active_registry = prev; }
  } activate(&reg);

  // Under mpirun: MPI for this run (or a one-line refusal without MPI).
  std::unique_ptr<mpi::Session> session;
  try {
    session = std::make_unique<mpi::Session>();
  } catch (const nhdiff::InputError& e) {
    return usage_error(e.what());
  }
  if (mpi::world().rank > 0) {
    // Only rank 0 writes output; only simulate has work for the others.
    if (!(argc > 1 && std::string(argv[1]) == "simulate")) return 0;
    if (!std::freopen("/dev/null", "w", stdout))
      return usage_error("cannot silence stdout on rank > 0");
  }

  CLI::App app{"nhdiff — geometry of non-holonomic diffusion, computable and checked"};
  app.require_subcommand(1);
  int exit_code = 0;
  add_verify_command(app, exit_code);
  add_report_command(app, exit_code);
  add_system_commands(app, exit_code);
  add_simulate_command(app, exit_code);
  add_plan_command(app, exit_code);
  app.footer(systems_help);
  for (const char* name : {"simulate", "drift", "measure", "plan", "systems"})
    app.get_subcommand(name)->footer(systems_help);
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      known = known || sub->check_name(argv[1]);
    if (!known)
      return usage_error(std::string("unknown subcommand '") + argv[1] + "' (try: nhdiff --help)");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    // One line naming what was wrong, exit status 2.
    std::string msg = e.what();
    for (auto& ch : msg)
      if (ch == '\n') ch = ' ';
    return usage_error(msg);
  } catch (const nhdiff::InputError& e) {
    return usage_error(e.what());
  } catch (const std::exception& e) {
    std::cerr << "nhdiff: " << e.what() << "\n";
    return 1;
  }
  // Everything written to stdout reaches its target or the run fails: a
  // full disk or a closed pipe must not pass for success.
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "nhdiff: writing to stdout failed"
              << (errno ? std::string(": ") + std::strerror(errno) : "") << "\n";
    return exit_code ? exit_code : 1;
  }
  return exit_code;
}

}  // namespace nhdiff::cli
