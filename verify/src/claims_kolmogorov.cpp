// Checks of the Kolmogorov claims of Section 3 (`thm:Kol`, `epr`) on the
// torus T² with random non-flat, non-diagonal metrics and three kinds of
// drift b = μ^{-1}β:
//   gradient      β = dU                       (reversible),
//   harmonic      β = dU + h dq¹               (closed, not exact),
//   rotational    β = dU + s sin(q²) dq¹       (not closed).
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/kolmogorov.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::verify {
namespace {

using geometry::metric_inverse;
using stochastic::TorusStationary;
constexpr double kTwoPi = 2 * std::numbers::pi;

struct TorusMetric {
  double a1, a2, a3, c;
  int dim() const { return 2; }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    using std::cos;
    using std::sin;
    Mat<S> m(2, 2);
    m(0, 0) = 2.0 + a1 * cos(q(0)) + a2 * sin(q(1));
    m(1, 1) = 2.0 + a3 * cos(q(1) - q(0));
    m(0, 1) = c * sin(q(0) + q(1));
    m(1, 0) = m(0, 1);
    return m;
  }
};

struct Potential {
  double u1, u2, u3;
  template <class S>
  S operator()(const Vec<S>& q) const {
    using std::cos;
    using std::sin;
    return u1 * sin(q(0)) + u2 * cos(q(1)) + u3 * sin(q(0) + q(1) + 0.3);
  }
};

/// β = dU + h dq¹ + s sin(q²) dq¹ as a drift vector field b = μ^{-1}β.
struct Drift {
  TorusMetric g;
  Potential U;
  double h = 0, s = 0;
  template <class S>
  Vec<S> form(const Vec<S>& q) const {
    using std::sin;
    Vec<S> beta = ad::gradient([&](const auto& p) { return U(p); }, q);
    beta(0) += h + s * sin(q(1));
    return beta;
  }
  template <class S>
  Vec<S> operator()(const Vec<S>& q) const {
    Mat<S> mi = metric_inverse(g, q);
    return mi * form(q);
  }
};

struct Case {
  TorusMetric g;
  Potential U;
};

Case random_case(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.4, 0.4), w(-0.8, 0.8);
  return Case{TorusMetric{u(rng), u(rng), u(rng), u(rng)}, Potential{w(rng), w(rng), w(rng)}};
}

/// Generator A f = ½Δf + ½ b·df at q, by automatic differentiation.
template <class F>
double generator(const TorusMetric& g, const Drift& b, const F& f, const VecX& q) {
  VecX df = ad::gradient([&](const auto& p) { return f(p); }, q);
  return 0.5 * geometry::laplace_beltrami(g, f, q) + 0.5 * b(q).dot(df);
}

struct TrigTest {
  double c[6];
  template <class S>
  S operator()(const Vec<S>& q) const {
    using std::cos;
    using std::sin;
    return c[0] * sin(q(0)) + c[1] * cos(q(1)) + c[2] * sin(q(0) - q(1)) +
           c[3] * cos(2.0 * q(0) + q(1)) + c[4] * sin(2.0 * q(1)) + c[5] * cos(q(0));
  }
};

/// φ-symmetry defect of A = ½Δ + ½b on test functions f, h (Kolmogorov tools).
double symmetry_defect(const TorusMetric& g, const Drift& b, const TorusStationary& st,
                       const TrigTest& f, const TrigTest& h, int n) {
  return st.symmetry_defect(
      [&](const VecX& q) { return f(q); }, [&](const VecX& q) { return generator(g, b, f, q); },
      [&](const VecX& q) { return h(q); }, [&](const VecX& q) { return generator(g, b, h, q); }, n);
}

Result check_kolmogorov(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int ncases = ctx.quick ? 2 : 5;
  const int K = 14, Kfine = 18, quad = 48;
  // (2) b = grad log φ ⇒ A*φ = 0, pointwise by AD at random points, with
  // A*φ = ½Δφ − ½div(φb) (adjoint w.r.t. vol).  Rounding of the second
  // derivatives (a few hundred ulp of the terms' size) bounds the residual.
  auto r2 = Extremum::max("relative |A* e^U|");
  int npts = 0;
  // (4) Galerkin stationary density vs e^U/Z (gradient case).
  auto r4 = Extremum::max("relative Galerkin density error");
  auto trunc = Extremum::max("Galerkin truncation change");
  // (1), (3): symmetry defect and current — ~0 for gradient, large otherwise.
  auto sym_grad = Extremum::max("symmetry defect, gradient drift");
  auto cur_grad = Extremum::max("max current, gradient drift");
  auto sym_other = Extremum::min("symmetry defect, non-gradient drift", 1e300);
  auto cur_other = Extremum::min("max current, non-gradient drift", 1e300);
  auto minp = Extremum::min("stationary density, non-gradient drift", 1e300);
  std::uniform_real_distribution<double> ang(0, kTwoPi), cf(-1, 1);
  for (int c = 0; c < ncases; ++c) {
    Case cs = random_case(rng);
    Drift grad{cs.g, cs.U, 0.0, 0.0};
    auto phi = [&](const auto& q) {
      using std::exp;
      return exp(cs.U(q));
    };
    for (int k = 0; k < 50; ++k, ++npts) {
      VecX q(2);
      q << ang(rng), ang(rng);
      const double lap = 0.5 * geometry::laplace_beltrami(cs.g, phi, q);
      const double div = 0.5 * geometry::divergence(
                                   cs.g,
                                   [&](const auto& p) {
                                     using std::exp;
                                     return decltype(grad(p))(exp(cs.U(p)) * grad(p));
                                   },
                                   q);
      r2.add(std::abs(lap - div) / (std::abs(lap) + std::abs(div) + 1e-300));
    }
    auto dg = stochastic::make_torus_diffusion(cs.g, grad);
    TorusStationary st(dg, K), stf(dg, Kfine);
    // Z = ∫ e^U vol.
    const double Z = stochastic::torus_integral(
        [&](const VecX& q) { return std::exp(cs.U(q)) * geometry::volume_density(cs.g, q); }, quad);
    for (int k = 0; k < 50; ++k) {
      VecX q(2);
      q << ang(rng), ang(rng);
      const double exact = std::exp(cs.U(q)) / Z;
      r4.add(std::abs(st.density(q) - exact) / exact);
      trunc.add(std::abs(st.density(q) - stf.density(q)) / exact);
    }
    TrigTest f{}, h{};
    for (double& x : f.c) x = cf(rng);
    for (double& x : h.c) x = cf(rng);
    sym_grad.add(symmetry_defect(cs.g, grad, st, f, h, quad));
    cur_grad.add(st.max_current(24));
    for (int kind = 0; kind < 2; ++kind) {
      Drift other{cs.g, cs.U, kind == 0 ? 0.6 : 0.0, kind == 1 ? 0.8 : 0.0};
      TorusStationary so(stochastic::make_torus_diffusion(cs.g, other), K);
      minp.add(so.min_density(32));
      sym_other.add(symmetry_defect(cs.g, other, so, f, h, quad));
      cur_other.add(so.max_current(24));
    }
  }
  // Tolerances.  (2): the two sides are sums of O(1) terms from
  // second-order AD through the metric inverse, a few hundred operations:
  // rounding(500), relative to |½Δφ| + |½div(φb)|.  (4), (1), (3) in the
  // gradient case: the Galerkin truncation error, estimated by the change
  // from K = 14 to K = 18 (the scheme converges exponentially, so the K = 14
  // error is below that change): quadrature(change) = 10 × change, plus the
  // rounding of the 48² trapezoid sums of O(1) terms: rounding(48²).
  const tol::Tol t_2 = tol::rounding(500.0);
  const tol::Tol t_q = tol::quadrature(trunc), t_r = tol::rounding(48.0 * 48.0);
  tol::Tol t_gal;
  t_gal.value = t_q.value + t_r.value;
  t_gal.why = t_q.why + " + " + t_r.why;
  Checks chk;
  chk.evidence("(2) A* e^U = 0 pointwise", Method::other_formula, r2, t_2,
               std::to_string(npts) +
                   " random points: ½Δ e^U (laplace_beltrami) against ½div(e^U b) "
                   "(divergence), both by AD; max relative difference");
  chk.evidence("(4) Galerkin stationary density vs e^U/Z", Method::spectral, r4, t_gal,
               "Galerkin K = " + std::to_string(K) +
                   " solve of A*φ = 0 against the closed form e^U/Z, Z by the "
                   "trapezoid rule on " +
                   std::to_string(quad) + "²; max relative error at 50 points per case");
  chk.evidence("(1) φ-symmetry of A, gradient drift", Method::spectral, sym_grad, t_gal,
               "⟨Af, h⟩_φ − ⟨f, Ah⟩_φ by quadrature against 0 (reversibility)");
  chk.evidence("(3) zero stationary current, gradient drift", Method::spectral, cur_grad, t_gal,
               "max |J| / max φ on a 24² grid against 0 (detailed balance)");
  // Power: the non-gradient drifts must violate symmetry and detailed
  // balance by at least 1000× the gradient-case tolerance.
  chk.power("non-gradient drift: symmetry defect", sym_other, 1000 * t_gal.value,
            "smallest φ-symmetry defect over the harmonic and rotational drifts; threshold 1000 x "
            "tolerance");
  chk.power(
      "non-gradient drift: stationary current", cur_other, 1000 * t_gal.value,
      "smallest max current over the harmonic and rotational drifts; threshold 1000 x tolerance");
  chk.guard("non-gradient stationary density positive", minp > 0,
            "min stationary density " + std::to_string(minp.value()));
  std::ostringstream os;
  os << ncases << " random torus metrics/potentials (seed " << ctx.seed << "), Galerkin K=" << K
     << " vs " << Kfine << " (truncation change " << trunc << ")";
  chk.printed_as("(1) φ-symmetry of A, gradient drift");
  chk.printed_as("(2) A* e^U = 0 pointwise");
  chk.printed_as("(3) zero stationary current, gradient drift");
  return chk.result(os.str());
}

// ---- entropy production --------------------------------------------------

/// Monte Carlo estimate of e_p from stationary paths: (1/T) E ∫ (β − d log φ)(∘dX),
/// X the Itô SDE in coordinates dX = c dt + σ dW (σσᵀ = μ^{-1}, σ the
/// Cholesky factor; c the Itô drift of the torus diffusion) run on the
/// engine with Euler–Maruyama; the Stratonovich integral S by the midpoint
/// rule as a path integral of each member; X₀ drawn from p by rejection,
/// per path (CoupledMember::start, a generator seeded with the path index).
struct EprEstimate {
  double fine, fine_se;      // step h/2
  double coarse, coarse_se;  // step h, same Brownian path
  double diff, diff_se;      // coarse − fine, paired
};

EprEstimate epr_monte_carlo(const TorusMetric& g, const Drift& b, const TorusStationary& st,
                            int paths, int steps, double T, std::uint64_t seed, FiniteCheck& fin) {
  const auto& d = st.diffusion();
  double pmax = 0;
  {
    auto grid_max = Extremum::max("stationary density on the 64x64 grid");
    VecX q(2);
    for (int i = 0; i < 64; ++i)
      for (int j = 0; j < 64; ++j) {
        q << kTwoPi * i / 64, kTwoPi * j / 64;
        grid_max.add(st.lebesgue_density(q));
      }
    pmax = grid_max * 1.2;  // margin over the grid maximum of a smooth density
  }
  stochastic::System sys;
  sys.name = "torus diffusion (Itô, coordinates)";
  sys.dim = 2;
  sys.noise_dim = 2;
  sys.noise_class = stochastic::NoiseClass::general;
  sys.calculus = stochastic::Calculus::ito;
  sys.drift = [&d](double, const VecX& x, VecX& out) { out = d.ito_drift(x); };
  sys.noise = [&g](double, const VecX& x, MatX& out) {
    out = Eigen::LLT<MatX>(geometry::metric_inverse(g, x)).matrixL();
  };
  // S += (β − d log φ)(x + ½dx)·dx, dx = after − before (midpoint rule).
  auto entropy = [&b, &st](double, double, const VecX& before, const stochastic::Increment&,
                           const VecX& after, VecX& acc) {
    const VecX mid = 0.5 * (before + after);
    acc(0) += (b.form(mid) - st.dlog_density(mid)).dot(after - before);
  };
  // Stationary start: rejection from the uniform law on [0, 2π)² with a
  // generator seeded by (seed, path), so path p's start is a pure function of p.
  auto stationary = [&st, pmax, seed](std::int64_t p, VecX& x) {
    std::seed_seq ss{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                     static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(p >> 32)};
    std::mt19937_64 rng(ss);
    std::uniform_real_distribution<double> U01(0, 1), ang(0, kTwoPi);
    do {
      x << ang(rng), ang(rng);
    } while (U01(rng) * pmax > st.lebesgue_density(x));
  };
  auto em = stochastic::make_scheme("euler-maruyama");
  stochastic::CoupledMember fine{sys, *em, VecX::Zero(2)}, coarse{sys, *em, VecX::Zero(2), 2};
  for (auto* m : {&fine, &coarse}) {
    m->integral_dim = 1;
    m->integral = entropy;
    m->start = stationary;
  }
  stochastic::EnsembleOptions o;
  o.paths = paths;
  o.steps = 2 * steps;  // the fine member's h/2; the coarse member sums pairs
  o.t_end = T;
  o.seed = seed;
  o.threads = 1;
  const auto observe = [T](double, const std::vector<VecX>&, const std::vector<VecX>& a, VecX& y) {
    y.resize(3);
    y << a[0](0) / T, a[1](0) / T, (a[1](0) - a[0](0)) / T;
  };
  const stochastic::EnsembleResult r =
      stochastic::run_coupled_ensemble({fine, coarse}, observe, 3, o);
  EprEstimate e{};
  e.fine = fin.pass(r.mean(0, 0));
  e.fine_se = fin.pass(r.stderr_(0, 0));
  e.coarse = fin.pass(r.mean(0, 1));
  e.coarse_se = fin.pass(r.stderr_(0, 1));
  e.diff = fin.pass(r.mean(0, 2));
  e.diff_se = fin.pass(r.stderr_(0, 2));
  // A stopped path (non-finite state) would bias the survivors' mean.
  if (r.survivors.back() != paths) e.fine = fin.pass(std::numeric_limits<double>::quiet_NaN());
  return e;
}

Result check_epr(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  Case cs = random_case(rng);
  Drift grad{cs.g, cs.U, 0.0, 0.0};
  Drift rot{cs.g, cs.U, 1.0, 1.5};
  TorusStationary sg(stochastic::make_torus_diffusion(cs.g, grad), 14);
  TorusStationary sr(stochastic::make_torus_diffusion(cs.g, rot), 14);
  TorusStationary srf(stochastic::make_torus_diffusion(cs.g, rot), 18);
  const double ep_grad = sg.entropy_production(48);
  const double ep_rot = sr.entropy_production(48);
  const double ep_rot_fine = srf.entropy_production(64);
  // Monte Carlo at h and h/2 (bias budget measured, Euler–Maruyama is weak order 1).
  const int paths = ctx.quick ? 3000 : 20000;
  const double T = 1.0;
  const int steps = ctx.quick ? 20 : 50;
  FiniteCheck fin("Monte Carlo means and standard errors of e_p");
  EprEstimate mc = epr_monte_carlo(cs.g, rot, sr, paths, steps, T, ctx.seed ^ 0x11, fin);
  // Bias budget, measured: Euler–Maruyama is weak order 1, so the bias at
  // h/2 is about the paired difference m(h) − m(h/2) on the same Brownian
  // paths; its own uncertainty (2 paired standard errors) is added.
  constexpr double kBiasSe = 2.0;
  const double bias = std::abs(mc.diff) + kBiasSe * mc.diff_se;
  const double k = tol::kSigma;  // two-sided 4σ: false-failure probability 6.3e-5
  std::ostringstream os;
  os << "seed " << ctx.seed << "; quadrature e_p: gradient " << ep_grad << ", non-gradient "
     << ep_rot << " (K=18: " << ep_rot_fine << "); Monte Carlo (midpoint Stratonovich sum of "
     << "(β − d log φ)(dX) as a path integral, run_coupled_ensemble Euler–Maruyama at h/2 and a "
     << "coarsen-2 member on the same paths, stationary start by rejection per path) " << paths
     << " paths, T=" << T << ": h=" << T / steps << " → " << mc.coarse << " ± " << mc.coarse_se
     << ", h/2 → " << mc.fine << " ± " << mc.fine_se << " (same paths; paired difference "
     << mc.diff << " ± " << mc.diff_se << "), bias budget " << bias << "; rule |MC(h/2) − e_p| ≤ "
     << k << "σ + bias";
  Checks chk;
  chk.evidence_stat("Monte Carlo e_p vs quadrature, non-gradient drift", Method::monte_carlo,
                    mc.fine, ep_rot, mc.fine_se, k, bias,
                    "(1/T) E ∫(β − d log φ)(∘dX) at h/2 against the Galerkin/quadrature e_p");
  // Identity parts: e_p = 0 for the reversible (gradient) case up to the
  // Galerkin truncation, and the non-gradient value stable under refinement
  // K = 14 → 18.  (No path estimate for the gradient case: there
  // β − d log φ ≡ 0, so it would vanish identically and test nothing.)
  // The gradient e_p is a 48² trapezoid sum of squares of (β − d log φ),
  // which is 0 in exact arithmetic up to the truncation of log φ: bound
  // by the measured K = 14 → 18 change of the non-gradient value (the same
  // solver and grid) plus rounding of the sum.
  const double change = std::abs(ep_rot - ep_rot_fine);
  const tol::Tol t_q = tol::quadrature(change), t_r = tol::rounding(48.0 * 48.0, std::abs(ep_rot));
  tol::Tol t_grad;
  t_grad.value = t_q.value + t_r.value;
  t_grad.why = t_q.why + " + " + t_r.why;
  chk.evidence("e_p = 0 for the gradient drift", Method::spectral, std::abs(ep_grad), t_grad,
               "Galerkin K = 14 and quadrature on 48² against the closed form 0 (reversible)");
  const tol::Tol t_conv = tol::fixed(
      1e-8,
      "Galerkin convergence: 1e-8 is 2e-8 of e_p ~ 0.5 and 1e-6 of the Monte Carlo se ~ 0.01 it is "
      "compared with, so the quadrature value is exact for that comparison");
  chk.guard(
      "Galerkin converged for the non-gradient e_p", change < t_conv.value,
      "|e_p(K=14, 48²) − e_p(K=18, 64²)| = " + std::to_string(change) + " < " + t_conv.text());
  // Power: the null hypothesis "e_p = 0" (reversible) is rejected for the
  // non-gradient drift by a wide margin (≥ 2k σ = 8σ).
  chk.power("reversibility (e_p = 0) rejected for the non-gradient drift", mc.fine,
            2 * k * mc.fine_se, "the Monte Carlo estimate must exceed 2k = 8 standard errors");
  chk.printed_as("Monte Carlo e_p vs quadrature, non-gradient drift");
  chk.printed_as("e_p = 0 for the gradient drift");
  return chk.result(os.str());
}

}  // namespace

void register_kolmogorov_claims(Registry& r) {
  r.add_check("thm:Kol", Kind::identity, check_kolmogorov, __FILE__);
  r.add_check("epr", Kind::statistical, check_epr, __FILE__);
}

}  // namespace nhdiff::verify
