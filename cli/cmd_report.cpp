// nhdiff report — regenerate papers/: the reproduction ledger, the errata and
// the figures (papers/figures/: data, gnuplot scripts, PNG and SVG).
//
// Exit status: 0 when no claim failed and every figure's data were computed
// and written (and rendered, when gnuplot is available); 1 when a claim
// failed, a figure's data could not be computed or were not finite, or
// gnuplot ran and failed; 2 for bad input.  Without gnuplot the .dat and .gp
// files are still written, the ledger and stderr say that the images were not
// rendered, and that alone does not change the exit status.
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "nhdiff/geometry/numbers.hpp"
#include "nhdiff/source_hash.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/verify/figures.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/report.hpp"
#include "nhdiff/verify/report_snakeboard.hpp"

namespace nhdiff::cli {
namespace {
struct ReportOptions {
  std::string out = "papers";
  bool quick = false;
  bool figures_only = false;
  bool no_figures = false;
  int threads = 0;
  int jobs = 0;  ///< claims run at once; ≤ 0: hardware concurrency
  std::uint64_t seed = 20260101;
};

/// "mutation table current: …" or "mutation table stale: ran at X, tree at Y":
/// the commit and source hash recorded in `path` (scripts/mutants.py) against
/// the hash of the sources this program was built from (NHDIFF_SOURCE_HASH,
/// cmake/source_hash.cmake).
std::string mutation_table_status(const std::string& path) {
  std::ifstream in(path);
  if (!in) return "no mutation table at " + path + " (make mutants writes it)";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::smatch m;
  static const std::regex run_line(
      R"(at commit ([0-9a-f]+)( with local changes)?(, sources ([0-9a-f]{16}))?)");
  const std::string tree = NHDIFF_SOURCE_HASH;
  if (!std::regex_search(text, m, run_line))
    return "mutation table stale: it records no commit, tree at sources " + tree;
  const std::string at = m[1].str() + (m[2].matched ? " with local changes" : "");
  if (!m[4].matched)
    return "mutation table stale: ran at " + at + " (no source hash recorded), tree at sources " +
           tree;
  if (m[4].str() != tree)
    return "mutation table stale: ran at " + at + " (sources " + m[4].str() +
           "), tree at sources " + tree;
  return "mutation table current: ran at " + at + " on these sources (" + tree + ")";
}

int run_report(const ReportOptions& o) {
  using namespace nhdiff::verify;
  namespace fs = std::filesystem;
  if (o.figures_only && o.no_figures)
    return usage_error("report: --figures-only and --no-figures exclude each other");
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) return usage_error("report: --out '" + o.out + "' cannot be created: " + ec.message());
  int failed = 0;

  std::vector<figures::FigureOutcome> figs;
  if (!o.no_figures) {
    const std::string gnuplot = figures::find_gnuplot();
    if (gnuplot.empty())
      std::cerr << "report: gnuplot not found (install gnuplot-nox, or set NHDIFF_GNUPLOT): "
                   "writing the figures' data and scripts without images\n";
    figures::FigureContext ctx;
    ctx.quick = o.quick;
    ctx.threads = o.threads > 0
                      ? o.threads
                      : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const std::string dir = (fs::path(o.out) / "figures").string();
    for (const auto& e : figures::builtin_figures()) {
      std::cerr << "report: figure " << e.name << "\n";
      auto one = figures::make_figures({e}, ctx, o.seed, dir, gnuplot);
      for (auto& f : one) {
        if (!f.data_ok || (!f.rendered && !gnuplot.empty())) {
          ++failed;
          std::cerr << "report: figure " << f.name << ": " << f.error << "\n";
        }
        figs.push_back(std::move(f));
      }
    }
    std::cout << "wrote " << figs.size() << " figures to " << dir << "\n";
  }
  {
    // papers/snakeboard.md: the same runs as figure 2 (same seed, computed once).
    const int th = o.threads > 0
                       ? o.threads
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    try {
      const auto& st =
          snakeboard_studies(o.quick, figures::figure_seed(o.seed, "fig2_snakeboard"), th);
      write_file_checked("report", (fs::path(o.out) / "snakeboard.md").string(),
                         render_snakeboard_study(st));
      std::cout << "wrote " << (fs::path(o.out) / "snakeboard.md").string() << "\n";
    } catch (const std::exception& e) {
      ++failed;
      std::cerr << "report: snakeboard study: " << e.what() << "\n";
    }
  }
  if (o.figures_only) return failed ? 1 : 0;

  const Registry& reg = Registry::instance();
  // The claims run two (or --jobs) at a time, as in `nhdiff verify`; the
  // ledger keeps catalogue order and each claim's numbers do not depend on it.
  std::vector<const Claim*> claims;
  for (const auto& c : reg.claims()) claims.push_back(&c);
  std::vector<Result> results(claims.size());
  {
    std::atomic<std::size_t> next{0};
    std::mutex mu;
    auto work = [&] {
      for (std::size_t i; (i = next.fetch_add(1)) < claims.size();) {
        Result r = reg.run(*claims[i], o.seed, o.quick);
        std::lock_guard<std::mutex> lk(mu);
        std::cerr << "report: " << claims[i]->id << " " << to_string(r.verdict) << "\n";
        results[i] = std::move(r);
      }
    };
    const int jobs =
        std::max(1, o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (int w = 1; w < jobs; ++w) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  std::vector<RunRecord> runs;
  for (std::size_t i = 0; i < claims.size(); ++i) {
    RunRecord r{claims[i], std::move(results[i])};
    failed += r.result.verdict == Verdict::failed;
    runs.push_back(std::move(r));
  }
  // Whether papers/mutants.md ran on these sources (issue 22 item 2).
  const std::string mutation_status =
      mutation_table_status((fs::path(o.out) / "mutants.md").string());
  std::cerr << "report: " << mutation_status << "\n";
  // The errata first and the ledger last, each by checked atomic rename: an
  // interrupted or failing report leaves the previous ledger intact.
  write_file_checked("report", (fs::path(o.out) / "errata.md").string(),
                     render_errata(runs, o.seed, o.quick));
  write_file_checked(
      "report", (fs::path(o.out) / "ledger.md").string(),
      render_ledger(runs, o.seed, o.quick, figs, "figures") +
          "\n## Past the paper\n\n- [The stochastic snakeboard to T = 10](snakeboard.md): the mean "
          "from the direct simulation and from the mean reconstruction, stopped at and crossing "
          "the "
          "singular set, with bias budgets; the paper's naive scheme and the causes of its "
          "blow-up.\n"
          "- `nhdiff plan wheels`: open-loop controls whose mean follows the nominal path (figure "
          "1, "
          "planned mean).\n"
          "\n## Mutation testing\n\n[The kill table](mutants.md) (`make mutants`): " +
          mutation_status + ".\n");
  std::cout << "wrote " << (fs::path(o.out) / "ledger.md").string() << " and "
            << (fs::path(o.out) / "errata.md").string() << "\n";
  return failed ? 1 : 0;
}
}  // namespace

void add_report_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* sub = app.add_subcommand(
      "report",
      "Regenerate the reproduction ledger, errata and figures (papers/) from the registry");
  sub->add_option("--out", o->out, "Output directory")->capture_default_str();
  sub->add_flag("--quick", o->quick, "Use the CI-sized counts (claims and figures)");
  add_integer_option(sub, "--jobs", o->jobs, 1, kMaxThreads,
                     "Claims run at once; numbers do not depend on it", "the hardware threads");
  sub->add_flag("--figures-only", o->figures_only,
                "Only compute and write the figures (OUT/figures/); leave the ledger alone");
  sub->add_flag("--no-figures", o->no_figures, "Skip the figures");
  add_integer_option(sub, "--threads", o->threads, 1, kMaxThreads,
                     "Worker threads of the figures' ensembles (results do not depend on it)",
                     "all cores");
  add_seed_option(sub, "--seed", o->seed, "Global seed");
  sub->callback([o, &exit_code] { exit_code = run_report(*o); });
}
}  // namespace nhdiff::cli
