// Checks of the claims owned by the stochastic layer:
//   e:A-thm        — the diffusion of a Stratonovich equation has generator
//                    A = X_0 + ½ Σ X_i X_i;
//   sec3:strat-ito — Stratonovich ↔ Itô conversion (correction
//                    ½ Σ (DX_i) X_i) agrees with simulation.
#include <array>
#include <cmath>
#include <initializer_list>
#include <random>
#include <sstream>
#include <utility>

#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::verify {
namespace {

using namespace nhdiff::stochastic;

// A random family of smooth systems on R² with two non-commuting noise
// fields (general noise); c[] are the coefficients.
struct TrigDrift {
  std::array<double, 6> c;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& x) const {
    using std::cos;
    using std::sin;
    Vec<S> v(2);
    v(0) = c[0] * sin(x(1)) + c[1] * x(0) + 0.1 * t;
    v(1) = c[2] * cos(x(0)) + c[3] * x(1) + c[4] * x(0) * x(1) * 0.1 + c[5];
    return v;
  }
};
struct TrigNoise {
  std::array<double, 8> c;
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& x) const {
    using std::cos;
    using std::sin;
    Mat<S> B(2, 2);
    B(0, 0) = c[0] * cos(x(1)) + c[1];
    B(1, 0) = c[2] * x(0) + c[3];
    B(0, 1) = c[4] * sin(x(0) + x(1)) + c[5];
    B(1, 1) = c[6] * sin(x(0)) + c[7];
    return B;
  }
};

Sde<TrigDrift, TrigNoise> random_trig(std::mt19937_64& g, Calculus calc) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  TrigDrift d;
  TrigNoise n;
  for (auto& v : d.c) v = U(g);
  for (auto& v : n.c) v = 0.8 * U(g);
  // keep the fields away from degenerate (additive) cases
  n.c[0] = 0.6 + 0.3 * U(g);
  n.c[6] = 0.6 + 0.3 * U(g);
  return Sde<TrigDrift, TrigNoise>{2, 2, NoiseClass::general, calc, d, n, {}, {}};
}

// Test functions f(y) = sin(a0 y0 + a1 y1) + a2 y0² y1 + a3 cos(y1).
struct TestFn {
  std::array<double, 4> a;
  template <class V>
  auto operator()(const V& y) const {
    using std::cos;
    using std::sin;
    return sin(a[0] * y(0) + a[1] * y(1)) + a[2] * y(0) * y(0) * y(1) + a[3] * cos(y(1));
  }
};
TestFn random_fn(std::mt19937_64& g) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  return TestFn{{U(g), U(g), 0.5 * U(g), U(g)}};
}

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(4);
  os << x;
  return os.str();
}

/// A wrong alternative must miss by this many tolerances of the right
/// estimate (far outside what noise and the bias budget allow).
constexpr double kPowerTolerances = 3.0;

// (W, ∫W): dX = dW, dY = X dt (the engine-statistics evidence of e:A-thm).
struct WDrift {
  template <class S>
  Vec<S> operator()(const S&, const Vec<S>& x) const {
    Vec<S> v(2);
    v(0) = S(0.0);
    v(1) = x(0);
    return v;
  }
};
struct WNoise {
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>&) const {
    Mat<S> B = Mat<S>::Zero(2, 1);
    B(0, 0) = S(1.0);
    return B;
  }
};

// ---- e:A-thm ---------------------------------------------------------------
Result check_generator(const Context& ctx) {
  std::mt19937_64 g = ctx.rng();
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  // (1) algebra at 200 random (system, point, f): nested-AD Lie derivatives
  //     X_0 f + ½ΣX_i(X_i f) against a_Itô·∇f + ½ΣX_iᵀ∇²f X_i with a_Itô from
  //     the AD correction.  Both exact; rounding of ~50 terms of size ≤ 10,
  //     relative to 1 + |A f|: rounding(50, 10).
  auto id_res = Extremum::max("generator vs Itô-form residual");
  for (int n = 0; n < 200; ++n) {
    auto sde = random_trig(g, Calculus::stratonovich);
    TestFn f = random_fn(g);
    VecX x(2);
    x << U(g), U(g);
    const double t = 0.5 * (U(g) + 1.5);
    const double a = generator(sde, f, t, x), b = generator_ito_form(sde, f, t, x);
    id_res.add(std::abs(a - b) / (1.0 + std::abs(a)));
  }
  const tol::Tol id_tol = tol::rounding(50.0, 10.0);
  Checks chk;
  chk.evidence(
      "generator identity", Method::other_formula, id_res, id_tol,
      "200 random systems/points/f: X0f+½ΣXi(Xif) by nested-AD Lie derivatives against "
      "a_Ito·∇f+½ΣXiᵀ∇²fXi with a_Ito from the AD Stratonovich correction, relative to 1 + |Af|");

  // (2) Monte Carlo: Q(h) = (E f(X_h) − f(x))/h → A f(x) as h → 0, with X
  //     simulated by Euler–Heun (a Stratonovich scheme that uses no
  //     conversion), on the same Brownian paths at h and h/2 (bridge).
  const int M = ctx.quick ? 60000 : 600000;
  const double h = 0.01;
  const int n = 8;  // steps per h at level 0; level 1 halves them
  auto heun = make_scheme("euler-heun");
  std::ostringstream det;
  det << "Monte Carlo: " << M << " paths per case, Euler–Heun with " << n
      << " steps on [0,h] (h=" << h << ") and, on the same Brownian path, " << n
      << " steps on [0,h/2] (run_coupled_ensemble: a fine member on the grid h/(2n), whose state "
         "at h/2 is "
         "kept as a path integral, and a coarsen-2 member to h); control variate ∇f(x)·B(x)W "
      << "(mean exactly 0); seed " << ctx.seed << " ^ (case + 1)"
      << "; estimate R = 2Q(h/2) − Q(h) (Richardson), bias budget |Q(h) − Q(h/2)| (measured), "
         "4-sigma rule, 3 cases.";
  for (int c = 0; c < 3; ++c) {
    // Random cases, redrawn (seeded) until the wrong alternative differs
    // from A f by ≥ 0.4, so that the power test is meaningful.
    auto sde = random_trig(g, Calculus::stratonovich);
    TestFn f = random_fn(g);
    VecX x0(2);
    double Af = 0, wrong = 0;
    for (int tries = 0;; ++tries) {
      sde = random_trig(g, Calculus::stratonovich);
      f = random_fn(g);
      x0 << U(g), U(g);
      Af = generator(sde, f, 0.0, x0);
      // wrong alternative: the Stratonovich drift read as an Itô drift
      auto ito_reading = sde;
      ito_reading.calculus = Calculus::ito;
      wrong = generator_ito_form(ito_reading, f, 0.0, x0);
      if (std::abs(Af - wrong) >= 0.4 || tries > 1000) break;
    }
    System sys = erase<false>(sde, "trig");
    const double f0 = f(x0);
    const VecX grad = ad::gradient(f, x0);
    MatX B0 = sde.noise(0.0, x0);
    // Fine member: 2n steps of h/(2n) to h, its integral (W_s, X_{h/2},
    // W_{h/2}) — W summed from the increments, the state and W frozen at
    // the step that ends at h/2.  Coarse member: n steps of h/n to h.
    CoupledMember fine{sys, *heun, x0}, coarse{sys, *heun, x0, 2};
    const double half = 0.5 * h;
    fine.integral_dim = 6;
    fine.integral = [half](double t, double dt, const VecX&, const Increment& inc,
                           const VecX& after, VecX& acc) {
      acc.head(2) += inc.dW;
      if (std::abs(t + dt - half) <= 1e-12 * half) {
        acc.segment(2, 2) = after;
        acc.segment(4, 2) = acc.head(2);
      }
    };
    const auto obs = [&](double, const std::vector<VecX>& x, const std::vector<VecX>& a, VecX& y) {
      const VecX xm = a[0].segment(2, 2), W = a[0].segment(4, 2), Wh = a[0].head(2);
      y.resize(2);
      y(0) = (f(xm) - f0 - grad.dot(B0 * W)) / (0.5 * h);
      y(1) = (f(x[1]) - f0 - grad.dot(B0 * Wh)) / h;
    };
    EnsembleOptions o;
    o.paths = M;
    o.steps = 2 * n;
    o.t_end = h;
    o.seed = ctx.seed ^ static_cast<std::uint64_t>(c + 1);
    o.threads = 0;
    const EnsembleResult er = run_coupled_ensemble({fine, coarse}, obs, 2, o);
    // A lost path (non-finite state or sample) fails the check.
    const double lost = static_cast<double>(M - er.survivors[0]);
    const VecX mean = er.mean.row(0).transpose() * (lost == 0 ? 1.0 : std::nan(""));
    const MatX C = er.cov[0];
    // Richardson R = 2Q(h/2) − Q(h) removes the O(h) bias; its stderr from
    // the paired covariance; the budget |Q(h) − Q(h/2)| (the measured
    // first-order bias of Q(h/2)) bounds the O(h²) remainder generously.
    const double est = 2 * mean(0) - mean(1);
    const double se = std::sqrt((4 * C(0, 0) - 4 * C(0, 1) + C(1, 1)) / M);
    const double bias = std::abs(mean(1) - mean(0));
    const double k = tol::kSigma;
    const double tol = k * se + bias;
    const std::string cs = "case " + std::to_string(c);
    chk.evidence_stat(
        cs + ": Richardson estimate of Af", Method::monte_carlo, est, Af, se, k, bias,
        "R=2Q(h/2)−Q(h), Q(h/2)=" + fmt(mean(0)) + ", Q(h)=" + fmt(mean(1)) + "; Af by nested AD");
    chk.power(cs + ": Itô reading rejected", std::abs(est - wrong), kPowerTolerances * tol,
              "the Stratonovich drift read as an Itô drift gives " + fmt(wrong) +
                  "; threshold 3 tolerances");
  }
  // (3) The engine's own statistics (issue 22 item 2): every Monte Carlo
  //     verdict here and in the other claims is |estimate − expected| ≤ k se +
  //     bias, so the ensemble's standard error and its merge of the blocks
  //     are evidence too.  X = (W, Y) with dY = W dt, Euler–Maruyama, N steps
  //     to 1: Y_N = h Σ_{n<N} W_{t_n} is exactly Gaussian with variance
  //     v = h³ Σ_{i,j<N} min(i, j), so the reported se of E[Y_N] must be
  //     √(v/M) within the sampling error of a sample standard deviation of
  //     Gaussian data, √(v/M)/√(2(M − 1)); no scheme bias (the scheme is exact
  //     for this left sum).  The path count is odd, so the last block is short.
  {
    const int Ms = ctx.quick ? 40001 : 400001, Ns = 16;
    const Sde<WDrift, WNoise> wsde{2,  1, NoiseClass::additive, Calculus::ito, WDrift{}, WNoise{},
                                   {}, {}};
    const System wsys = erase<false>(wsde, "W and its integral");
    EnsembleOptions o;
    o.paths = Ms;
    o.steps = Ns;
    o.t_end = 1.0;
    o.seed = ctx.seed ^ 0x5E5E5EULL;
    o.threads = 0;
    const EnsembleResult er = run_ensemble(wsys, *make_scheme("euler-maruyama"), VecX::Zero(2), o);
    double v = 0.0;
    for (int i = 0; i < Ns; ++i)
      for (int j = 0; j < Ns; ++j) v += (i < j ? i : j);
    const double hs = 1.0 / Ns;
    v *= hs * hs * hs;
    const double se_exact = std::sqrt(v / Ms);
    const double se_of_se = se_exact / std::sqrt(2.0 * (Ms - 1));
    chk.evidence_stat("ensemble standard error = sqrt(Var/M) (Y = h sum W, exact variance)",
                      Method::monte_carlo, er.stderr_(0, 1), se_exact, se_of_se, tol::kSigma, 0.0,
                      std::to_string(Ms) + " paths, " + std::to_string(Ns) +
                          " Euler–Maruyama steps of (W, ∫W); sampling error of a standard "
                          "deviation √(v/M)/√(2(M−1))");
    const double merged = static_cast<double>(er.survivors.back());
    chk.evidence("merged path count = paths", Method::closed_form, std::abs(merged - Ms),
                 tol::fixed(0.5, "a count: any lost or doubled path exceeds 0.5"),
                 std::to_string(er.survivors.back()) + " of " + std::to_string(Ms) +
                     " paths in the merged statistics (none can stop)");
  }
  chk.printed_as("generator identity");
  chk.printed_as("case 0: Richardson estimate of Af");
  return chk.result(det.str());
}

// ---- sec3:strat-ito ----------------------------------------------------------
Result check_strat_ito(const Context& ctx) {
  std::mt19937_64 g = ctx.rng();
  const int M = ctx.quick ? 12000 : 120000;
  const int N = 32;
  const double T = 1.0;
  auto heun = make_scheme("euler-heun");
  auto em = make_scheme("euler-maruyama");
  std::ostringstream det;
  det << M << " paths, T=" << T
      << ", Euler–Heun and Euler–Maruyama on the same Brownian paths with " << N << ", " << 2 * N
      << " and " << 4 * N
      << " steps (run_coupled_ensemble: seven members on one path, the coarser ones with coarsen "
         "4 and 2); seed "
      << ctx.seed << " ^ (direction + 1)"
      << ". D(h) = E[φ(X^Heun_T) − φ(X^EM_T)], φ = each coordinate, h = T/" << N
      << "; estimate R(h/2) = 2D(h/4) − D(h/2) (Richardson; zero if the conversion is right). "
         "Bias budget from the three levels: with D(h) = a h + b h² + O(h³) (both schemes weak "
         "order 1, Talay–Tubaro expansions), R(h) = 2D(h/2) − D(h) = −b h²/2 + O(h³), so "
         "R(h/2) = R(h)/4 and the remainder of R(h/2) is (R(h) − R(h/2))/3, measured on the same "
         "paths with 2 of its paired standard errors; 4-sigma rule. "
         "Power: the unconverted drift (the other calculus' drift read as-is) must be off by ≥ 3 "
         "tolerances in some coordinate, for each direction.";
  Checks chk;
  // Direction 0: a Stratonovich system S; EM runs on to_ito(S).
  // Direction 1: an Itô system I; Heun runs on to_stratonovich(I).
  for (int dir = 0; dir < 2; ++dir) {
    // Random system, redrawn (seeded) until the correction ½Σ(DX_i)X_i at
    // the start has norm ≥ 0.4 so that the power test is meaningful.
    VecX x0(2);
    x0 << 0.3, -0.4;
    auto base = random_trig(g, dir == 0 ? Calculus::stratonovich : Calculus::ito);
    for (int tries = 0; tries < 1000; ++tries) {
      if (stratonovich_correction(base, 0.0, x0).norm() >= 0.4) break;
      base = random_trig(g, dir == 0 ? Calculus::stratonovich : Calculus::ito);
    }
    System strat_sys =
        dir == 0 ? erase<false>(base, "S") : erase<false>(to_stratonovich(base), "conv");
    System ito_sys = dir == 0 ? erase<false>(to_ito(base), "conv") : erase<false>(base, "I");
    // The converted system is declared in the scheme's calculus, so no
    // conversion happens inside the schemes: drift_for is the identity.
    // Unconverted alternative: the other scheme's drift read as-is.
    System wrong_sys = dir == 0 ? erase<false>(base, "S") : erase<false>(base, "I");
    // Members: Heun and EM at h (coarsen 4), h/2 (coarsen 2) and h/4, and
    // the unconverted alternative at h/4; every drift read as written.
    std::vector<CoupledMember> mem{{strat_sys, *heun, x0, 4},
                                   {ito_sys, *em, x0, 4},
                                   {strat_sys, *heun, x0, 2},
                                   {ito_sys, *em, x0, 2},
                                   {strat_sys, *heun, x0},
                                   {ito_sys, *em, x0},
                                   {wrong_sys, dir == 0 ? *em : *heun, x0}};
    for (auto& m : mem) m.scheme_options.raw_drift = true;
    const auto obs = [dir](double, const std::vector<VecX>& x, const std::vector<VecX>&, VecX& y) {
      y.resize(8);  // D(h) x, y; D(h/2) x, y; D(h/4) x, y; Dwrong(h/4) x, y
      y.segment(0, 2) = x[0] - x[1];
      y.segment(2, 2) = x[2] - x[3];
      y.segment(4, 2) = x[4] - x[5];
      y.segment(6, 2) = dir == 0 ? VecX(x[4] - x[6]) : VecX(x[6] - x[5]);
    };
    EnsembleOptions o;
    o.paths = M;
    o.steps = 4 * N;
    o.t_end = T;
    o.seed = ctx.seed ^ static_cast<std::uint64_t>(dir + 1);
    o.threads = 0;
    const EnsembleResult er = run_coupled_ensemble(mem, obs, 8, o);
    const double lost = static_cast<double>(M - er.survivors[0]);  // any loss fails the check
    const VecX mean = er.mean.row(0).transpose() * (lost == 0 ? 1.0 : std::nan(""));
    const MatX C = er.cov[0];
    auto dir_power = Extremum::max("power of the unconverted drift, per coordinate");
    // The paired standard error of Σ_j w_j D_j (D_j = coordinate c at level j).
    auto combo = [&](int c, std::initializer_list<std::pair<int, double>> w) {
      double m = 0, v = 0;
      for (const auto& [i, wi] : w) {
        m += wi * mean(2 * i + c);
        for (const auto& [j, wj] : w) v += wi * wj * C(2 * i + c, 2 * j + c);
      }
      return std::pair<double, double>{m, std::sqrt(v / M)};
    };
    for (int c = 0; c < 2; ++c) {
      // R(h/2) = 2D(h/4) − D(h/2) with its paired stderr; the budget is
      // (R(h) − R(h/2))/3 = (3D(h/2) − D(h) − 2D(h/4))/3 with 2 of its own.
      const auto [est, se] = combo(c, {{2, 2.0}, {1, -1.0}});
      const auto [delta, delta_se] = combo(c, {{1, 3.0}, {0, -1.0}, {2, -2.0}});
      const double bias = (std::abs(delta) + 2 * delta_se) / 3;
      const double k = tol::kSigma;
      const double tol = k * se + bias;
      const double wr = mean(6 + c), wse = std::sqrt(C(6 + c, 6 + c) / M);
      const double power = std::abs(wr) / (tol + k * wse);
      dir_power.add(power);
      const std::string name =
          std::string(dir == 0 ? "S→Itô" : "Itô→S") + " coord " + std::to_string(c);
      chk.evidence_stat(name + ": 2D(h/2)−D(h) = 0", Method::monte_carlo, est, 0.0, se, k, bias,
                        "at the finest pair (h/2, h/4): D(h)=" + fmt(mean(c)) +
                            ", D(h/2)=" + fmt(mean(2 + c)) + ", D(h/4)=" + fmt(mean(4 + c)) +
                            "; R(h) − R(h/2) = " + fmt(delta) + "±" + fmt(delta_se) +
                            "; unconverted " + fmt(wr) + "±" + fmt(wse) + " (" + fmt(power) +
                            " tolerances)");
    }
    chk.power(
        std::string(dir == 0 ? "S→Itô" : "Itô→S") + ": unconverted drift rejected", dir_power,
        kPowerTolerances,
        "largest over the coordinates of |D_wrong(h/2)| / (tolerance + 4 se of the alternative); "
        "threshold 3");
  }
  chk.printed_as("S→Itô coord 0: 2D(h/2)−D(h) = 0");
  chk.printed_as("Itô→S coord 0: 2D(h/2)−D(h) = 0");
  return chk.result(det.str());
}

}  // namespace

void register_stochastic_claims(Registry& r) {
  r.add_check("e:A-thm", Kind::statistical, check_generator, __FILE__);
  r.add_check("sec3:strat-ito", Kind::statistical, check_strat_ito, __FILE__);
}

}  // namespace nhdiff::verify
