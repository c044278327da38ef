#include "commands.hpp"
namespace nhdiff::cli {
void add_report_command(CLI::App& app, int& exit_code) { (void)app; (void)exit_code; }
}
