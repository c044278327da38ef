// nhdiff simulate — owned by the stochastic layer.
#include "commands.hpp"

namespace nhdiff::cli {
void add_simulate_command(CLI::App& app, int& exit_code) { (void)app; (void)exit_code; }
}  // namespace nhdiff::cli
