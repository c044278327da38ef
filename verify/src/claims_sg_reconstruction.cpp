// Claims e:re (reconstruction Γ_t = g_t · x^h_t path by path) and
// prop:mean-re (the mean of g conditional on the horizontal path solves
// c' = c (b + ½ Σ a_α²) in GL(N)) on Q = R² × SO(3) with a non-flat
// connection (stochastic/reconstruction.hpp gives the model and derivation).
#include <cmath>
#include <vector>

#include "nhdiff/stochastic/brownian.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/reconstruction.hpp"
#include "sg_common.hpp"

namespace nhdiff::verify::sg {

namespace {

using stochastic::Mat3;
using stochastic::ReconIncrements;
using stochastic::ReconstructionModel;
using stochastic::Vec2;
using Coef = std::array<Mat3, ReconstructionModel::k + 1>;

/// Increments of the finest grid (n steps of [0, t]) for one path: the
/// engine's Brownian increments (stochastic::BrownianPath, Philox streams of
/// (seed, path, step)), four components (W¹, W², B¹, B²).
std::vector<ReconIncrements> fine_increments(std::uint64_t seed, std::uint64_t path, int n,
                                             double t) {
  const stochastic::Philox rng(seed);
  const stochastic::BrownianPath bp(rng, path, 4, 0.0, t, n);
  const MatX& dW = bp.dW(0);
  std::vector<ReconIncrements> inc(n);
  for (int s = 0; s < n; ++s) {
    inc[s].h = bp.h(0);
    inc[s].dW = {dW(0, s), dW(1, s)};
    inc[s].dB = {dW(2, s), dW(3, s)};
  }
  return inc;
}

/// Sum consecutive blocks of `factor` increments (the same Brownian path on a
/// coarser grid).
std::vector<ReconIncrements> coarsen(const std::vector<ReconIncrements>& f, int factor) {
  std::vector<ReconIncrements> c(f.size() / factor);
  for (size_t i = 0; i < c.size(); ++i) {
    ReconIncrements s{0.0, {0, 0}, {0, 0}};
    for (int j = 0; j < factor; ++j) {
      const auto& d = f[i * factor + j];
      s.h += d.h;
      for (int a = 0; a < 2; ++a) {
        s.dW[a] += d.dW[a];
        s.dB[a] += d.dB[a];
      }
    }
    c[i] = s;
  }
  return c;
}

struct Integrated {
  Mat3 R, gK, Kg;
};

Integrated integrate(const ReconstructionModel& mod, const std::vector<ReconIncrements>& inc) {
  Vec2 x0(0.2, -0.1);
  Vec2 xf = x0, xh = x0;
  Mat3 R = Mat3::Identity(), K = Mat3::Identity(), g = Mat3::Identity();
  for (const auto& d : inc) {
    stochastic::recon_full_step(mod, xf, R, d);
    Coef c0 = stochastic::recon_coefficients(mod, xh, K);
    stochastic::recon_horizontal_step(mod, xh, K, d);
    Coef c1 = stochastic::recon_coefficients(mod, xh, K);
    stochastic::recon_vertical_step(g, c0, c1, d.h, d.dB);
  }
  return {R, g * K, K * g};
}

Result check_re(const Context& ctx) {
  ReconstructionModel mod;
  const int paths = ctx.quick ? 100 : 1000;
  const double t = 1.0;
  const int levels[] = {16, 32, 64, 128, 256};
  const int n_ref = 2048;
  const int L = 5;
  // Per level: sums over the paths of |R − gK|², |R − R_ref|², |R − Kg|².
  std::vector<Moments> d2, e2, w2;
  for (int l = 0; l < L; ++l) {
    const std::string at = " at h = 1/" + std::to_string(levels[l]);
    d2.emplace_back("|R - gK|^2" + at);
    e2.emplace_back("|R - R_ref|^2" + at);
    w2.emplace_back("|R - Kg|^2" + at);
  }
  // Per path: the intercept of |R − gK|²(h) at h → 0 by Richardson on the
  // two finest levels, x = (4 s(h/2) − s(h))/3 with h = 1/128 (s = |R − gK|²
  // is O(h²) on each path: the difference is first order, sub-check (2)),
  // the same on the next pair, y, and the wrong order's intercept.
  Moments icpt("Richardson intercept of |R - gK|^2, h = 1/128, 1/256"),
      icpt_diff("(next pair's intercept) - (finest pair's)"),
      icpt_wrong("Richardson intercept of |R - Kg|^2, h = 1/128, 1/256");
  for (int p = 0; p < paths; ++p) {
    auto fine = fine_increments(ctx.seed, static_cast<std::uint64_t>(p), n_ref, t);
    const Mat3 Rref = integrate(mod, fine).R;
    double sd[L], sw[L];
    for (int l = 0; l < L; ++l) {
      auto inc = coarsen(fine, n_ref / levels[l]);
      Integrated r = integrate(mod, inc);
      sd[l] = (r.R - r.gK).squaredNorm();
      sw[l] = (r.R - r.Kg).squaredNorm();
      d2[l].add(sd[l]);
      e2[l].add((r.R - Rref).squaredNorm());
      w2[l].add(sw[l]);
    }
    const double x = (4 * sd[L - 1] - sd[L - 2]) / 3, y = (4 * sd[L - 2] - sd[L - 3]) / 3;
    icpt.add(x);
    icpt_diff.add(y - x);
    icpt_wrong.add((4 * sw[L - 1] - sw[L - 2]) / 3);
  }
  std::vector<double> d(L), e(L), w(L);
  for (int l = 0; l < L; ++l) {
    d[l] = std::sqrt(d2[l].s1 / paths);
    e[l] = std::sqrt(e2[l].s1 / paths);
    w[l] = std::sqrt(w2[l].s1 / paths);
  }
  // least-squares slope of log d against log h
  auto slope = [&](const std::vector<double>& y) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int l = 0; l < L; ++l) {
      const double X = std::log(t / levels[l]), Y = std::log(y[l]);
      sx += X;
      sy += Y;
      sxx += X * X;
      sxy += X * Y;
    }
    return (L * sxy - sx * sy) / (L * sxx - sx * sx);
  };
  const double sd = slope(d), se_ = slope(e), sw = slope(w);
  std::string table;
  for (int l = 0; l < L; ++l)
    table += " h=1/" + std::to_string(levels[l]) + ": RMS|R−gK| " + fmt_num(d[l], 3) +
             ", RMS|R−R_ref| " + fmt_num(e[l], 3) + ", RMS|R−Kg| " + fmt_num(w[l], 3) + ";";
  Checks c;
  std::string head =
      std::to_string(paths) + " paths, t = 1, seed " + std::to_string(ctx.seed) +
      ", the same Brownian path (W, B) summed onto grids h = 1/16..1/256, reference h = 1/2048."
      " Both integrations are Heun/Lie–exp schemes of strong order ½ (non-commutative noise)." +
      table;
  // (1) at the finest level the two integrations agree to what their
  // discretisation predicts.  Each integration alone has strong order ½
  // (RMS|R − R_ref| ∝ h^½: the Lévy areas of the non-commuting fields are not
  // sampled), but both are driven by the same increments and the same
  // Heun/Lie–exp treatment of the noise, so the Lévy-area error, which is
  // what makes each one only order ½, is the same in both to leading order; what
  // remains is a first-order difference d(h) = C h + O(h^{3/2}) (measured slope
  // ≈ 1, sub-check (2)).  C is measured on the four coarser levels only
  // (C_max = max_l d_l/h_l, l < L; the level tested does not enter), so the
  // prediction at h_L is C_max h_L.  Tolerance 2 C_max h_L: the factor 2
  // covers the next-order correction, a relative O(h^½) change of d/h that is
  // seen as the ≈ 10 % spread of d_l/h_l over the coarse levels (0.31..0.34
  // in quick mode, seed 20260101), with a margin of ×2 over it; the sampling
  // variation of the RMS over the paths needs no extra room, because the
  // levels are coupled (the same paths at every level) and it enters C_max
  // and d_L alike.  (Before: 2·RMS|R − R_ref|, the strong error of one integration,
  // ≈ 80× the residual.)
  auto cmax = Extremum::max("d_l/h_l on the coarse levels");
  for (int l = 0; l + 1 < L; ++l) cmax.add(d[l] * levels[l] / t);
  const double h_L = t / levels[L - 1];
  const double predicted = double(cmax) * h_L;
  // The discretisation prediction C_max h (order 1) with the safety factor 2
  // argued above.
  const tol::Tol t_re = tol::discretisation(cmax, h_L, 1.0, 2.0);
  c.evidence("agreement at h = 1/256", Method::other_formula, d[L - 1], t_re,
             "RMS|R − g·K|: the full system on Q against the reconstruction g·x^h (horizontal "
             "path, then the "
             "vertical equation), on the same increments; C_max = max d_l/h_l = " +
                 fmt_num(double(cmax), 3) + " on h = 1/16..1/128 (first-order prediction " +
                 fmt_num(predicted, 3) + "; the strong error of one integration is " +
                 fmt_num(e[L - 1], 3) + ")");
  // (2) the difference converges at first order, the premise of (1): fitted
  // order ≥ 0.85 (1 with the pre-asymptotic allowance 0.15 of the orders study).
  constexpr double kMinOrder = 0.85;
  c.guard("order of R − gK", sd >= kMinOrder,
          "fitted slope " + fmt_num(sd) + " (strong error slope of R: " + fmt_num(se_) +
              "); must be ≥ 0.85 (first order): the premise of the tolerance C_max h");
  // (3) power: the wrong order K·g does not converge.
  c.power("wrong order x^h·g rejected", w[L - 1], 10.0 * t_re.value,
          "RMS|R − K·g| at h = 1/256 (slope " + fmt_num(sw) +
              ") stays O(1); threshold 10 x the agreement "
              "tolerance");
  // (4) The statement itself: the two integrations agree in the limit h → 0.
  // With s(h) = E|R − gK|² = a h² + b h^{5/2} + O(h³) (d = C h + D h^{3/2},
  // squared), Richardson x = (4 s(h/2) − s(h))/3 leaves b' h^{5/2}, so the
  // next pair's y has 2^{5/2} times x's remainder and x's remainder is
  // (y − x)/(2^{5/2} − 1): the bias budget, with 2 of its paired standard
  // errors.  A non-zero limit (a wrong reconstruction) keeps x ≈ y ≈ the
  // limit: small budget, large |x|.
  double xm = 0, xse = 0, dm = 0, dse = 0, wm = 0, wse = 0;
  icpt.mean_se(paths, xm, xse);
  icpt_diff.mean_se(paths, dm, dse);
  icpt_wrong.mean_se(paths, wm, wse);
  const double rich = std::pow(2.0, 2.5) - 1;
  const double bias = (std::abs(dm) + 2 * dse) / rich;
  const double k = tol::kSigma;
  c.evidence_stat("limit h -> 0 of E|R - gK|^2 = 0", Method::monte_carlo, xm, 0.0, xse, k, bias,
                  "Richardson intercept from h = 1/128 and 1/256 on the same paths; remainder "
                  "(y - x)/(2^2.5 - 1) with y - x = " +
                      fmt_num(dm, 3) + " +- " + fmt_num(dse, 3) + " from the pair 1/64, 1/128");
  c.power("wrong order x^h·g: its limit is not 0", std::abs(wm), 3 * (k * xse + bias),
          "Richardson intercept of E|R - Kg|^2 = " + fmt_num(wm, 3) + " +- " + fmt_num(wse, 3) +
              "; required > 3 acceptance bands of the intercept test");
  c.printed_as("limit h -> 0 of E|R - gK|^2 = 0");
  return c.result(
      head +
      " e:g^w is read as δg = T_eR_g(A v_0 δt + Σ A v_α δB^α); the printed display omits "
      "the differentials δt, δB^α and writes x^w_t for w_t (typographical).");
}

/// Coefficients of the frozen horizontal path at the grid points: one path
/// of recon_horizontal_system under rkmk (= recon_horizontal_step), kept by
/// the engine at every grid point (record_paths).
std::vector<Coef> frozen_path(const ReconstructionModel& mod, std::uint64_t seed, int n, double t) {
  const Vec2 x0(0.2, -0.1);
  const Mat3 K0 = Mat3::Identity();
  const stochastic::System sys = stochastic::recon_horizontal_system(mod);
  stochastic::EnsembleOptions o;
  o.paths = 1;
  o.steps = n;
  o.t_end = t;
  o.seed = seed;
  o.record_paths = 1;
  for (int s = 1; s <= n; ++s) o.times.push_back(t * s / n);
  o.observe_dim = 9 * (ReconstructionModel::k + 1);
  o.observe = [&mod](double, const VecX& state, VecX& y) {
    Vec2 x;
    Mat3 K;
    stochastic::recon_horizontal_point(state, x, K);
    const Coef c = stochastic::recon_coefficients(mod, x, K);
    y.resize(9 * static_cast<int>(c.size()));
    for (std::size_t a = 0; a < c.size(); ++a)
      y.segment(9 * static_cast<int>(a), 9) = Eigen::Map<const VecX>(c[a].data(), 9);
  };
  const auto r = stochastic::run_ensemble(sys, *stochastic::make_scheme("rkmk"),
                                          stochastic::recon_horizontal_state(x0, K0), o);
  std::vector<Coef> c;
  c.push_back(stochastic::recon_coefficients(mod, x0, K0));
  for (int s = 0; s < n; ++s) {
    Coef cs;
    for (std::size_t a = 0; a < cs.size(); ++a)
      cs[a] = Eigen::Map<const Mat3>(
          VecX(r.sample_paths[0].row(s).segment(9 * static_cast<int>(a), 9).transpose()).data());
    c.push_back(cs);
  }
  return c;
}

/// Linear interpolation of the grid coefficients at sub-steps (sub = 1, 2).
std::vector<Coef> refine(const std::vector<Coef>& c, int sub) {
  if (sub == 1) return c;
  std::vector<Coef> r;
  for (size_t i = 0; i + 1 < c.size(); ++i) {
    for (int s = 0; s < sub; ++s) {
      Coef m;
      const double th = double(s) / sub;
      for (size_t a = 0; a < m.size(); ++a) m[a] = (1 - th) * c[i][a] + th * c[i + 1][a];
      r.push_back(m);
    }
  }
  r.push_back(c.back());
  return r;
}

Mat3 mean_ode(const std::vector<Coef>& c, double h, double s) {
  Mat3 m = Mat3::Identity();
  for (size_t i = 0; i + 1 < c.size(); ++i)
    stochastic::recon_mean_ode_step(m, c[i], c[i + 1], h, s);
  return m;
}

Result check_mean_re(const Context& ctx) {
  ReconstructionModel mod;
  const double t = 1.0;
  const int n = 50;  // the horizontal path's grid
  auto c1 = frozen_path(mod, ctx.seed ^ 0x4E, n, t);
  auto c2 = refine(c1, 2);
  const double h = t / n;
  const Mat3 ode = mean_ode(c1, h, 1.0), ode2 = mean_ode(c2, h / 2, 1.0);
  const Mat3 ode_ito = mean_ode(c1, h, 0.0), ode_flip = mean_ode(c1, h, -1.0);
  const long paths = ctx.quick ? 20000 : 200000;
  // The vertical equation along the frozen path as a Lie System, run by
  // rkmk (Lie–Heun: for coefficients that depend on t only it is the step
  // g ← g exp(½(b₀+b₁)h + Σ½(a₀+a₁)ΔB), recon_vertical_step) on the grid
  // h/2 and, on the same Brownian path, with coarsen 2 on the grid h.
  const stochastic::System vert = stochastic::recon_vertical_system(c1, 0.0, h);
  const auto rkmk = stochastic::make_scheme("rkmk");
  const VecX I9 = Eigen::Map<const VecX>(Mat3::Identity().eval().data(), 9);
  stochastic::EnsembleOptions o;
  o.paths = paths;
  o.steps = 2 * n;
  o.t_end = t;
  o.seed = ctx.seed ^ 0x8E;
  o.threads = 0;
  const auto obs = [&](double, const std::vector<VecX>& x, const std::vector<VecX>&, VecX& y) {
    const Eigen::Map<const Mat3> g2(x[0].data()), g1(x[1].data());
    const Mat3 d = (g1 - ode) - (g2 - ode2);
    y.resize(18);
    y << Eigen::Map<const VecX>(g2.eval().data(), 9), Eigen::Map<const VecX>(d.data(), 9);
  };
  const auto run =
      stochastic::run_coupled_ensemble({{vert, *rkmk, I9}, {vert, *rkmk, I9, 2}}, obs, 18, o);
  const long lost = paths - static_cast<long>(run.survivors[0]);  // none can stop; a loss fails
  struct Entry {
    double mean, se_;
    double se() const { return se_; }
  };
  std::array<Entry, 9> mc1, dif;
  for (int i = 0; i < 9; ++i) {
    mc1[i] = {lost == 0 ? run.mean(0, i) : std::nan(""), run.stderr_(0, i)};
    dif[i] = {run.mean(0, 9 + i), run.stderr_(0, 9 + i)};
  }
  // The headline: the entry with the largest |E g − c| / tolerance, the
  // estimate at the half grid (h/2) against the ODE at h/2; the bias budget
  // is the measured change of (MC − ODE) from h to h/2 plus 3 se.
  const double k = kK;
  Checks c;
  auto worst = Extremum::max("residual/tolerance of a matrix entry", -1);
  int worst_i = 0;
  auto max_se = Extremum::max("tolerance of a matrix entry");
  std::vector<int> failing;
  for (int i = 0; i < 9; ++i) {
    const double est = mc1[i].mean, exp_ = ode2(i % 3, i / 3);
    const double bias = coupled_bias(dif[i].mean, dif[i].se());
    const double tol_i = k * mc1[i].se() + bias;
    max_se.add(tol_i);
    const double res = std::abs(est - exp_);
    // The worst entry is the headline; a non-finite ratio is the worst.
    worst.add(res / tol_i, i);
    if (worst.where() == i) worst_i = i;
    if (!(res <= tol_i)) failing.push_back(i);
  }
  auto entry = [&](int i, const std::string& name) {
    c.evidence_stat(name, Method::monte_carlo, mc1[i].mean, ode2(i % 3, i / 3), mc1[i].se(), k,
                    coupled_bias(dif[i].mean, dif[i].se()),
                    "entry (" + std::to_string(i % 3) + "," + std::to_string(i / 3) + ")");
  };
  c.guard("no path lost", lost == 0,
          std::to_string(lost) + " paths lost (the vertical system cannot stop)");
  entry(worst_i, "worst matrix entry of E[g_t given x^h] vs c(t)");
  for (int i : failing)
    if (i != worst_i)
      entry(i, "entry (" + std::to_string(i % 3) + "," + std::to_string(i / 3) + ")");
  const double defect = (ode.transpose() * ode - Mat3::Identity()).norm();
  // Had c stayed in SO(3), ‖cᵀc − I‖ would be rounding of 50 products of
  // 3×3 matrix exponentials (27 operations each): rounding(50·27).
  c.power("c(t) stays in SO(3) rejected", defect, tol::rounding(50.0 * 27.0),
          "‖cᵀc − I‖_F = " + fmt_num(defect) + ", det c = " + fmt_num(ode.determinant()) +
              ": the mean lives in GL(3), not in SO(3)");
  auto maxdiff = [&](const Mat3& m) {
    auto r = Extremum::max("miss of a wrong mean");
    for (int i = 0; i < 9; ++i) r.add(std::abs(mc1[i].mean - m(i % 3, i / 3)));
    return r.value();
  };
  power_alt(c, "Itô reading c' = c b", maxdiff(ode_ito), 0.0, max_se, kPowerFactor,
            "dropping ½Σa_α² (the mean of the Itô equation with the same coefficients); largest "
            "miss over the "
            "entries against the largest entry tolerance");
  power_alt(c, "sign-flipped c' = c(b − ½Σa²)", maxdiff(ode_flip), 0.0, max_se, kPowerFactor, "");
  std::string head =
      std::string(ctx.quick ? "quick" : "full") + " mode: one horizontal path frozen (" +
      std::to_string(n) + " Heun steps, t = 1, seed " + std::to_string(ctx.seed ^ 0x4E) + "), " +
      std::to_string(paths) + " Monte Carlo paths over the vertical noise B only (seed " +
      std::to_string(ctx.seed ^ 0x8E) +
      "), stochastic::recon_vertical_system under rkmk on run_coupled_ensemble: Lie–exp steps on "
      "the grid and on its halving (coefficients interpolated linearly), one Brownian path; " +
      std::to_string(lost) +
      " paths lost; "
      "the ODE c' = c(b + ½Σa_α²) (derived from the Itô form of δg = g(b dt + a_α δB^α)) by "
      "matrix exponentials on the same grids; k = 4 and the bias budget per entry from h vs h/2. "
      "The printed ODE agrees (with ∇ the flat connection of R^{N²}, ∇_{L_*a}L_*a(e) = a²).";
  c.printed_as("worst matrix entry of E[g_t given x^h] vs c(t)");
  return c.result(head);
}

}  // namespace

void register_reconstruction_claims(Registry& r) {
  r.add_check("e:re", Kind::identity, check_re, __FILE__);
  r.add_check("prop:mean-re", Kind::statistical, check_mean_re, __FILE__);
}

}  // namespace nhdiff::verify::sg
