// Figures 1 (noisy wheels, Section 5.2) and 3 (robot, Section 5.1) of
// `nhdiff report` (figures.hpp).  Everything plotted is computed here, in
// the run, from the mechanics library: the wheels SDE and its closed-form
// mean (systems/wheels.hpp), the robot's constrained Brownian motion
// (simulation.hpp, as `nhdiff simulate robot`) and its mean laws
// (systems/robot.hpp, RobotMeanLaw), through the ensemble engine.
#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>

#include "nhdiff/mechanics/simulation.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/wheels.hpp"
#include "nhdiff/mechanics/wheels_plan.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/figures.hpp"

namespace nhdiff::verify::figures {
namespace {

using namespace nhdiff::mechanics;

/// n output times k·t_end/n, k = 1..n.
std::vector<double> even_times(double t_end, int n) {
  std::vector<double> ts;
  for (int k = 1; k <= n; ++k) ts.push_back(t_end * k / n);
  return ts;
}

std::string num(double x) {
  std::ostringstream os;
  os.precision(4);
  os << x;
  return os.str();
}

}  // namespace

std::optional<Series> wheels_planned_mean_series(const FigureContext& ctx) {
  // The planned control of `nhdiff plan wheels` (mechanics::wheels_plan, the
  // default max_speed) and its mean path from the closed mean equations.
  const WheelsParams p;
  const WheelsPlan plan = wheels_plan(p);
  const int n = ctx.quick ? 60 : 400;
  std::vector<double> t(static_cast<size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) t[static_cast<size_t>(k)] = wheels_T() * k / n;
  const std::vector<WheelsMean> m = plan.planned_mean(t);
  Series s{"planned control: mean path (closed mean equations)", {"t", "Ex", "Ey"}, {}, "", {}};
  for (size_t k = 0; k < t.size(); ++k) s.add({t[k], m[k].x, m[k].y});
  std::ostringstream os;
  os << "nhdiff plan wheels (max_speed " << plan.options.max_speed
     << "): RMS of |E position - c(t)| " << plan.rms_before << " for the paper's control, "
     << plan.rms_after << " planned";
  s.note = os.str();
  s.draws = {{{2, 3}, Style::line, "planned control: E[(x_t, y_t)]", "black"}};
  return s;
}

Figure noisy_wheels_figure(const FigureContext& ctx) {
  const WheelsParams p;  // the paper's data: ρ = 1, D1 = 1.2, D2 = 0.8, R = 0.3, c = 0.1
  const double t1 = wheels_t1(), T = wheels_T();
  Figure f;
  f.name = "fig1_noisy_wheels";
  f.title = "Noisy wheels (Section 5.2): noise-free path and mean path E[(x_t, y_t)]";
  f.xlabel = "x";
  f.ylabel = "y";
  f.equal_axes = true;
  f.key = "at graph 0.45, 0.25 center";  // inside the circle, clear of the data
  {
    std::ostringstream os;
    os << "Parameters rho = " << p.rho << ", D1 = " << p.D1 << ", D2 = " << p.D2 << ", R = " << p.R
       << ", c = " << p.c << "; start q0 = (0, 0, rho, 0, pi/2); control lambda(t) of Section 5.2, "
       << "t1 = sqrt(pi/2) = " << num(t1) << ", T = 3pi/2 + t1 = " << num(T);
    f.notes.push_back(os.str());
  }

  // (a) The unperturbed robot: the wheels SDE with D1 = D2 = 0 (an ODE),
  // one path through the ensemble engine (Euler–Heun, second order for an
  // ODE).  wheels_mean is not used here: it refuses D = 0 by design.
  const int det_out = ctx.quick ? 60 : 300, det_steps = det_out * (ctx.quick ? 10 : 20);
  WheelsParams p0 = p;
  p0.D1 = p0.D2 = 0.0;
  VecX x0(5);
  x0 << 0.0, 0.0, p.rho, 0.0, M_PI / 2;
  auto heun = stochastic::make_scheme("euler-heun");
  stochastic::EnsembleOptions od;
  od.paths = 1;
  od.steps = det_steps;
  od.t_end = T;
  od.times = even_times(T, det_out);
  od.times.push_back(t1);
  std::sort(od.times.begin(), od.times.end());
  od.seed = ctx.seed;
  const stochastic::EnsembleResult det = stochastic::run_ensemble(wheels_system(p0), *heun, x0, od);
  Series acc0{"noise-free path, accelerating (t < t1)", {"t", "x", "y"}, {}, "", {}};
  Series brk0{"noise-free path, braking (t >= t1)", {"t", "x", "y"}, {}, "", {}};
  acc0.add({0.0, x0(2), x0(3)});
  // The noise-free path is the circle x = rho sin theta(t), y = -rho cos theta(t).
  auto circle_dev = Extremum::max("noise-free path: distance from the circle");
  for (size_t i = 0; i < det.times.size(); ++i) {
    const double t = det.times[i], x = det.mean(static_cast<int>(i), 2),
                 y = det.mean(static_cast<int>(i), 3);
    const double th = wheels_theta_mean(t);
    circle_dev.add(std::hypot(x - p.rho * std::sin(th), y + p.rho * std::cos(th)));
    if (t <= t1) acc0.add({t, x, y});
    if (t >= t1) brk0.add({t, x, y});
  }
  const std::string det_note = "the wheels SDE with D1 = D2 = 0 (noise off), Euler-Heun, " +
                               std::to_string(static_cast<int>(det.grid.size()) - 1) +
                               " steps; max distance from the exact circle " +
                               num(circle_dev.value());
  acc0.note = brk0.note = det_note;
  acc0.draws = {{{2, 3}, Style::line, "noise-free, accelerating (t < t_1)", "forest-green"}};
  brk0.draws = {{{2, 3}, Style::line, "noise-free, braking (t ≥ t_1)", "magenta"}};
  f.notes.push_back("Noise-free path: " + det_note);

  // (b) The mean from the closed form (claim e:A^u, mechanics::wheels_mean).
  const int nm = ctx.quick ? 40 : 400;
  Series accm{"mean, closed form, accelerating (t < t1)", {"t", "Ex", "Ey"}, {}, "", {}};
  Series brkm{"mean, closed form, braking (t >= t1)", {"t", "Ex", "Ey"}, {}, "", {}};
  for (int k = 0; k <= nm; ++k) {
    const double ta = t1 * k / nm, tb = t1 + (T - t1) * k / nm;
    const WheelsMean a = wheels_mean(p, ta), b = wheels_mean(p, tb);
    accm.add({ta, a.x, a.y});
    brkm.add({tb, b.x, b.y});
  }
  accm.note = brkm.note =
      "mechanics::wheels_mean: rho + int_0^t (rho lambda - i kappa) exp(-a s + i theta(s)) ds, "
      "Gauss-Legendre on panels";
  accm.draws = {{{2, 3}, Style::line, "E[(x_t, y_t)] closed form, accelerating", "blue"}};
  brkm.draws = {{{2, 3}, Style::line, "E[(x_t, y_t)] closed form, braking", "red"}};

  // (c) Monte Carlo of the noisy wheels (as `nhdiff simulate wheels`).
  const int mc_out = ctx.quick ? 10 : 30;
  const std::int64_t paths = ctx.quick ? 300 : 40000;
  const int steps = mc_out * (ctx.quick ? 10 : 34);
  const ParamMap params = {{"rho", p.rho}, {"D1", p.D1}, {"D2", p.D2}, {"R", p.R}, {"c", p.c}};
  const SimulationSpec spec = wheels_simulation(params);
  auto scheme = stochastic::make_scheme(spec.default_scheme);
  stochastic::EnsembleOptions o;
  o.paths = paths;
  o.steps = steps;
  o.t_end = T;
  o.times = even_times(T, mc_out);
  o.seed = ctx.seed;
  o.threads = ctx.threads;
  const stochastic::EnsembleResult r = stochastic::run_ensemble(spec.system, *scheme, spec.x0, o);
  Series mc{"Monte Carlo mean with +-2 standard errors",
            {"t", "Ex", "Ey", "se_x", "se_y", "x_lo", "x_hi", "y_lo", "y_hi"},
            {},
            "",
            {}};
  auto z = Extremum::max("|Monte Carlo - closed form| / se");
  for (int i = 0; i < r.mean.rows(); ++i) {
    const double t = r.times[static_cast<size_t>(i)], ex = r.mean(i, 2), ey = r.mean(i, 3),
                 sx = r.stderr_(i, 2), sy = r.stderr_(i, 3);
    mc.add({t, ex, ey, sx, sy, ex - 2 * sx, ex + 2 * sx, ey - 2 * sy, ey + 2 * sy});
    const WheelsMean m = wheels_mean(p, t);
    z.add(std::abs(ex - m.x) / sx);
    z.add(std::abs(ey - m.y) / sy);
  }
  {
    std::ostringstream os;
    os << "Monte Carlo: " << scheme->name() << " (Stratonovich), " << paths << " paths, "
       << static_cast<int>(r.grid.size()) - 1 << " steps to T, seed " << ctx.seed << ", "
       << r.mean.rows() << " output times; boxes are +-2 standard errors in x and y (statistical "
       << "only, no scheme bias); largest |Monte Carlo - closed form| / se over the times and both "
       << "coordinates: " << num(z.value());
    mc.note = os.str();
    f.notes.push_back(os.str());
  }
  mc.draws = {{{2, 3, 6, 7, 8, 9}, Style::boxes, "Monte Carlo ±2 s.e.", "dark-orange"},
              {{2, 3}, Style::points, "Monte Carlo mean", "black"}};

  // A zoomed view of the mean path (it stays near the start: θ_t spreads at
  // rate (D1 + D2) R²/(4c²) = 4.5, so E e^{iθ} decays within a fraction of t1).
  {
    auto lo_x = Extremum::min("inset x"), hi_x = Extremum::max("inset x", -1e300),
         lo_y = Extremum::min("inset y"), hi_y = Extremum::max("inset y", -1e300);
    for (const Series* s : {&accm, &brkm})
      for (const auto& row : s->rows) {
        lo_x.add(row[1]), hi_x.add(row[1]), lo_y.add(row[2]), hi_y.add(row[2]);
      }
    for (const auto& row : mc.rows) {
      lo_x.add(row[5]), hi_x.add(row[6]), lo_y.add(row[7]), hi_y.add(row[8]);
    }
    const double pad = 0.15 * max_of({hi_x.value() - lo_x.value(), hi_y.value() - lo_y.value()});
    Inset in;
    in.x0 = lo_x.value() - pad;
    in.x1 = hi_x.value() + pad;
    in.y0 = lo_y.value() - pad;
    in.y1 = hi_y.value() + pad;
    in.ox = 0.26;
    in.oy = 0.36;
    in.w = 0.42;
    in.h = 0.44;
    in.title = "zoom on the mean path";
    f.inset = in;
  }
  f.series = {mc, acc0, brk0, accm, brkm};  // boxes first: the lines stay visible
  if (auto planned = wheels_planned_mean_series(ctx)) f.series.push_back(*planned);
  return f;
}

Figure robot_drift_figure(const FigureContext& ctx) {
  const RobotParams p;  // the robot's defaults (`nhdiff systems`)
  VecX q0(5);
  q0 << 0.3, -0.2, 0.0, 0.0, 0.4;  // the start of the claim's Monte Carlo
  const ParamMap start = {
      {"psi1", q0(0)}, {"psi2", q0(1)}, {"x", q0(2)}, {"y", q0(3)}, {"theta", q0(4)}};
  const RobotMeanLaw law = robot_mean_law(p, q0);
  // θ relaxes on the time scale 2/σ_θ²: run for about five of them.
  const double T = 3.0;
  Figure f;
  f.name = "fig3_robot";
  f.title = "Robot (Section 5.1): E[x_t] saturates instead of following the printed linear law";
  f.xlabel = "t";
  f.ylabel = "E[x_t]";
  f.key = "top left";
  {
    std::ostringstream os;
    os << "Robot defaults (m0 = " << p.m0 << ", mw = " << p.mw << ", Jw = " << p.Jw
       << ", J0 = " << p.J0 << ", l = " << p.l << ", R = " << p.R << ", c = " << p.c
       << "), start q0 = (0.3, -0.2, 0, 0, 0.4); 1/2 b^h(q0) = (" << num(law.half_bh(0)) << ", "
       << num(law.half_bh(1)) << ", " << num(law.half_bh(2)) << ", " << num(law.half_bh(3)) << ", "
       << num(law.half_bh(4)) << "), sigma_theta^2 = " << num(law.sigma_theta2)
       << " (mechanics::robot_mean_law, claim sec5:robot-backward-drift)";
    f.notes.push_back(os.str());
  }

  const int nl = ctx.quick ? 30 : 300;
  Series printed{"printed law: lifted integral curve of b/2", {"t", "x"}, {}, "", {}};
  Series derived{"derived law: x damped by E exp(i theta_t)", {"t", "x"}, {}, "", {}};
  for (int k = 0; k <= nl; ++k) {
    const double t = T * k / nl;
    printed.add({t, law.printed(t)(2)});
    derived.add({t, law.derived(t)(2)});
  }
  printed.note = "RobotMeanLaw::printed: x0 + t (1/2 b^h x)(q0) (1/2 b^h theta = 0 here)";
  derived.note =
      "RobotMeanLaw::derived: x0 + Re[w int_0^t exp((i omega/2 - sigma_theta^2/2) s) ds]";
  printed.draws = {{{1, 2}, Style::dashed, "printed: E[q_t] = lifted integral curve of ½b", "red"}};
  derived.draws = {
      {{1, 2}, Style::line, "derived: x_0 + ½ (b^h x)(q_0) ∫_0^t e^{−σ_θ^2 s/2} ds", "blue"}};

  // Monte Carlo of the robot's constrained Brownian motion (prop:Gamma-nh),
  // as `nhdiff simulate robot --start psi1=0.3 --start psi2=-0.2 --start theta=0.4`.
  const int mc_out = ctx.quick ? 12 : 60;
  const std::int64_t paths = ctx.quick ? 200 : 30000;
  const int steps = mc_out * (ctx.quick ? 2 : 3);
  const SimulationSpec spec = robot_simulation(p, robot_coord_names(), start);
  auto scheme = stochastic::make_scheme(spec.default_scheme);
  stochastic::EnsembleOptions o;
  o.paths = paths;
  o.steps = steps;
  o.t_end = T;
  o.times = even_times(T, mc_out);
  o.seed = ctx.seed;
  o.threads = ctx.threads;
  const stochastic::EnsembleResult r = stochastic::run_ensemble(spec.system, *scheme, spec.x0, o);
  Series mc{
      "Monte Carlo E[x_t] with +-2 standard errors", {"t", "Ex", "se", "lo", "hi"}, {}, "", {}};
  mc.add({0.0, q0(2), 0.0, q0(2), q0(2)});
  auto zd = Extremum::max("|Monte Carlo - derived| / se");
  double z_printed_end = 0.0;
  for (int i = 0; i < r.mean.rows(); ++i) {
    const double t = r.times[static_cast<size_t>(i)], ex = r.mean(i, 2), se = r.stderr_(i, 2);
    mc.add({t, ex, se, ex - 2 * se, ex + 2 * se});
    zd.add(std::abs(ex - law.derived(t)(2)) / se);
    z_printed_end = std::abs(ex - law.printed(t)(2)) / se;
  }
  {
    std::ostringstream os;
    os << "Monte Carlo: " << scheme->name() << " (Stratonovich), " << paths << " paths, "
       << static_cast<int>(r.grid.size()) - 1 << " steps to T = " << T << ", seed " << ctx.seed
       << ", " << r.mean.rows() << " output times; band +-2 standard errors (statistical only, "
       << "no scheme bias); largest |Monte Carlo - derived| / se: " << num(zd.value())
       << "; |Monte Carlo - printed| / se at T: " << num(z_printed_end);
    mc.note = os.str();
    f.notes.push_back(os.str());
  }
  mc.draws = {{{1, 4, 5}, Style::band, "Monte Carlo ±2 s.e.", "dark-orange"},
              {{1, 2}, Style::points, "Monte Carlo E[x_t]", "black"}};
  f.series = {mc, printed, derived};
  return f;
}

}  // namespace nhdiff::verify::figures
