// nhdiff systems / drift / measure — owned by the mechanics layer.
#include "commands.hpp"

namespace nhdiff::cli {
void add_system_commands(CLI::App& app, int& exit_code) { (void)app; (void)exit_code; }
}  // namespace nhdiff::cli
