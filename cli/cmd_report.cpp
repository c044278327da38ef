// nhdiff report — regenerate papers/: the reproduction ledger and the errata.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/report.hpp"

namespace nhdiff::cli {
namespace {
struct ReportOptions {
  std::string out = "papers";
  bool quick = false;
  std::uint64_t seed = 20260101;
};

int run_report(const ReportOptions& o) {
  using namespace nhdiff::verify;
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) return usage_error("report: --out '" + o.out + "' cannot be created: " + ec.message());
  const Registry& reg = Registry::instance();
  std::vector<RunRecord> runs;
  int failed = 0;
  for (const auto& c : reg.claims()) {
    std::cerr << "report: " << c.id << "\n";
    RunRecord r{&c, reg.run(c, o.seed, o.quick)};
    failed += r.result.verdict == Verdict::failed;
    runs.push_back(std::move(r));
  }
  std::ofstream(fs::path(o.out) / "ledger.md") << render_ledger(runs, o.seed, o.quick);
  std::ofstream(fs::path(o.out) / "errata.md") << render_errata(reg);
  std::cout << "wrote " << (fs::path(o.out) / "ledger.md").string() << " and "
            << (fs::path(o.out) / "errata.md").string() << "\n";
  return failed ? 1 : 0;
}
}  // namespace

void add_report_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* sub = app.add_subcommand(
      "report", "Regenerate the reproduction ledger and errata (papers/) from the registry");
  sub->add_option("--out", o->out, "Output directory")->capture_default_str();
  sub->add_flag("--quick", o->quick, "Use the CI-sized counts");
  sub->add_option("--seed", o->seed, "Global seed")->capture_default_str();
  sub->callback([o, &exit_code] { exit_code = run_report(*o); });
}
}  // namespace nhdiff::cli
