#pragma once
// Figures of `nhdiff report`: data computed in the run, written as gnuplot
// data and script files and rendered by gnuplot to PNG and SVG.
//
// A figure is a name, a title, axis labels and a list of data series.  Each
// series is a table (named columns, rows of doubles) plus how to draw it
// (one or more Draw entries: which columns, lines / points / a band / boxes).
// write_figure() puts, into a directory DIR,
//   DIR/<name>.dat   every series as one data block (gnuplot `index i`),
//                    with a header comment: the figure, the mode and seed,
//                    the figure's notes (what computed the data, path
//                    counts, steps, seeds) and per block its columns and note;
//   DIR/<name>.gp    the gnuplot script (self-contained, paths relative to
//                    DIR), which writes
//   DIR/<name>.svg and DIR/<name>.png   (svg terminal; pngcairo, or the png
//                    terminal when gnuplot lacks cairo),
// the images only when gnuplot is available.  Every value is checked before
// anything is written: a non-finite value is a FigureError naming the
// figure, the series, the row and the column — never written silently.
//
// Adding a figure is one function `Figure f(const FigureContext&)` that
// computes its series, plus one line in builtin_figures() (figures.cpp).
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace nhdiff::verify::figures {

/// A figure's data are bad (non-finite value, row of the wrong width, a draw
/// naming a column that does not exist); the message names the series.
struct FigureError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class Style {
  line,    ///< using x:y, solid line
  dashed,  ///< using x:y, dashed line
  points,  ///< using x:y, filled circles
  band,    ///< using x:lo:hi, filled translucent band (filledcurves)
  boxes,   ///< using x:y:xlo:xhi:ylo:yhi, translucent rectangles (boxxyerror)
};

/// One plot element of a series: the gnuplot `using` columns (1-based,
/// e.g. {2, 3}), the style, the legend entry ("" = no legend entry) and the
/// colour (a gnuplot colour name or "#rrggbb"; "" = gnuplot's choice).
struct Draw {
  std::vector<int> columns;
  Style style = Style::line;
  std::string title;
  std::string color;
};

struct Series {
  std::string name;                  ///< names the data block (and errors)
  std::vector<std::string> columns;  ///< column names, e.g. {"t", "x", "y"}
  std::vector<std::vector<double>> rows;
  std::string note;  ///< what computed it (written into the .dat header)
  std::vector<Draw> draws;
  void add(std::vector<double> row) { rows.push_back(std::move(row)); }
};

/// A zoomed copy of the whole plot drawn on top of it (gnuplot multiplot):
/// data range [x0, x1] × [y0, y1], placed at screen origin (ox, oy) with
/// screen size (w, h); the zoomed region is outlined on the main plot.
struct Inset {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double ox = 0.5, oy = 0.5, w = 0.4, h = 0.4;
  std::string title;
};

struct Figure {
  std::string name;  ///< file stem: [a-z0-9_-]+
  std::string title;
  std::string xlabel, ylabel;
  bool equal_axes = false;        ///< same scale on x and y (a path in the plane)
  std::string key = "top right";  ///< gnuplot `set key` position
  std::optional<Inset> inset;     ///< a zoomed view, drawn inside the plot
  /// What computed the data: methods, path counts, steps, seeds, checks
  /// (each a line of the .dat header and a sentence of the ledger caption).
  std::vector<std::string> notes;
  std::vector<Series> series;
};

/// What a figure function is given: its own seed (from the report's global
/// seed and the figure name), the mode (quick = ctest-sized) and the number
/// of worker threads for ensembles (results do not depend on it).
struct FigureContext {
  std::uint64_t seed = 0;
  bool quick = false;
  int threads = 1;
};

using FigureFn = std::function<Figure(const FigureContext&)>;
struct FigureEntry {
  std::string name;
  FigureFn make;
};

/// The report's figures, in order.
const std::vector<FigureEntry>& builtin_figures();

/// Seed of figure `name` under the global seed (Registry::claim_seed of
/// "figure:" + name).
std::uint64_t figure_seed(std::uint64_t global, const std::string& name);

/// Figure 1, "Noisy wheels" (Section 5.2, after e:A^u).
Figure noisy_wheels_figure(const FigureContext& ctx);
/// Hook for the planned control of `nhdiff plan wheels`: when it returns a
/// series (columns t, x, y, say, with its Draw entries), figure 1 draws it
/// as well.  No planning exists yet, so it returns std::nullopt.
std::optional<Series> wheels_planned_mean_series(const FigureContext& ctx);
/// Figure 2, "Snakeboard" (Section 5.3): noise-free path, the mean to T = 10
/// with ±2 s.e. boxes (stopped and crossing), three sample paths; the data
/// of papers/snakeboard.md (figures_snakeboard.cpp).
Figure snakeboard_figure(const FigureContext& ctx);
/// Figure 3, "Robot": E[x_t] of the robot's constrained Brownian motion
/// against the printed and the derived law of sec5:robot-backward-drift.
Figure robot_drift_figure(const FigureContext& ctx);

/// Throws FigureError unless every value is finite, every row has as many
/// entries as the series has columns, every draw names existing columns
/// (as many as its style needs) and the name is a valid file stem.
void validate(const Figure& f);

/// The .dat text (validate()s first); `mode_line` goes into the header.
std::string render_dat(const Figure& f, const std::string& mode_line);
/// The gnuplot script: reads <name>.dat, writes <name>.svg and <name>.png
/// in the current directory (write_figure runs gnuplot in DIR).
std::string render_gnuplot(const Figure& f);

/// The gnuplot program to use: $NHDIFF_GNUPLOT when set (empty or a path
/// that is not executable: none), else the one found at configure time if
/// it is still executable, else `gnuplot` on PATH; "" when there is none.
std::string find_gnuplot();

/// What happened to one figure.
struct FigureOutcome {
  std::string name, title;
  std::vector<std::string> notes;
  std::string dat, gp, png, svg;  ///< file names inside DIR ("" = not written)
  bool data_ok = false;           ///< .dat and .gp written
  bool rendered = false;          ///< gnuplot produced non-empty PNG and SVG
  std::string error;              ///< why not (data error, gnuplot missing or failed)
};

/// validate(), write DIR/<name>.dat and .gp, then, if `gnuplot` is not
/// empty, run it in DIR and check that the PNG and SVG exist and are not
/// empty.  Never throws for bad data or a failing gnuplot (the outcome says
/// so); throws FigureError when DIR cannot be written.
FigureOutcome write_figure(const Figure& f, const std::string& dir, const std::string& gnuplot,
                           const std::string& mode_line);

/// Compute (exceptions of a figure function become its outcome's error)
/// and write every figure of `entries` into `dir`.
std::vector<FigureOutcome> make_figures(const std::vector<FigureEntry>& entries,
                                        const FigureContext& base, std::uint64_t global_seed,
                                        const std::string& dir, const std::string& gnuplot);

}  // namespace nhdiff::verify::figures
