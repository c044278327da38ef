#pragma once
#include <string>
#include <vector>

#include "nhdiff/verify/figures.hpp"
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {

struct RunRecord {
  const Claim* claim;
  Result result;
};

/// Markdown ledger: id → statement → where checked → verdict, then the
/// figures section (render_figures_section) when `figures` is not empty.
std::string render_ledger(const std::vector<RunRecord>& runs, std::uint64_t seed, bool quick,
                          const std::vector<figures::FigureOutcome>& figures = {},
                          const std::string& figures_dir = "figures");
/// "## Figures": per figure its title, the PNG as a markdown image, links to
/// the SVG, the data and the gnuplot script (relative to the ledger's
/// directory: `figures_dir`/<file>), its notes, or why it is missing.
std::string render_figures_section(const std::vector<figures::FigureOutcome>& figures,
                                   const std::string& figures_dir);
/// Markdown errata, rendered from the run (issue 22 item 1): one entry per
/// claim whose verdict in `runs` is `corrected`, with the recorded text
/// (what is printed, what is right, how it was derived) and the run's own
/// numbers: every printed sub-check with its outcome, residual, band and
/// rejection threshold, and the evidence sub-checks the derived form rests
/// on.  A claim with an erratum text whose run did not reject the printed
/// form is listed as such, never as an erratum.
std::string render_errata(const std::vector<RunRecord>& runs, std::uint64_t seed, bool quick);

}  // namespace nhdiff::verify
