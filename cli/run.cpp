// nhdiff::cli::run: the `nhdiff` command line (contract: README.md,
// DESIGN.md) around the built-in systems and a program's own.
#include "nhdiff/cli/run.hpp"

#include <iostream>
#include <stdexcept>

#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "mpi.hpp"
#include "nhdiff/geometry/types.hpp"

namespace nhdiff::cli {

namespace {
const mechanics::SystemRegistry* active_registry = nullptr;
}  // namespace

int usage_error(const std::string& msg) {
  std::cerr << "nhdiff: " << msg << "\n";
  return 2;
}

const mechanics::SystemRegistry& registry() {
  return active_registry ? *active_registry : mechanics::system_registry();
}

int run(int argc, char** argv, std::vector<mechanics::SystemInfo> extra) {
  // The built-in entries, then the program's own, for this run.
  mechanics::SystemRegistry reg = mechanics::system_registry();
  for (auto& info : extra) {
    if (info.name.empty()) return usage_error("a system given to nhdiff::cli::run has no name");
    if (reg.find(info.name))
      return usage_error("system '" + info.name + "' given to nhdiff::cli::run is already registered");
    reg.add(std::move(info));
  }
  struct Activate {
    const mechanics::SystemRegistry* prev;
    explicit Activate(const mechanics::SystemRegistry* r) : prev(active_registry) { active_registry = r; }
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
    if (!std::freopen("/dev/null", "w", stdout)) return usage_error("cannot silence stdout on rank > 0");
  }

  CLI::App app{"nhdiff — geometry of non-holonomic diffusion, computable and checked"};
  app.require_subcommand(1);
  int exit_code = 0;
  add_verify_command(app, exit_code);
  add_report_command(app, exit_code);
  add_system_commands(app, exit_code);
  add_simulate_command(app, exit_code);
  add_plan_command(app, exit_code);
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      known = known || sub->check_name(argv[1]);
    if (!known)
      return usage_error(std::string("unknown subcommand '") + argv[1] +
                         "' (try: nhdiff --help)");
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
  return exit_code;
}

}  // namespace nhdiff::cli
