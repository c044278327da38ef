// Claim e:SL — Eells–Elworthy–Malliavin Brownian motion on the frame bundle.
//  (1) generator identity ½ Σ L_i L_i (f∘ρ) = ½ Δf ∘ ρ at random frames on
//      random metrics (n = 2, 3), by nested AD through the geometry layer's
//      canonical_horizontal_field and laplace_beltrami;
//  (2) simulation on the unit S² (stereographic atlas, chart switching) of
//      the System `nhdiff simulate sphere` runs (stochastic::
//      sphere_frame_system): E z_t = z₀ e^{−t}, E z_t² = ⅓ + (z₀² − ⅓) e^{−3t}
//      (z, z² − ⅓ are eigenfunctions of ½Δ with eigenvalues −1, −3);
//  (3) simulation on the hyperbolic half-plane (stochastic::
//      hyperbolic_frame_system): E cosh d(o, X_t) = e^t cosh d(o, X₀)
//      (½Δ cosh d = cosh d when K = −1).
// Paths run on the engine (run_coupled_ensemble: fine and coarsen-2 members
// on one Brownian path for the bias budget); the negative controls are
// library variants of the same Systems (FrameSystemOptions) or the Itô
// scheme, on the same seed (hence the same increments).
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/frame_bm.hpp"
#include "nhdiff/verify/budget.hpp"
#include "nhdiff/verify/sampling.hpp"
#include "sg_common.hpp"

namespace nhdiff::verify::sg {

namespace {

/// A random smooth test function on R^n.
struct RandomFunction {
  int n = 2;
  std::vector<VecX> k;
  std::vector<double> a, phi;
  VecX b;
  MatX C;
  static RandomFunction sample(int n, std::mt19937_64& rng) {
    RandomFunction f;
    f.n = n;
    for (int m = 0; m < 3; ++m) {
      f.k.push_back(geometry::random_vector(n, rng));
      f.a.push_back(sampling::normal(rng));
      f.phi.push_back(sampling::normal(rng));
    }
    f.b = geometry::random_vector(n, rng);
    MatX A = sampling::normal_matrix(rng, n, n);
    f.C = 0.5 * (A + A.transpose());
    return f;
  }
  template <class S>
  S operator()(const Vec<S>& q) const {
    using std::sin;
    S s(0.0);
    for (size_t m = 0; m < k.size(); ++m) {
      S arg = S(phi[m]);
      for (int i = 0; i < n; ++i) arg += k[m](i) * q(i);
      s += a[m] * sin(arg);
    }
    for (int i = 0; i < n; ++i) {
      s += b(i) * q(i);
      for (int j = 0; j < n; ++j) s += 0.5 * C(i, j) * q(i) * q(j);
    }
    return s;
  }
};

/// (X F)(x) = d/dε F(x + ε X(x)) for a field X and function F on R^m,
/// both generic over the scalar.
template <class S, class FX, class FF>
S apply_field(const FX& X, const FF& F, const Vec<S>& x) {
  using D = ad::Dual<S>;
  Vec<S> v = X(x);
  Vec<D> xd(x.size());
  for (int i = 0; i < x.size(); ++i) xd(i) = D(x(i), v(i));
  return F(xd).d;
}

using stochastic::CoupledMember;
using stochastic::EnsembleOptions;
using stochastic::EnsembleResult;
using stochastic::FrameConnection;
using stochastic::FrameSystemOptions;

EnsembleOptions frame_options(std::uint64_t seed, long paths, int n_fine, double t) {
  EnsembleOptions o;
  o.paths = paths;
  o.steps = n_fine;
  o.t_end = t;
  o.times = {t};
  o.seed = seed;
  o.threads = 0;  // results do not depend on the thread count
  return o;
}

/// Bias budget of a weak-order-1 scheme measured on coupled runs at h and
/// 2h: the bias at h is ≈ (estimate at 2h) − (estimate at h); budget =
/// |Δ| + 3 se(Δ).
double bias_budget(const EnsembleResult& r, int c) {
  return coupled_bias(r.mean(0, c), r.stderr_(0, c));
}

/// Mean z_t and z_t² of one sphere System (the alternatives), by run_ensemble.
EnsembleResult sphere_moments(const stochastic::System& sys, const std::string& scheme, bool raw,
                              const VecX& x0, EnsembleOptions o) {
  o.scheme_options.raw_drift = raw;
  o.observe_dim = 2;
  o.observe = [](double, const VecX& x, VecX& y) {
    const double z = stochastic::sphere_frame_embed(x)(2);
    y.resize(2);
    y << z, z * z;
  };
  return stochastic::run_ensemble(sys, *stochastic::make_scheme(scheme), x0, o);
}

/// Mean cosh d(o, X_t) of one H² System (the alternatives).
EnsembleResult hyperbolic_mean(const stochastic::System& sys, const std::string& scheme, bool raw,
                               const VecX& x0, const Eigen::Vector2d& o_pt, EnsembleOptions o) {
  o.scheme_options.raw_drift = raw;
  o.observe_dim = 1;
  o.observe = [o_pt](double, const VecX& x, VecX& y) {
    y.resize(1);
    y(0) = stochastic::hyperbolic_cosh_distance(Eigen::Vector2d(x(0), x(1)), o_pt);
  };
  return stochastic::run_ensemble(sys, *stochastic::make_scheme(scheme), x0, o);
}

Result check_SL(const Context& ctx) {
  Checks c;
  std::mt19937_64 rng(ctx.seed);

  // ---------------------------------------------------------- (1) identity
  {
    const int reps = 60;  // per dimension, n = 2 and 3: 120 random points
    auto worst = Extremum::max("generator identity residual");
    auto ito_gap_min = Extremum::min("Itô reading gap", 1e300);
    auto kappa = Extremum::max("cond(mu)");
    int count = 0;
    for (int n : {2, 3}) {
      for (int r = 0; r < reps; ++r) {
        auto g = geometry::RandomMetric::sample(n, rng);
        VecX q = geometry::random_point(n, rng);
        kappa.add(spd_cond(g(q)));
        MatX e = geometry::random_frame(g, q, rng);
        auto f = RandomFunction::sample(n, rng);
        VecX x = geometry::frame_join<double>(q, e);
        auto F = [&](const auto& y) {
          return f(Vec<typename std::decay_t<decltype(y)>::Scalar>(y.head(n)));
        };
        double lhs = 0, ito = 0;
        for (int i = 0; i < n; ++i) {
          auto Li = [&](const auto& y) { return geometry::canonical_horizontal_field(g, y, i); };
          auto LiF = [&](const auto& y) { return apply_field(Li, F, y); };
          lhs += 0.5 * apply_field(Li, LiF, x);
        }
        // Itô reading: only the second-order part ½ Σ e_iᵀ Hess f e_i.
        MatX H = ad::jacobian([&](const auto& p) { return ad::gradient(f, p); }, q);
        for (int i = 0; i < n; ++i) ito += 0.5 * e.col(i).dot(H * e.col(i));
        const double rhs = 0.5 * geometry::laplace_beltrami(g, f, q);
        const double scale = 1.0 + std::abs(rhs) + 0.5 * max_abs(H);
        worst.add(std::abs(lhs - rhs) / scale);
        ito_gap_min.add(std::abs(ito - rhs) / scale);
        ++count;
      }
    }
    // Both sides are exact derivatives (AD) evaluated in double through a
    // metric inverse (Christoffel symbols, Laplace–Beltrami): they differ by
    // rounding of a solve of size n ≤ 3 with the measured condition κ(μ):
    // algebraic(3, κ_max), relative to the scale below.
    const tol::Tol t_gen = tol::algebraic(3, kappa);
    c.evidence("generator identity", Method::other_formula, worst, t_gen,
               std::to_string(count) +
                   " random (metric, point, frame, test function) with n = 2, 3; ½ΣL_iL_i(f∘ρ) by "
                   "nested AD "
                   "through canonical_horizontal_field against ½Δf by laplace_beltrami; max "
                   "|difference| / "
                   "(1 + |½Δf| + ½max|Hess f|)");
    // The Itô reading must miss by two decades more than the tolerance.
    c.power("generator: Itô reading rejected", ito_gap_min, 100.0 * t_gen.value,
            "min over the sampled points of |½Σ e_iᵀ Hess f e_i − ½Δf| (relative): the Itô reading "
            "½μ^{ij}∂_ij f drops the first-order part; threshold 100 x the identity's tolerance");
  }

  // ---------------------------------------------------------- (2) S²
  // The System is the one `nhdiff simulate sphere` runs
  // (stochastic::sphere_frame_system, called by mechanics::sphere_simulation).
  const long paths = ctx.quick ? 20000 : 200000;
  const int n_fine = 40;
  const double t = 0.5, z0 = 0.5;
  const double k = kK;
  const auto heun = stochastic::make_scheme("euler-heun");
  {
    const stochastic::System sys = stochastic::sphere_frame_system();
    const VecX x0 =
        stochastic::sphere_frame_state(Eigen::Vector3d(std::sqrt(1 - z0 * z0), 0.0, z0), 0.37);
    const EnsembleOptions o = frame_options(ctx.seed ^ 0x5151, paths, n_fine, t);
    CoupledMember fine{sys, *heun, x0}, coarse{sys, *heun, x0, 2};
    fine.integral_dim = 1;  // chart switches of the fine path
    fine.integral = [](double, double, const VecX& before, const stochastic::Increment&,
                       const VecX& after,
                       VecX& acc) { acc(0) += before(6) != after(6) ? 1.0 : 0.0; };
    const auto obs = [](double, const std::vector<VecX>& x, const std::vector<VecX>& a, VecX& y) {
      const double zf = stochastic::sphere_frame_embed(x[0])(2),
                   zc = stochastic::sphere_frame_embed(x[1])(2);
      y.resize(7);
      y << zf, zf * zf, zc - zf, zc * zc - zf * zf, zc, zc * zc, a[0](0);
    };
    const EnsembleResult run = stochastic::run_coupled_ensemble({fine, coarse}, obs, 7, o);
    const double ez = z0 * std::exp(-t);
    const double ez2 = 1.0 / 3.0 + (z0 * z0 - 1.0 / 3.0) * std::exp(-3 * t);
    const double b1 = bias_budget(run, 2), b2 = bias_budget(run, 3);
    // The sphere System never stops a path (no domain, chart switching);
    // a non-finite state would: the count is reported and must be 0.
    const long lost = paths - static_cast<long>(run.survivors[0]);
    std::string common =
        std::to_string(paths) + " paths, " + std::to_string(n_fine) +
        " Euler–Heun steps (h = " + fmt_num(t / n_fine) + ") to t = " + fmt_num(t) +
        ", z0 = " + fmt_num(z0) +
        "; the System is the simulate code path (stochastic::sphere_frame_system, run by "
        "`nhdiff simulate sphere`), driven by run_coupled_ensemble with a coarsen-2 member on the "
        "same Brownian path for the bias budget |Δ|+3se(Δ); " +
        fmt_num(run.mean(0, 6)) + " chart switches per path; " + std::to_string(lost) +
        " paths lost";
    c.guard("S2 no path lost", lost == 0,
            std::to_string(lost) + " paths lost (the sphere System never stops one)");
    c.evidence_stat("S2 E z_t", Method::monte_carlo, lost == 0 ? run.mean(0, 0) : std::nan(""), ez,
                    run.stderr_(0, 0), k, b1, common + "; at 2h: " + fmt_num(run.mean(0, 4), 6));
    c.evidence_stat("S2 E z_t^2", Method::monte_carlo, run.mean(0, 1), ez2, run.stderr_(0, 1), k,
                    b2, "same paths; at 2h: " + fmt_num(run.mean(0, 5), 6));
    const double tol1 = k * run.stderr_(0, 0) + b1;
    const double tol2 = k * run.stderr_(0, 1) + b2;
    // The alternatives: the same System's library variants, same seed (the
    // same Brownian increments, path by path).
    FrameSystemOptions flipped;
    flipped.connection = FrameConnection::flipped;
    flipped.reorthonormalize = false;
    auto fl = sphere_moments(stochastic::sphere_frame_system(flipped), "euler-heun", false, x0, o);
    power_alt(c, "S2 sign-flipped connection E z_t^2", fl.mean(0, 1), ez2, tol2, kPowerFactor,
              "Heun with +Γ̃(e_i)e in place of −Γ̃(e_i)e (frames leave F), same noise");
    FrameSystemOptions plain;
    plain.reorthonormalize = false;
    auto ito =
        sphere_moments(stochastic::sphere_frame_system(plain), "euler-maruyama", true, x0, o);
    info_alt(c, "S2 Itô reading E z_t^2", ito.mean(0, 1), ez2, tol2,
             "Euler–Maruyama (Itô reading), no re-orthonormalisation, same noise");
    FrameSystemOptions nocon;
    nocon.connection = FrameConnection::none;
    auto nc = sphere_moments(stochastic::sphere_frame_system(nocon), "euler-heun", false, x0, o);
    info_alt(
        c, "S2 no connection E z_t", nc.mean(0, 0), ez, tol1,
        "connection term dropped but frames re-orthonormalised, same noise. Expected NOT to be "
        "rejected: in 2-d conformal charts μ^{jk}Γ^i_jk = 0, so the base process of any "
        "re-orthonormalised frame process with frame-independent Itô drift has generator ½Δ");
  }

  // ---------------------------------------------------------- (3) H²
  {
    const Eigen::Vector2d q0(0.3, 1.5), o_pt(0.0, 1.0);
    const stochastic::System sys = stochastic::hyperbolic_frame_system();
    const VecX x0 = stochastic::hyperbolic_frame_state(q0, 0.37);
    const EnsembleOptions o = frame_options(ctx.seed ^ 0x4848, paths, n_fine, t);
    CoupledMember fine{sys, *heun, x0}, coarse{sys, *heun, x0, 2};
    const auto obs = [o_pt](double, const std::vector<VecX>& x, const std::vector<VecX>&, VecX& y) {
      const double cf =
          stochastic::hyperbolic_cosh_distance(Eigen::Vector2d(x[0](0), x[0](1)), o_pt);
      const double cc =
          stochastic::hyperbolic_cosh_distance(Eigen::Vector2d(x[1](0), x[1](1)), o_pt);
      y.resize(4);
      y << cf, cc - cf, cc, cf * cf;
    };
    const EnsembleResult run = stochastic::run_coupled_ensemble({fine, coarse}, obs, 4, o);
    const double expect = std::exp(t) * stochastic::hyperbolic_cosh_distance(q0, o_pt);
    // Paths stopped (y ≤ 0 at a step of either member; the exact process
    // never gets there) enter the budget: survivors' E f² + k se as the
    // upper value of E f² (f = cosh d; the stopped paths' f is not observed).
    const long stopped = paths - static_cast<long>(run.survivors[0]);
    const SurvivalBias drop =
        survival_bias(stopped, paths, run.mean(0, 3) + k * run.stderr_(0, 3), k);
    const double b = bias_budget(run, 1) + drop.bound;
    c.evidence_stat(
        "H2 E cosh d(o,X_t)", Method::monte_carlo, run.mean(0, 0), expect, run.stderr_(0, 0), k, b,
        std::to_string(paths) + " paths, " + std::to_string(n_fine) +
            " Euler–Heun steps to t = " + fmt_num(t) +
            " in the half-plane from (0.3, 1.5), o = (0, 1), stochastic::hyperbolic_frame_system "
            "on "
            "run_coupled_ensemble (coarsen-2 member for the bias |Δ|+3se(Δ)); " +
            std::to_string(stopped) + " paths stopped; " + drop.text() +
            " with E f² ≤ survivors' mean of cosh² d + 4 se; at 2h: " + fmt_num(run.mean(0, 2), 6));
    const double tol = k * run.stderr_(0, 0) + b;
    FrameSystemOptions plain;
    plain.reorthonormalize = false;
    auto ito = hyperbolic_mean(stochastic::hyperbolic_frame_system(plain), "euler-maruyama", true,
                               x0, o_pt, o);
    power_alt(c, "H2 Itô reading", ito.mean(0, 0), expect, tol, kPowerFactor,
              "Euler–Maruyama (Itô reading), no re-orthonormalisation, same noise");
    FrameSystemOptions flipped;
    flipped.connection = FrameConnection::flipped;
    flipped.reorthonormalize = false;
    auto fl = hyperbolic_mean(stochastic::hyperbolic_frame_system(flipped), "euler-heun", false, x0,
                              o_pt, o);
    power_alt(c, "H2 sign-flipped connection", fl.mean(0, 0), expect, tol, kPowerFactor,
              "Heun with +Γ̃(e_i)e, same noise");
  }
  c.printed_as("generator identity");
  c.printed_as("S2 E z_t");
  c.printed_as("H2 E cosh d(o,X_t)");
  return c.result(std::string(ctx.quick ? "quick" : "full") + " mode, seed " +
                  std::to_string(ctx.seed) +
                  "; k-sigma rule k = 4 (tol::kSigma) plus measured bias budget");
}

}  // namespace

void register_frame_claims(Registry& r) {
  r.add_check("e:SL", Kind::statistical, check_SL, __FILE__);
}

}  // namespace nhdiff::verify::sg
