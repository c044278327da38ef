// The `nhdiff` command line program (contract: README.md, DESIGN.md).
#include <iostream>

#include "commands.hpp"
#include "nhdiff/geometry/types.hpp"

namespace nhdiff::cli {
int usage_error(const std::string& msg) {
  std::cerr << "nhdiff: " << msg << "\n";
  return 2;
}
}  // namespace nhdiff::cli

int main(int argc, char** argv) {
  using namespace nhdiff::cli;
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
