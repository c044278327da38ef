// Claim e:SL — Eells–Elworthy–Malliavin Brownian motion on the frame bundle.
//  (1) generator identity ½ Σ L_i L_i (f∘ρ) = ½ Δf ∘ ρ at random frames on
//      random metrics (n = 2, 3), by nested AD through the geometry layer's
//      canonical_horizontal_field and laplace_beltrami;
//  (2) simulation on the unit S² (stereographic atlas, chart switching):
//      E z_t = z₀ e^{−t}, E z_t² = ⅓ + (z₀² − ⅓) e^{−3t}  (z, z² − ⅓ are
//      eigenfunctions of ½Δ with eigenvalues −1, −3);
//  (3) simulation on the hyperbolic half-plane: E cosh d(o, X_t) =
//      e^t cosh d(o, X₀)  (½Δ cosh d = cosh d when K = −1).
#include <cmath>
#include <random>

#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/stochastic/frame_bm.hpp"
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
    std::normal_distribution<double> N01;
    RandomFunction f;
    f.n = n;
    for (int m = 0; m < 3; ++m) {
      f.k.push_back(geometry::random_vector(n, rng));
      f.a.push_back(N01(rng));
      f.phi.push_back(N01(rng));
    }
    f.b = geometry::random_vector(n, rng);
    MatX A = MatX::NullaryExpr(n, n, [&]() { return N01(rng); });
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

struct MomentRun {
  Running fine1{"fine moment 1"}, fine2{"fine moment 2"}, coarse1{"coarse moment 1"},
      coarse2{"coarse moment 2"}, diff1{"coupled difference 1"}, diff2{"coupled difference 2"};
  long switches = 0, stopped = 0;
  Extremum max_defect = Extremum::max("frame defect per step");
};

/// Brownian motion on S² from z0 for time t with n_fine steps; the coarse
/// run (n_fine/2 steps) uses the sums of pairs of the same increments.
MomentRun run_sphere(std::uint64_t seed, long paths, int n_fine, double t, double z0,
                     stochastic::FrameScheme scheme, bool reorth) {
  MomentRun out;
  const double h = t / n_fine;
  const double sh = std::sqrt(h);
  stochastic::SphereBMOptions opt;
  opt.scheme = scheme;
  opt.reorthonormalize = reorth;
  const Eigen::Vector3d X0(std::sqrt(1 - z0 * z0), 0.0, z0);
  for (long p = 0; p < paths; ++p) {
    PathNormals rn(seed, static_cast<std::uint64_t>(p));
    auto sf = stochastic::sphere_bm_start(X0, 0.37);
    auto sc = sf;
    double w[4];
    for (int s = 0; s < n_fine; s += 2) {
      rn.draw(static_cast<std::uint64_t>(s), w, 4);
      stochastic::sphere_bm_step(sf, sh * w[0], sh * w[1], opt);
      stochastic::sphere_bm_step(sf, sh * w[2], sh * w[3], opt);
      stochastic::sphere_bm_step(sc, sh * (w[0] + w[2]), sh * (w[1] + w[3]), opt);
    }
    const Eigen::Vector3d Xf = stochastic::sphere_bm_embed(sf);
    const Eigen::Vector3d Xc = stochastic::sphere_bm_embed(sc);
    // Without re-orthonormalisation the state may leave S²'s frame bundle;
    // the embedding still lies on S², only the law is wrong.
    const double zf = Xf(2), zc = Xc(2);
    out.fine1.add(zf);
    out.fine2.add(zf * zf);
    out.coarse1.add(zc);
    out.coarse2.add(zc * zc);
    out.diff1.add(zc - zf);
    out.diff2.add(zc * zc - zf * zf);
    out.switches += sf.switches;
    out.max_defect.add(sf.max_defect);
  }
  return out;
}

MomentRun run_hyperbolic(std::uint64_t seed, long paths, int n_fine, double t,
                         const Eigen::Vector2d& q0, const Eigen::Vector2d& o,
                         stochastic::FrameScheme scheme, bool reorth) {
  MomentRun out;
  const double h = t / n_fine;
  const double sh = std::sqrt(h);
  for (long p = 0; p < paths; ++p) {
    PathNormals rn(seed, static_cast<std::uint64_t>(p));
    auto sf = stochastic::hyperbolic_bm_start(q0, 0.37);
    auto sc = sf;
    double w[4];
    for (int s = 0; s < n_fine; s += 2) {
      rn.draw(static_cast<std::uint64_t>(s), w, 4);
      stochastic::hyperbolic_bm_step(sf, sh * w[0], sh * w[1], scheme, reorth);
      stochastic::hyperbolic_bm_step(sf, sh * w[2], sh * w[3], scheme, reorth);
      stochastic::hyperbolic_bm_step(sc, sh * (w[0] + w[2]), sh * (w[1] + w[3]), scheme, reorth);
    }
    if (sf.stopped || sc.stopped) {
      ++out.stopped;
      continue;
    }
    const double cf = stochastic::hyperbolic_cosh_distance(Eigen::Vector2d(sf.x.q), o);
    const double cc = stochastic::hyperbolic_cosh_distance(Eigen::Vector2d(sc.x.q), o);
    out.fine1.add(cf);
    out.coarse1.add(cc);
    out.diff1.add(cc - cf);
    out.max_defect.add(sf.max_defect);
  }
  return out;
}

/// Bias budget of a weak-order-1 scheme measured on coupled runs at h and
/// h/2: the bias at h/2 is ≈ (estimate at h) − (estimate at h/2); budget =
/// |Δ| + 3 se(Δ).
double bias_budget(const Running& diff) { return std::abs(diff.mean) + 3.0 * diff.se(); }

Result check_SL(const Context& ctx) {
  std::vector<Sub> subs;
  std::mt19937_64 rng(ctx.seed);

  // ---------------------------------------------------------- (1) identity
  {
    const int reps = 60;  // per dimension, n = 2 and 3: 120 random points
    auto worst = Extremum::max("generator identity residual");
    auto ito_gap_min = Extremum::min("Itô reading gap", 1e300);
    int count = 0;
    for (int n : {2, 3}) {
      for (int r = 0; r < reps; ++r) {
        auto g = geometry::RandomMetric::sample(n, rng);
        VecX q = geometry::random_point(n, rng);
        MatX e = geometry::random_frame(g, q, rng);
        auto f = RandomFunction::sample(n, rng);
        VecX x = geometry::frame_join<double>(q, e);
        auto F = [&](const auto& y) { return f(Vec<typename std::decay_t<decltype(y)>::Scalar>(y.head(n))); };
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
    // Both sides are exact derivatives (AD) evaluated in double; they differ
    // by rounding of O(10³) flops on O(1) numbers through a metric inverse of
    // condition ≤ ~20: a few 1e-14 relative.  Tolerance 1e-11 relative.
    subs.push_back(identity_sub(
        "generator identity", worst, 1e-11,
        std::to_string(count) +
            " random (metric, point, frame, test function) with n = 2, 3; max |½ΣL_iL_i(f∘ρ) − ½Δf| / "
            "(1 + |½Δf| + ½max|Hess f|) = " + fmt_num(worst) +
            " (rounding; tolerance 1e-11 relative = ~5e4 ulp)"));
    subs.push_back(power_sub("power (generator: Itô reading)", ito_gap_min, 0.0, 1e-11, 100.0,
                             "min over the sampled points of |½Σ e_iᵀ Hess f e_i − ½Δf| (relative): the Itô "
                             "reading ½μ^{ij}∂_ij f drops the first-order part"));
  }

  // ---------------------------------------------------------- (2) S²
  const long paths = ctx.quick ? 20000 : 200000;
  const int n_fine = 40;
  const double t = 0.5, z0 = 0.5;
  const double k = 4.0;
  {
    auto run = run_sphere(ctx.seed ^ 0x5151, paths, n_fine, t, z0, stochastic::FrameScheme::heun, true);
    const double ez = z0 * std::exp(-t);
    const double ez2 = 1.0 / 3.0 + (z0 * z0 - 1.0 / 3.0) * std::exp(-3 * t);
    const double b1 = bias_budget(run.diff1), b2 = bias_budget(run.diff2);
    std::string common = std::to_string(paths) + " paths, " + std::to_string(n_fine) +
                         " Heun steps (h = " + fmt_num(t / n_fine) + ") to t = " + fmt_num(t) +
                         ", z0 = " + fmt_num(z0) + ", coupled run at 2h gives the bias budget |Δ|+3se(Δ); " +
                         fmt_num(double(run.switches) / double(paths)) +
                         " chart switches per path; max frame defect per step before re-orthonormalisation " +
                         fmt_num(run.max_defect);
    subs.push_back(stat_sub("S2 E z_t", run.fine1.mean, ez, run.fine1.se(), k, b1,
                            common + "; at 2h: " + fmt_num(run.coarse1.mean, 6)));
    subs.push_back(stat_sub("S2 E z_t^2", run.fine2.mean, ez2, run.fine2.se(), k, b2,
                            "same paths; at 2h: " + fmt_num(run.coarse2.mean, 6)));
    const double tol1 = k * run.fine1.se() + b1;
    const double tol2 = k * run.fine2.se() + b2;
    auto fl = run_sphere(ctx.seed ^ 0x5151, paths, n_fine, t, z0, stochastic::FrameScheme::flipped_connection, false);
    subs.push_back(power_sub("power S2 sign-flipped connection E z_t^2", fl.fine2.mean, ez2, tol2, 3.0,
                             "Heun with +Γ̃(e_i)e in place of −Γ̃(e_i)e (frames leave F), same noise"));
    auto ito = run_sphere(ctx.seed ^ 0x5151, paths, n_fine, t, z0, stochastic::FrameScheme::ito_euler, false);
    subs.push_back(power_sub("info S2 Itô reading E z_t^2", ito.fine2.mean, ez2, tol2, 3.0,
                             "Euler–Maruyama (Itô reading), no re-orthonormalisation, same noise"));
    auto nc = run_sphere(ctx.seed ^ 0x5151, paths, n_fine, t, z0, stochastic::FrameScheme::no_connection, true);
    subs.push_back(power_sub("info S2 no connection E z_t", nc.fine1.mean, ez, tol1, 3.0,
                             "connection term dropped but frames re-orthonormalised, same noise. Expected NOT to be "
                             "rejected: in 2-d conformal charts μ^{jk}Γ^i_jk = 0, so the base process of any "
                             "re-orthonormalised frame process with frame-independent Itô drift has generator ½Δ"));
  }

  // ---------------------------------------------------------- (3) H²
  {
    const Eigen::Vector2d q0(0.3, 1.5), o(0.0, 1.0);
    auto run = run_hyperbolic(ctx.seed ^ 0x4848, paths, n_fine, t, q0, o, stochastic::FrameScheme::heun, true);
    const double expect = std::exp(t) * stochastic::hyperbolic_cosh_distance(q0, o);
    const double b = bias_budget(run.diff1);
    subs.push_back(stat_sub(
        "H2 E cosh d(o,X_t)", run.fine1.mean, expect, run.fine1.se(), k, b,
        std::to_string(paths) + " paths, " + std::to_string(n_fine) + " Heun steps to t = " + fmt_num(t) +
            " in the half-plane from (0.3, 1.5), o = (0, 1); " + std::to_string(run.stopped) +
            " paths stopped; at 2h: " + fmt_num(run.coarse1.mean, 6) + "; max frame defect " +
            fmt_num(run.max_defect)));
    const double tol = k * run.fine1.se() + b;
    auto ito = run_hyperbolic(ctx.seed ^ 0x4848, paths, n_fine, t, q0, o, stochastic::FrameScheme::ito_euler, false);
    subs.push_back(power_sub("power H2 Itô reading", ito.fine1.mean, expect, tol, 3.0,
                             "Euler–Maruyama (Itô reading), no re-orthonormalisation, same noise"));
    auto fl = run_hyperbolic(ctx.seed ^ 0x4848, paths, n_fine, t, q0, o, stochastic::FrameScheme::flipped_connection, false);
    subs.push_back(power_sub("power H2 sign-flipped connection", fl.fine1.mean, expect, tol, 3.0,
                             "Heun with +Γ̃(e_i)e, same noise"));
  }
  return combine(subs, std::string(ctx.quick ? "quick" : "full") + " mode, seed " +
                           std::to_string(ctx.seed) + "; k-sigma rule k = 4 plus measured bias budget");
}

}  // namespace

void register_frame_claims(Registry& r) { r.add_check("e:SL", Kind::statistical, check_SL, __FILE__); }

}  // namespace nhdiff::verify::sg
