// Figure 2, "Snakeboard" (Section 5.3, the paper's second plot, which stops
// at t ≈ 1): the noise-free centre-of-mass path, the mean of the stochastic
// snakeboard to T = 10 with ±2 standard-error boxes, and three sample paths.
// The data are those of papers/snakeboard.md (report_snakeboard.hpp; one
// computation serves both).
#include <sstream>

#include "nhdiff/mechanics/snakeboard_study.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/figures.hpp"
#include "nhdiff/verify/report_snakeboard.hpp"

namespace nhdiff::verify::figures {

Figure snakeboard_figure(const FigureContext& ctx) {
  const auto& studies = snakeboard_studies(ctx.quick, ctx.seed, ctx.threads);
  Figure f;
  f.name = "fig2_snakeboard";
  f.title = "Snakeboard (Section 5.3): noise-free path, mean E[(x_t, y_t)] to T = 10, sample paths";
  f.xlabel = "x";
  f.ylabel = "y";
  f.equal_axes = true;
  f.key = "outside right top";
  const auto& first = studies.front();
  {
    Series det{"noise-free centre of mass (sigma = 0)", {"t", "x", "y"}, {}, "", {}};
    for (const auto& pt : first.deterministic) det.add({pt.t, pt.x, pt.y});
    det.note =
        "the joint SDE with sigma = 0, Euler-Heun, " + std::to_string(first.steps) + " steps";
    det.draws = {{{2, 3}, Style::line, "noise-free", "blue"}};
    f.series.push_back(det);
  }
  const char* colors[] = {"magenta", "dark-orange", "dark-green"};
  int k = 0;
  for (const auto& st : studies) {
    std::ostringstream tag;
    tag << "sigma = " << st.params.sigma << (st.params.delta == 0.0 ? ", crossing" : ", stopped");
    Series m{"mean, reconstructed, " + tag.str(),
             {"t", "Ex", "Ey", "x_lo", "x_hi", "y_lo", "y_hi"},
             {},
             "",
             {}};
    m.add({0.0, st.q0(2), st.q0(3), st.q0(2), st.q0(2), st.q0(3), st.q0(3)});
    for (const auto& r : st.rows)
      m.add({r.t, r.zx, r.zy, r.zx - 2 * r.zx_se, r.zx + 2 * r.zx_se, r.zy - 2 * r.zy_se,
             r.zy + 2 * r.zy_se});
    std::ostringstream note;
    note << "Z = E[g|X] X^h (homogeneous coordinates), " << st.paths << " paths, " << st.steps
         << " Euler-Heun steps, seed " << st.seed << ", stopped at |cos phi| < " << st.params.delta
         << " (P(tau <= 10) = " << st.rows.back().p_stopped << "), boxes +-2 se";
    m.note = note.str();
    m.draws = {{{2, 3, 4, 5, 6, 7}, Style::boxes, "±2 s.e., " + tag.str(), colors[k % 3]},
               {{2, 3}, Style::dashed, "mean, " + tag.str(), colors[k % 3]}};
    f.notes.push_back("Mean (" + tag.str() + "): " + note.str());
    f.series.push_back(m);
    ++k;
  }
  // The means stay within a few hundredths of the start (the built-in gait,
  // equal frequencies and no phase shift, encloses no area in shape space),
  // so an inset zooms on them and on the noise-free path.
  {
    // NaN-keeping extrema (a non-finite value also fails validate()).
    auto x0 = Extremum::min("inset x", 1e300), x1 = Extremum::max("inset x", -1e300);
    auto y0 = Extremum::min("inset y", 1e300), y1 = Extremum::max("inset y", -1e300);
    for (const auto& s : f.series)
      for (const auto& r : s.rows) {
        x0.add(r[1]), x1.add(r[1]);
        y0.add(r[2]), y1.add(r[2]);
      }
    const double w = x1.value() - x0.value(), h = y1.value() - y0.value();
    const double pad = 0.1 * (w > h ? w : h) + 1e-3;
    Inset in;
    in.x0 = x0.value() - pad, in.x1 = x1.value() + pad, in.y0 = y0.value() - pad,
    in.y1 = y1.value() + pad;
    in.ox = 0.62, in.oy = 0.08, in.w = 0.36, in.h = 0.36;
    in.title = "means and noise-free path (zoom)";
    f.inset = in;
  }
  const auto& noisy = studies.back();
  int j = 0;
  for (const auto& path : noisy.samples) {
    Series s{
        "sample path " + std::to_string(j + 1) + ", sigma = " + std::to_string(noisy.params.sigma),
        {"t", "x", "y"},
        {},
        "",
        {}};
    for (const auto& pt : path) s.add({pt.t, pt.x, pt.y});
    s.note =
        "path " + std::to_string(j) + " of the fine ensemble's stream (until it stops or t = 10)";
    s.draws = {{{2, 3}, Style::line, j == 0 ? "sample paths (σ = 0.3, crossing)" : "", "gray"}};
    f.series.push_back(s);
    ++j;
  }
  f.notes.push_back(
      "Built-in parameters and gait (nhdiff systems), start (0, 0, 0, 0, 0.5); data as "
      "papers/snakeboard.md");
  return f;
}

}  // namespace nhdiff::verify::figures
