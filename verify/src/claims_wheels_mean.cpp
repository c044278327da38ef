// Check of `e:A^u` (Section 5.2, trajectory planning for noisy wheels): the
// mean position (E[x_t], E[y_t]) of the robot steered around the circle of
// radius ρ with Stratonovich noise on the wheels.
//
// Derivation (verify/symbolic/wheels_mean.py, results committed in
// verify/symbolic/out/wheels_mean.json; the library function is
// mechanics::wheels_mean):
//   * the θ-rows of the noise fields √D_k ξ_k are the constants ∓√D_k R/(2c)
//     and the θ-row of the drift is λ(t), so θ_t is Gaussian with mean θ(t)
//     (the paper's θ(t)) and variance 2a t, a = (D1 + D2) R²/(8c²);
//   * the Stratonovich→Itô correction ½ Σ_k D_k (Dξ_k) ξ_k adds κ sin θ to
//     the x-row and −κ cos θ to the y-row, κ = (D2 − D1) R²/(8c) (the
//     paper's κ), to the drift ρλ cos θ, ρλ sin θ;
//   * E e^{iθ_s} = e^{iθ(s) − a s}, the martingale parts have bounded
//     integrands, hence with z = x + iy
//       E z_t = ρ + ∫_0^t (ρλ(s) − iκ) e^{−a s + iθ(s)} ds.
// The check has three parts:
//  (0) the shipped model (`nhdiff simulate wheels`) has exactly this Itô
//      correction and θ-rows (type-erased System, AD), at sampled points;
//  (i) the printed formulas (both lines of the display after e:A^u) against
//      the derived mean at several times (identity residuals);
// (ii) Monte Carlo of the shipped model through run_ensemble (Euler–Heun,
//      the scheme `simulate wheels` uses) at several times: means with
//      standard errors, a bias budget measured by step halving, a k-σ rule
//      against the derived mean, and the power against every printed
//      variant (by how many standard errors the ensemble rejects it).
#include <algorithm>
#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <complex>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "nhdiff/mechanics/systems/wheels.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/tolerance.hpp"
#include "symbolic_anchors.hpp"

namespace nhdiff::verify {
namespace {

using namespace nhdiff::mechanics;
using namespace nhdiff::stochastic;

struct XY {
  double x = 0.0, y = 0.0;
};

// ∫_0^t f over the pieces of λ with composite 20-point Gauss–Legendre on
// panels of width ≤ 0.1 (the printed integrands are smooth on each piece and
// vary on scales ≥ 0.38; the rule is exact to degree 39): error ≪ 1e-14.
// Written here, not shared with mechanics::wheels_mean, so that the printed
// formulas are evaluated by code independent of the derived one.
double integrate(const std::function<double(double)>& f, double t) {
  auto piece = [&](double lo, double hi) {
    double s = 0.0;
    if (!(hi > lo)) return s;
    const int panels = static_cast<int>(std::ceil((hi - lo) / 0.1));
    const int n = panels > 1 ? panels : 1;
    const double h = (hi - lo) / n;
    for (int i = 0; i < n; ++i)
      s += boost::math::quadrature::gauss<double, 20>::integrate(f, lo + i * h, lo + (i + 1) * h);
    return s;
  };
  const double t1 = wheels_t1(), T = wheels_T();
  // Pieces [0, t1], [t1, T], [T, ∞) cut at t (the times here are finite).
  const double a = t < t1 ? t : t1, b = t < T ? t : T;
  return piece(0.0, a) + piece(t1, b) + piece(T, t);
}

// The printed display after e:A^u, first line: κ∫E cos θ_s + ρ∫λ E sin θ_s,
// −κ∫E sin θ_s + ρ∫λ E cos θ_s, with the exact Gaussian moments
// E cos θ_s = e^{−a s} cos θ(s), E sin θ_s = e^{−a s} sin θ(s).
XY printed_line1(const WheelsParams& p, double t) {
  const double a = 0.5 * wheels_theta_variance(p, 1.0), k = wheels_kappa(p);
  auto Ec = [&](double s) { return std::exp(-a * s) * std::cos(wheels_theta_mean(s)); };
  auto Es = [&](double s) { return std::exp(-a * s) * std::sin(wheels_theta_mean(s)); };
  return {integrate([&](double s) { return k * Ec(s) + p.rho * wheels_lambda(s) * Es(s); }, t),
          integrate([&](double s) { return -k * Es(s) + p.rho * wheels_lambda(s) * Ec(s); }, t)};
}

// Second line, literally: E cos θ_s replaced by e^{κt} cos θ(s) (t the outer
// time, so the factor leaves the integral).
XY printed_line2(const WheelsParams& p, double t) {
  const double k = wheels_kappa(p), e = std::exp(k * t);
  auto c = [](double s) { return std::cos(wheels_theta_mean(s)); };
  auto sn = [](double s) { return std::sin(wheels_theta_mean(s)); };
  return {e * integrate([&](double s) { return k * c(s) + p.rho * wheels_lambda(s) * sn(s); }, t),
          e * integrate([&](double s) { return -k * sn(s) + p.rho * wheels_lambda(s) * c(s); }, t)};
}

// Attribution: the print with only ONE of its three defects left.
// (a) cos/sin exchange only: line 1 + x0.
XY variant_swap_only(const WheelsParams& p, double t) {
  XY v = printed_line1(p, t);
  v.x += p.rho;
  return v;
}
// (b) missing x0 only: the derived mean − (ρ, 0).
XY variant_x0_only(const WheelsParams& p, double t) {
  WheelsMean m = wheels_mean(p, t);
  return {m.x - p.rho, m.y};
}
// (c) the factor e^{κt} in place of e^{−a s} only (cos/sin and x0 right).
XY variant_factor_only(const WheelsParams& p, double t) {
  const double k = wheels_kappa(p), e = std::exp(k * t);
  auto c = [](double s) { return std::cos(wheels_theta_mean(s)); };
  auto sn = [](double s) { return std::sin(wheels_theta_mean(s)); };
  return {p.rho + e * integrate(
                          [&](double s) { return p.rho * wheels_lambda(s) * c(s) + k * sn(s); }, t),
          e * integrate([&](double s) { return p.rho * wheels_lambda(s) * sn(s) - k * c(s); }, t)};
}

std::string fmt_xy(double x, double y) {
  std::ostringstream os;
  os.precision(4);
  os << std::fixed << "(" << x << ", " << y << ")";
  return os.str();
}

Result check_wheels_mean(const Context& ctx) {
  // The paper's data (Section 5.2); they are also the registry defaults of
  // `nhdiff simulate wheels`.
  const ParamMap params{{"rho", 1.0}, {"D1", 1.2}, {"D2", 0.8}, {"R", 0.3}, {"c", 0.1}};
  WheelsParams p;
  p.rho = 1.0, p.D1 = 1.2, p.D2 = 0.8, p.R = 0.3, p.c = 0.1;
  const double t1 = wheels_t1(), T = wheels_T();
  const double kappa = wheels_kappa(p), a = 0.5 * wheels_theta_variance(p, 1.0);
  std::ostringstream os;
  os.precision(4);
  Checks ch;
  // Composite 20-point Gauss–Legendre on ≤ 60 panels (t ≤ 6, width ≤ 0.1)
  // of smooth integrands is exact to rounding: ~1.2e3 terms of O(1).
  const tol::Tol tol_quad = tol::rounding(1200, 1.0);

  // (0) the shipped model's Itô correction and θ-rows, by AD (System::correction).
  SimulationSpec spec = wheels_simulation(params);
  const System& sys = spec.system;
  auto res0 = Extremum::max("structural residual (Ito correction, theta row, noise)");
  {
    std::mt19937_64 rng = ctx.rng();
    std::uniform_real_distribution<double> U(-4.0, 4.0), Ut(0.0, 6.0);
    VecX x(5), corr(5), drift(5);
    MatX B(5, 2);
    for (int n = 0; n < 50; ++n) {
      for (int i = 0; i < 5; ++i) x(i) = U(rng);
      const double t = Ut(rng), th = x(4);
      sys.correction(t, x, corr);
      sys.drift(t, x, drift);
      sys.noise(t, x, B);
      VecX want = VecX::Zero(5);
      want(2) = kappa * std::sin(th);
      want(3) = -kappa * std::cos(th);
      for (int i = 0; i < 5; ++i) res0.add(std::abs(corr(i) - want(i)));
      res0.add(std::abs(drift(4) - wheels_lambda(t)));
      res0.add(std::abs(B(4, 0) + std::sqrt(p.D1) * p.R / (2 * p.c)));
      res0.add(std::abs(B(4, 1) - std::sqrt(p.D2) * p.R / (2 * p.c)));
    }
  }
  // AD of trigonometric entries: ~20 operations per entry on numbers up to
  // 5 (λ ≤ 2.6, √D_k R/(2c) ≤ 1.7, κ = 0.045).
  const tol::Tol tol0 = tol::rounding(20, 5.0);
  ch.evidence("shipped model: Itô correction, θ-row drift and noise = derived closed form",
              Method::closed_form, res0, tol0,
              "System::correction/drift/noise of `nhdiff simulate wheels` at 50 random (t, q) "
              "against (0, 0, κ sin θ, "
              "−κ cos θ, 0), λ(t), ∓√D_k R/(2c) (the anchor's ito_drift)");
  // The library's derived mean against the committed SymPy derivation
  // (erf closed form at 30 digits, verify/symbolic/wheels_mean.py).
  {
    const auto j = nlohmann::json::parse(symbolic_anchor_json("wheels_mean"));
    auto res_sym = Extremum::max("|wheels_mean - anchor|");
    int rows = 0;
    for (const char* set : {"paper_data", "other_data"}) {
      const auto& d = j.at("numbers").at(set);
      WheelsParams q;
      q.rho = d.at("params").at("rho").get<double>();
      q.D1 = d.at("params").at("D1").get<double>();
      q.D2 = d.at("params").at("D2").get<double>();
      q.R = d.at("params").at("R").get<double>();
      q.c = d.at("params").at("c").get<double>();
      for (const auto& row : d.at("rows")) {
        const WheelsMean m = wheels_mean(q, row.at("t").get<double>());
        res_sym.add(std::abs(m.x - row.at("derived").at(0).get<double>()));
        res_sym.add(std::abs(m.y - row.at("derived").at(1).get<double>()));
        ++rows;
      }
    }
    ch.evidence(
        "derived mean (mechanics::wheels_mean) = SymPy anchor", Method::symbolic, res_sym, tol_quad,
        std::to_string(rows) +
            " (t, parameter set) rows of out/wheels_mean.json, the paper's data and another set");
  }

  // (i) the printed display against the derived mean.
  const std::vector<double> times = {0.5, 1.0, t1, 2.0, 3.0, T};
  auto gap1 = Extremum::max("|derived - printed line 1|"),
       gap2 = Extremum::max("|derived - printed line 2|");
  for (double t : times) {
    WheelsMean m = wheels_mean(p, t);
    XY l1 = printed_line1(p, t), l2 = printed_line2(p, t);
    gap1.add(std::abs(m.x - l1.x));
    gap1.add(std::abs(m.y - l1.y));
    gap2.add(std::abs(m.x - l2.x));
    gap2.add(std::abs(m.y - l2.y));
  }
  // Consistency of the two evaluations: with D1 = D2 = 0 there is no noise
  // and both must give the noise-free circle (ρ sin θ(t), −ρ cos θ(t)) up to
  // the cos/sin exchange and x0: derived x = ρ sin θ, printed-1 x = −ρ cos θ.
  {
    WheelsParams q0 = p;
    q0.D1 = q0.D2 = 1e-300;  // positive (validated) and numerically zero
    auto r = Extremum::max("noise-free limit residual");
    for (double t : times) {
      WheelsMean m = wheels_mean(q0, t);
      XY l1 = printed_line1(q0, t);
      const double th = wheels_theta_mean(t);
      r.add(std::abs(m.x - p.rho * std::sin(th)));
      r.add(std::abs(m.y + p.rho * std::cos(th)));
      r.add(std::abs(l1.x + p.rho * std::cos(th)));
      r.add(std::abs(l1.y - p.rho * (std::sin(th) - 1)));
    }
    ch.evidence("noise-free limit: derived and printed-line-1 quadratures give the circle",
                Method::quadrature, r, tol_quad, "D1 = D2 = 1e-300 at t in {0.5, 1, t1, 2, 3, T}");
    os << "kappa = " << kappa << " (= the paper's kappa), a = " << a << ". ";
  }
  WheelsMean mT = wheels_mean(p, T);
  XY l1T = printed_line1(p, T), l2T = printed_line2(p, T);

  // (ii) Monte Carlo of the shipped model through the ensemble engine.
  // quick: ≈ 2e6 path-steps (≈ 3 s on two cores); full: ≈ 1.8e7 (≈ 25 s).
  const std::int64_t paths = ctx.quick ? 12000 : 60000;
  const int steps_coarse = ctx.quick ? 60 : 100;
  EnsembleOptions o;
  o.paths = paths;
  o.t_end = T;
  o.times = times;
  o.threads = 0;
  // The model `nhdiff simulate wheels` runs (choose_engine: its compiled
  // batch kernels for Euler–Heun), at 2·steps_coarse steps and, on the same
  // Brownian paths, at steps_coarse (the spec's batch_pair hook, a coarsen-2
  // member of run_batch_coupled): y = (x, y, θ of the fine member, coarse −
  // fine of the three).  Formerly the coarse run used an independent stream,
  // and the bias budget carried 2√(se_c² + se_f²).
  const std::string scheme = spec.default_scheme;
  const std::string engine = choose_engine(spec, scheme, 0);
  if (engine != "batch" || !spec.batch_pair)
    throw std::logic_error("e:A^u: `simulate wheels` no longer runs on the batch kernels");
  o.steps = 2 * steps_coarse;
  o.seed = ctx.seed;
  const stochastic::CoupledObserve pair_obs = [](double, const std::vector<VecX>& x,
                                                 const std::vector<VecX>&, VecX& y) {
    y.resize(6);
    y << x[0](2), x[0](3), x[0](4), x[1](2) - x[0](2), x[1](3) - x[0](3), x[1](4) - x[0](4);
  };
  EnsembleResult fine = spec.batch_pair(o, scheme, 2, pair_obs, 6);
  os << "Monte Carlo on the batch kernels of `simulate wheels`. ";

  const double k = tol::kSigma;  // 18 comparisons: P(any |z| > 4) ≈ 18 · 6.3e-5 ≈ 1e-3
  double worst_ratio = 0.0, w_est = 0.0, w_exp = 0.0, w_se = 0.0, w_bias = 0.0;
  double max_bias = 0.0, max_se = 0.0, max_bias_th = 0.0, max_se_th = 0.0;
  struct Alt {
    const char* name;
    std::function<XY(double)> f;
    Extremum max_z = Extremum::max("power: |MC - alternative| / se");
    Extremum max_gap_over_band = Extremum::max("power: |MC - alternative| / band");
    Extremum z_at_T = Extremum::max("power at T: |MC - alternative| / se");
  };
  std::vector<Alt> alts = {
      {"printed line 1", [&](double t) { return printed_line1(p, t); }},
      {"printed line 2", [&](double t) { return printed_line2(p, t); }},
      {"cos/sin exchange only", [&](double t) { return variant_swap_only(p, t); }},
      {"missing x0 only", [&](double t) { return variant_x0_only(p, t); }},
      {"factor e^{kappa t} only", [&](double t) { return variant_factor_only(p, t); }},
  };
  auto theta_minus_z =
      Extremum::max("|MC theta - printed Dynkin sign| / se");  // the printed Dynkin sign: E theta_t
                                                               // = pi/2 - int lambda
  bool alive = true;
  auto all_ratios = Extremum::max("|MC - derived| / band");
  std::ostringstream tab;
  tab.precision(4);
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    if (fine.survivors[i] != paths) alive = false;
    WheelsMean m = wheels_mean(p, t);
    const double want[3] = {m.x, m.y, wheels_theta_mean(t)};
    auto band_xy = Extremum::max("band for x, y"), se_xy = Extremum::max("stderr of x, y");
    for (int c = 0; c < 3; ++c) {
      const double est = fine.mean(i, c), se = fine.stderr_(i, c);
      const double diff = fine.mean(i, 3 + c);
      const double se_diff = fine.stderr_(i, 3 + c);
      // Bias budget of the fine run: Euler–Heun's weak error is O(h), so the
      // fine bias ≈ coarse − fine; its measured size plus two of its standard
      // errors (of the pathwise difference on common paths) bounds it.
      const double bias = std::abs(diff) + 2.0 * se_diff;
      const double band = k * se + bias;
      const double ratio = std::abs(est - want[c]) / band;
      all_ratios.add(ratio);
      if (!(ratio <= worst_ratio)) {  // NaN is taken as the worst
        worst_ratio = ratio, w_est = est, w_exp = want[c], w_se = se, w_bias = bias;
      }
      double& mb = c < 2 ? max_bias : max_bias_th;
      double& ms = c < 2 ? max_se : max_se_th;
      if (!(bias <= mb)) mb = bias;
      if (!(se <= ms)) ms = se;
      if (c < 2) {
        band_xy.add(band);
        se_xy.add(se);
      }
      if (c == 2) {
        const double minus = M_PI / 2 - (wheels_theta_mean(t) - M_PI / 2);
        theta_minus_z.add(std::abs(est - minus) / se);
      }
    }
    for (auto& alt : alts) {
      XY v = alt.f(t);
      const double g[2] = {std::abs(fine.mean(i, 0) - v.x), std::abs(fine.mean(i, 1) - v.y)};
      for (int c = 0; c < 2; ++c) {
        alt.max_z.add(g[c] / fine.stderr_(i, c));
        alt.max_gap_over_band.add(g[c] / band_xy);
        if (i + 1 == times.size()) alt.z_at_T.add(g[c] / fine.stderr_(i, c));
      }
    }
    tab << " t=" << t << ": MC " << fmt_xy(fine.mean(i, 0), fine.mean(i, 1)) << " +- " << se_xy
        << " (coarse − fine " << fmt_xy(fine.mean(i, 3), fine.mean(i, 4)) << "), derived "
        << fmt_xy(m.x, m.y) << ";";
  }
  std::ostringstream ev;
  ev << "worst of 18 comparisons (x, y, theta at 6 times) by |MC - derived| / band, band = " << k
     << " se + bias; bias budget |coarse - fine| + 2 se(diff) (Euler-Heun weak order 1, "
        "the pathwise difference on common Brownian paths), max over "
        "times "
     << max_bias << " for x, y and " << max_bias_th << " for theta (max se " << max_se
     << " for x, y, " << max_se_th << " for theta); worst ratio " << worst_ratio << ";"
     << tab.str();
  ch.evidence_stat("Monte Carlo of `simulate wheels` = derived mean", Method::monte_carlo, w_est,
                   w_exp, w_se, k, w_bias, ev.str());
  ch.guard("every comparison finite", std::isfinite(all_ratios.value()),
           "a NaN ratio would hide behind a finite worst");
  ch.guard("every path reached every time", alive, std::to_string(paths) + " paths in each run");
  // The printed means against the derived one (both by the same quadrature):
  // accepted within the quadrature tolerance, rejected beyond 3 of it.
  ch.printed("printed line 1 of E[x_t], E[y_t] (E cos, E sin exact) = derived mean", gap1,
             tol_quad.value, 3 * tol_quad.value,
             "max |derived - printed line 1| over t in {0.5, 1, t1, 2, 3, T}; at T derived " +
                 fmt_xy(mT.x, mT.y) + ", printed " + fmt_xy(l1T.x, l1T.y));
  ch.printed(
      "printed line 2 of E[x_t], E[y_t] (e^{kappa t} cos theta(s)) = derived mean", gap2,
      tol_quad.value, 3 * tol_quad.value,
      "max |derived - printed line 2| over the same times; at T printed " + fmt_xy(l2T.x, l2T.y));
  for (const auto& alt : alts) {
    std::ostringstream t;
    t.precision(3);
    t << "max over times and x, y of |MC - alternative| / band (" << alt.max_z
      << " standard errors; at T " << alt.z_at_T << " se); required > 3 bands";
    ch.power(std::string(alt.name) + " rejected by the Monte Carlo", alt.max_gap_over_band, 3.0,
             t.str());
  }
  ch.printed("printed Dynkin sign (E theta_t = pi/2 - int lambda)", theta_minus_z, k, 50.0,
             "max over times of |MC theta - printed| / se: accepted within k se, rejected beyond "
             "50 se");
  os << "(i) derived E(x_T, y_T) = " << fmt_xy(mT.x, mT.y)
     << "; printed line 1 (exact E cos, E sin) " << fmt_xy(l1T.x, l1T.y)
     << ", printed line 2 (e^{kappa t} cos theta(s)) " << fmt_xy(l2T.x, l2T.y)
     << ". (ii) Monte Carlo of `nhdiff simulate wheels` (its batch kernels on run_batch_coupled, "
     << spec.default_scheme << ", lambda at the stage times, grid through t1 and T): " << paths
     << " paths at " << 2 * steps_coarse << " steps (fine, seed " << ctx.seed << ") and " << paths
     << " at " << steps_coarse
     << " steps (a coarsen-2 member on the same Brownian paths); observables x, y, theta at 6 "
        "times; "
     << ctx.seed_line();
  return ch.result(os.str());
}

}  // namespace

void register_wheels_mean_claims(Registry& r) {
  r.add_check(
      "e:A^u", Kind::statistical, check_wheels_mean, __FILE__,
      Erratum{
          "Section 5.2, e:A^u and the display after it: E f(Gamma^u_t) = f(Gamma_0) - E int_0^t "
          "(A^Q + "
          "hl(u)) f ds; E[x_t] = kappa int E cos theta_s + rho int lambda E sin theta_s = kappa "
          "int e^{kappa t} "
          "cos theta(s) + rho int lambda e^{kappa t} sin theta(s); E[y_t] = -kappa int E sin "
          "theta_s + rho int "
          "lambda E cos theta_s = -kappa int e^{kappa t} sin theta(s) + rho int lambda e^{kappa t} "
          "cos theta(s)",
          "Dynkin's formula has a plus sign, E f(Gamma^u_t) = f(Gamma_0) + E int_0^t (A^Q + hl(u)) "
          "f ds, "
          "and kappa = (D2 - D1) R^2/(8c) is right, but E[x_t] = rho + int_0^t (rho lambda(s) E "
          "cos theta_s + "
          "kappa E sin theta_s) ds and E[y_t] = int_0^t (rho lambda(s) E sin theta_s - kappa E cos "
          "theta_s) ds: "
          "the print exchanges cos and sin in all four integrands and drops x_0 = rho. theta_t is "
          "Gaussian "
          "with mean theta(t) (as printed) and variance (D1 + D2) R^2 t/(4c^2), so E cos theta_s = "
          "e^{-(D1+D2) R^2 s/(8c^2)} cos theta(s) and E sin theta_s = e^{-(D1+D2) R^2 s/(8c^2)} "
          "sin theta(s), "
          "not e^{kappa t} cos theta(s), e^{kappa t} sin theta(s). Equivalently E[x_t] + i E[y_t] "
          "= rho + "
          "int_0^t (rho lambda(s) - i kappa) e^{-(D1+D2) R^2 s/(8c^2) + i theta(s)} ds (an erf "
          "closed form "
          "exists).",
          "SymPy derivation from the SDE (verify/symbolic/wheels_mean.py, committed results "
          "verify/symbolic/out/wheels_mean.json: Ito drift, Gaussian theta, erf closed form equal "
          "to mpmath "
          "quadrature to 1e-30, the print equal to the derivation with cos and sin exchanged and "
          "x_0 dropped); "
          "the shipped model's Ito correction by AD; Monte Carlo of `nhdiff simulate wheels` "
          "through the "
          "ensemble engine at six times with a step-halving bias budget, which matches the derived "
          "mean and "
          "rejects each printed line, and each of the three defects alone, by many standard errors "
          "(the run's numbers: claim detail and the printed sub-checks)"});
}

}  // namespace nhdiff::verify
