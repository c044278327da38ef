// Checks of the Section 4 claims on constrained Brownian motion of a
// general non-holonomic system: `e:nabla-nh`, `cor:nh-diff`,
// `prop:Gamma-nh`, `e:equ`, `e:Pi-Pi`.  Test systems: random non-constant,
// non-diagonal metrics on R^n (n = 3, 4) with k = n − 2 or 1 random
// non-integrable constraint forms.
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/mechanics/constrained_diffusion.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/sampling.hpp"

namespace nhdiff::verify {
namespace {

using geometry::RandomMetric;
using namespace nhdiff::mechanics;

/// k one-forms α_a = dq^{n−k+a} − Σ_{j<n−k} c_aj sin(κ_aj·q + φ_aj) dq^j:
/// full rank everywhere (identity block), not integrable for generic c.
struct RandomForms {
  int n = 0, k = 0;
  MatX c, phi;
  std::vector<VecX> kappa;
  int dim() const { return n; }
  int rank_codim() const { return k; }
  static RandomForms sample(int n, int k, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> ph(0, 6.283185307179586);
    RandomForms f;
    f.n = n;
    f.k = k;
    f.c.resize(k, n - k);
    f.phi.resize(k, n - k);
    for (int a = 0; a < k; ++a)
      for (int j = 0; j < n - k; ++j) {
        f.c(a, j) = 0.8 * sampling::normal(rng);
        f.phi(a, j) = ph(rng);
        VecX kk = sampling::normal_vector(rng, n);
        f.kappa.push_back(kk);
      }
    return f;
  }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    using std::sin;
    Mat<S> a = Mat<S>::Zero(k, n);
    for (int r = 0; r < k; ++r) {
      a(r, n - k + r) = S(1.0);
      for (int j = 0; j < n - k; ++j) {
        const VecX& kk = kappa[static_cast<size_t>(r) * (n - k) + j];
        S arg = S(phi(r, j));
        for (int l = 0; l < n; ++l) arg += kk(l) * q(l);
        a(r, j) = -c(r, j) * sin(arg);
      }
    }
    return a;
  }
};

/// Smooth test function f(q) = Σ_i a_i sin(b_i·q + c_i).
struct TestFunction {
  std::vector<VecX> b;
  VecX a, c;
  static TestFunction sample(int n, std::mt19937_64& rng) {
    TestFunction f;
    f.a.resize(3);
    f.c.resize(3);
    for (int i = 0; i < 3; ++i) {
      f.a(i) = sampling::normal(rng);
      f.c(i) = sampling::normal(rng);
      VecX bb = 0.8 * sampling::normal_vector(rng, n);
      f.b.push_back(bb);
    }
    return f;
  }
  template <class S>
  S operator()(const Vec<S>& q) const {
    using std::sin;
    S s(0.0);
    for (int i = 0; i < 3; ++i) s += a(i) * sin(b[i].dot(q.template cast<S>()) + c(i));
    return s;
  }
};

struct Sample {
  RandomMetric g;
  RandomForms alpha;
  VecX q;
};

Sample draw(std::mt19937_64& rng, int idx) {
  const int n = idx % 2 ? 4 : 3;
  const int k = idx % 4 == 3 ? 2 : 1;
  Sample s{RandomMetric::sample(n, rng), RandomForms::sample(n, k, rng), VecX(n)};
  s.q = sampling::normal_vector(rng, n);
  return s;
}

MatX random_rotation(int n, std::mt19937_64& rng) { return geometry::random_orthogonal(n, rng); }

// ---- e:nabla-nh ------------------------------------------------------------
Result check_nabla_nh(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int N = 100;
  auto res = Extremum::max("|nabla^nh_X Y - Pi nabla_X Y|");
  auto res_in_D = Extremum::max("|alpha(nabla^nh_X Y)|");
  for (int t = 0; t < N; ++t) {
    Sample s = draw(rng, t);
    auto X = geometry::RandomVectorField::sample(s.g.dim(), rng);
    auto Z = geometry::RandomVectorField::sample(s.g.dim(), rng);
    auto Y = [&](const auto& p) {  // a section of D
      using S = typename std::decay_t<decltype(p)>::Scalar;
      return Vec<S>(orthogonal_projection(s.g, s.alpha, p) * Vec<S>(Z(p)));
    };
    auto Xf = [&](const auto& p) { return X(p); };
    VecX lhs = nonholonomic_connection(s.g, s.alpha, Xf, Y, s.q);
    VecX rhs = orthogonal_projection(s.g, s.alpha, s.q) *
               geometry::covariant_derivative(s.g, Xf, Y, s.q);
    const double scale = 1 + geometry::covariant_derivative(s.g, Xf, Y, s.q).norm();
    res.add((lhs - rhs).norm() / scale);
    res_in_D.add((s.alpha(s.q) * lhs).norm() / scale);
  }
  // Both sides are sums of O(10²) products of O(1) AD quantities: rounding
  // stays below 1e-13 relative; 1e-11 leaves a factor 100 for conditioning
  // of the Gram-matrix inverse in Π (its condition number is O(10)).
  const double tol = 1e-11;
  std::ostringstream os;
  os << N << " random (μ, D, X, Y=ΠZ) in dims 3–4 with 1–2 constraints, seed " << ctx.seed
     << "; max |∇^nh_X Y − Π∇_X Y|/(1+|∇_X Y|) = " << res
     << ", max |α(∇^nh_X Y)| (stays in D) = " << res_in_D << "; tolerance 1e-11 (rounding)";
  return identity_result(max_of({res, res_in_D}), tol, os.str());
}

// ---- prop:Gamma-nh (identity part) and cor:nh-diff ------------------------
struct GeneratorForms {
  double paper_R1, paper_R2, hessian, frame_bundle, nh_hessian, naive;
};

/// The generator of constrained BM at s.q on f in all its forms.
GeneratorForms generator_forms(const Sample& s, const TestFunction& f, std::mt19937_64& rng) {
  const int n = s.g.dim();
  MatX R1 = MatX::Identity(n, n), R2 = random_rotation(n, rng);
  GeneratorForms out{};
  out.paper_R1 = constrained_generator_paper(s.g, s.alpha, f, s.q, R1);
  out.paper_R2 = constrained_generator_paper(s.g, s.alpha, f, s.q, R2);
  MatX u = orthonormal_frame_field(s.g, s.q, R2);
  out.hessian = constrained_generator_hessian(s.g, s.alpha, f, s.q, u);
  MatX e = geometry::random_frame(s.g, s.q, rng);
  out.frame_bundle =
      constrained_generator_frame_bundle(s.g, s.alpha, f, geometry::frame_join<double>(s.q, e));
  // ½ Σ_a Hess^nh f(u_a, u_a) with u_a an orthonormal frame field of D:
  // Gram–Schmidt of Π∂_1, …, Π∂_r (r = n − k).
  const int r = n - s.alpha.rank_codim();
  auto ua = [&](const auto& p, int a) {
    using S = typename std::decay_t<decltype(p)>::Scalar;
    using std::sqrt;
    Mat<S> P = orthogonal_projection(s.g, s.alpha, p);
    Mat<S> mu = geometry::metric_matrix(s.g, p);
    Mat<S> U = P.leftCols(r);
    for (int i = 0; i < r; ++i) {
      for (int j = 0; j < i; ++j) U.col(i) -= Vec<S>(U.col(j)).dot(mu * Vec<S>(U.col(i))) * U.col(j);
      U.col(i) /= sqrt(Vec<S>(U.col(i)).dot(mu * Vec<S>(U.col(i))));
    }
    return Vec<S>(U.col(a));
  };
  double nh = 0;
  for (int a = 0; a < r; ++a) {
    auto field = [&](const auto& p) { return ua(p, a); };
    auto uf = [&](const auto& p) {
      return field(p).dot(ad::gradient([&](const auto& z) { return f(z); }, p));
    };
    VecX u0 = field(s.q);
    VecX df = ad::gradient([&](const auto& z) { return f(z); }, s.q);
    VecX nab = nonholonomic_connection(s.g, s.alpha, field, field, s.q);
    nh += 0.5 * (u0.dot(ad::gradient(uf, s.q)) - nab.dot(df));
  }
  out.nh_hessian = nh;
  // A wrong alternative for the power test: the same second-order part
  // without the first-order correction −½ΣΠ∇_{Πu_i}u_i.
  double naive = 0;
  for (int i = 0; i < n; ++i) {
    auto Pu = [&](const auto& p) {
      using S = typename std::decay_t<decltype(p)>::Scalar;
      Mat<S> uu = orthonormal_frame_field(s.g, p, R1);
      return Vec<S>(orthogonal_projection(s.g, s.alpha, p) * Vec<S>(uu.col(i)));
    };
    auto Puf = [&](const auto& p) {
      return Pu(p).dot(ad::gradient([&](const auto& z) { return f(z); }, p));
    };
    naive += 0.5 * Pu(s.q).dot(ad::gradient(Puf, s.q));
  }
  out.naive = naive;
  return out;
}

Result check_cor_nh_diff(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int N = 100;
  auto res = Extremum::max("nh Hessian vs Hessian form residual");
  for (int t = 0; t < N; ++t) {
    Sample s = draw(rng, t);
    TestFunction f = TestFunction::sample(s.g.dim(), rng);
    GeneratorForms gf = generator_forms(s, f, rng);
    res.add(std::abs(gf.nh_hessian - gf.hessian) / (1 + std::abs(gf.hessian)));
  }
  // Third-order AD through Π's inverse Gram matrix: rounding ~1e-13
  // relative; 1e-10 allows the O(100) conditioning of nested derivatives.
  std::ostringstream os;
  os << N << " random (μ, D, f) in dims 3–4, seed " << ctx.seed
     << ": generator of constrained BM vs ½Σ_a Hess^nh f(u_a,u_a) (u_a orthonormal frame field "
        "of D), purely second order w.r.t. ∇^nh; max rel difference "
     << res << "; tolerance 1e-10 (rounding of third-order AD)";
  return identity_result(res, 1e-10, os.str());
}

// Frame-bundle Monte Carlo for prop:Gamma-nh.
//
// y(t) = (f(ρΓ_t) − f(q) − Z_t)/t with Z a mean-zero control variate, at
// t = T/4, T/2, T, on a coarse (h) and a fine (h/2) Heun discretisation of
// the same Brownian path.  E y(t) = A f + a t + b h + …: Richardson in t,
// R = 2y(T/4) − y(T/2), removes a t; the fine path halves b h.
struct McOut {
  double estimate, se;        // R on the fine path
  double t_bias, t_bias_se;   // mean of [2y(T/2) − y(T)] − R, fine path
  double h_bias, h_bias_se;   // mean of R_coarse − R_fine
};

McOut frame_bundle_monte_carlo(const Sample& s, const TestFunction& f, const MatX& e0, double T,
                               int steps, int paths, std::uint64_t seed, FiniteCheck& fin) {
  const int n = s.g.dim();
  VecX x0 = geometry::frame_join<double>(s.q, e0);
  auto fields = [&](const VecX& x) {
    geometry::Frame<double> fr = geometry::frame_split(x);
    MatX P = orthogonal_projection(s.g, s.alpha, fr.q);
    Tensor3<double> G = geometry::christoffel(s.g, fr.q);
    MatX F(x.size(), n);
    for (int i = 0; i < n; ++i) {
      VecX w = P * fr.e.col(i);
      MatX de = -(geometry::contract_first(G, w) * fr.e);
      F.col(i) = geometry::frame_join<double>(w, de);
    }
    return F;
  };
  const MatX F0 = fields(x0);
  // Control variate with mean zero: the Stratonovich–Taylor terms of
  // f(ρΓ_t) − f(q) up to second order, Σ L_i f W_i + ½ Σ_ij L_iL_j f (W_iW_j − δ_ij t)
  // + ½ Σ_{i<j} [L_i, L_j] f · 2·Area_ij, all coefficients at x₀ (L_i = Π_F L_i,
  // f∘ρ), leaving a remainder of variance O(t³).
  VecX df0 = ad::gradient([&](const auto& z) { return f(z); }, s.q);
  VecX c0 = F0.topRows(n).transpose() * df0;
  const MatX LL = constrained_frame_second_derivatives(s.g, s.alpha, f, x0);
  auto control = [&](const VecX& W, const MatX& area, double t) {
    double z = c0.dot(W);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        z += 0.5 * LL(i, j) * (W(i) * W(j) - (i == j ? t : 0.0));
        if (i < j) z += (LL(i, j) - LL(j, i)) * area(i, j);
      }
    return z;
  };
  // The frame-bundle SDE δΓ = Σ_i Π_F L_i(Γ) ∘ δW^i (drift 0, Stratonovich,
  // general noise) as an engine System, fine (2·steps) and coarse (steps,
  // coarsen 2: the summed increments of the same path) Heun members.
  stochastic::System sys;
  sys.name = "constrained frame-bundle BM";
  sys.dim = static_cast<int>(x0.size());
  sys.noise_dim = n;
  sys.noise_class = stochastic::NoiseClass::general;
  sys.calculus = stochastic::Calculus::stratonovich;
  sys.drift = [](double, const VecX& x, VecX& out) { out = VecX::Zero(x.size()); };
  sys.noise = [&fields](double, const VecX& x, MatX& out) { out = fields(x); };
  const int fine = 2 * steps;
  const double f0 = f(s.q);
  const double t_lev[2] = {T / 4, T / 2};
  const double eps_t = 1e-9 * T;  // grid points are sums of equal steps: exact to rounding
  // Path integrals.  Fine member: acc = (W (n), Lévy area (n×n, column-major),
  // f(ρΓ_t) and the control z_t at t = T/4, T/2 (4 entries, recorded when
  // the step ending there is taken)).  Coarse member: f(ρΓ_t) at T/4, T/2.
  const int nW = n, nA = n * n, snap = nW + nA;
  auto fine_integral = [&, n, nW, snap](double t, double h, const VecX&,
                                        const stochastic::Increment& inc, const VecX& after,
                                        VecX& acc) {
    Eigen::Map<MatX> area(acc.data() + nW, n, n);
    const VecX W = acc.head(n);
    area += 0.5 * (W * inc.dW.transpose() - inc.dW * W.transpose());
    acc.head(n) += inc.dW;
    for (int lev = 0; lev < 2; ++lev)
      if (std::abs(t + h - t_lev[lev]) <= eps_t) {
        acc(snap + 2 * lev) = f(VecX(after.head(n)));
        acc(snap + 2 * lev + 1) = control(VecX(acc.head(n)), MatX(area), t_lev[lev]);
      }
  };
  auto coarse_integral = [&, n](double t, double h, const VecX&, const stochastic::Increment&,
                                const VecX& after, VecX& acc) {
    for (int lev = 0; lev < 2; ++lev)
      if (std::abs(t + h - t_lev[lev]) <= eps_t) acc(lev) = f(VecX(after.head(n)));
  };
  auto heun = stochastic::make_scheme("euler-heun");
  stochastic::CoupledMember mf{sys, *heun, x0}, mc{sys, *heun, x0, 2};
  mf.integral_dim = snap + 4;
  mf.integral = fine_integral;
  mc.integral_dim = 2;
  mc.integral = coarse_integral;
  stochastic::EnsembleOptions o;
  o.paths = paths;
  o.steps = fine;
  o.t_end = T;
  o.seed = seed;
  o.threads = 1;
  // y(t) = (f(ρΓ_t) − f(q) − z_t)/t at t = T/4, T/2, T (fine) and T/4, T/2
  // (coarse, same z); observables R_fine, [2y(T/2) − y(T)] − R_fine,
  // R_coarse − R_fine with R = 2y(T/4) − y(T/2).
  const auto observe = [&, n, nW, snap](double, const std::vector<VecX>& x,
                                        const std::vector<VecX>& a, VecX& y) {
    const VecX& af = a[0];
    const MatX area = Eigen::Map<const MatX>(af.data() + nW, n, n);
    const double zT = control(VecX(af.head(n)), area, T);
    double yf[3], yc[2];
    for (int lev = 0; lev < 2; ++lev) {
      yf[lev] = (af(snap + 2 * lev) - f0 - af(snap + 2 * lev + 1)) / t_lev[lev];
      yc[lev] = (a[1](lev) - f0 - af(snap + 2 * lev + 1)) / t_lev[lev];
    }
    yf[2] = (f(VecX(x[0].head(n))) - f0 - zT) / T;
    const double Rf = 2 * yf[0] - yf[1], Rf2 = 2 * yf[1] - yf[2], Rc = 2 * yc[0] - yc[1];
    y.resize(3);
    y << Rf, Rf2 - Rf, Rc - Rf;
  };
  const stochastic::EnsembleResult r = stochastic::run_coupled_ensemble({mf, mc}, observe, 3, o);
  McOut out{};
  out.estimate = fin.pass(r.mean(0, 0));
  out.se = fin.pass(r.stderr_(0, 0));
  out.t_bias = fin.pass(r.mean(0, 1));
  out.t_bias_se = fin.pass(r.stderr_(0, 1));
  out.h_bias = fin.pass(r.mean(0, 2));
  out.h_bias_se = fin.pass(r.stderr_(0, 2));
  if (r.survivors.back() != paths)
    out.estimate = fin.pass(std::numeric_limits<double>::quiet_NaN());
  return out;
}

Result check_gamma_nh(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int N = ctx.quick ? 40 : 100;
  auto r_frames = Extremum::max("paper form in two frames");
  auto r_hess = Extremum::max("paper form vs Hessian form");
  auto r_fb = Extremum::max("frame-bundle generator vs Hessian form");
  for (int t = 0; t < N; ++t) {
    Sample s = draw(rng, t);
    TestFunction f = TestFunction::sample(s.g.dim(), rng);
    GeneratorForms gf = generator_forms(s, f, rng);
    const double sc = 1 + std::abs(gf.hessian);
    r_frames.add(std::abs(gf.paper_R1 - gf.paper_R2) / sc);
    r_hess.add(std::abs(gf.paper_R1 - gf.hessian) / sc);
    r_fb.add(std::abs(gf.frame_bundle - gf.hessian) / sc);
  }
  const double tol_id = 1e-10;  // rounding of third-order AD (see cor:nh-diff)
  // Simulation on the frame bundle at one random system/point/frame.
  // Among 12 seeded candidates take the one where the first-order term
  // −½ΣΠ∇_{Πu_i}u_i is largest, so that the power test is sharp.
  Sample s = draw(rng, 1);
  TestFunction f = TestFunction::sample(s.g.dim(), rng);
  GeneratorForms gf = generator_forms(s, f, rng);
  for (int c = 0; c < 12; ++c) {
    Sample s2 = draw(rng, c);
    TestFunction f2 = TestFunction::sample(s2.g.dim(), rng);
    GeneratorForms g2 = generator_forms(s2, f2, rng);
    if (std::abs(g2.hessian - g2.naive) > std::abs(gf.hessian - gf.naive)) {
      s = s2;
      f = f2;
      gf = g2;
    }
  }
  MatX e0 = geometry::random_frame(s.g, s.q, rng);
  const int paths = ctx.quick ? 8000 : 40000;
  const double T = 0.04;
  const int steps = 8;
  FiniteCheck fin("Monte Carlo means and standard errors of A f");
  McOut mc = frame_bundle_monte_carlo(s, f, e0, T, steps, paths, ctx.seed ^ 0x5a5a, fin);
  // Bias budget, measured on the same paths: the Richardson remainder in t
  // is below the change of R between levels (T/4,T/2) and (T/2,T); the Heun
  // bias at h/2 is about R_coarse − R_fine (weak order 1).  Each gets two of
  // its own paired standard errors added.
  const double bias = std::abs(mc.t_bias) + 2 * mc.t_bias_se + std::abs(mc.h_bias) +
                      2 * mc.h_bias_se;
  const double k = 4.0;  // two-sided 4σ: false-failure probability 6e-5
  const double target = gf.hessian;
  Result r = statistical_result(mc.estimate, target, mc.se, k, bias, "");
  const double wrong_gap = std::abs(mc.estimate - gf.naive);
  // Power: the wrong alternative lies outside the acceptance band by ≥ 50 %.
  const bool power = wrong_gap > 1.5 * (k * mc.se + bias);
  std::ostringstream os;
  os << "identities at " << N << " random (μ, D, f, frame) in dims 3–4, seed " << ctx.seed
     << ": paper's form in two frames differ by " << r_frames << ", vs Hessian form " << r_hess
     << ", vs frame-bundle generator ½Σ(Π_F L_i)² " << r_fb << " (tolerance " << tol_id
     << "). Frame-bundle simulation (Stratonovich Heun on (q,e), T=" << T << ", " << steps
     << " and " << 2 * steps << " steps on the same Brownian paths, " << paths
     << " paths, mean-zero control variate from the Stratonovich–Taylor terms to second order "
        "incl. Lévy areas, Richardson in t): A f estimate "
     << mc.estimate << " ± " << mc.se << " vs A f = " << target << "; bias budget " << bias
     << " (t-remainder " << mc.t_bias << " ± " << mc.t_bias_se << ", h-bias " << mc.h_bias
     << " ± " << mc.h_bias_se << "); rule " << k << "σ + bias. Power: the form without "
     << "−½ΣΠ∇_{Πu_i}u_i gives " << gf.naive << ", off by " << wrong_gap
     << (power ? " (rejected)" : " (NOT rejected: power check failed)");
  r.detail = os.str();
  if (r_frames > tol_id || r_hess > tol_id || r_fb > tol_id || !power) r.verdict = Verdict::failed;
  return r;
}

// ---- e:equ ---------------------------------------------------------------
Result check_equ(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int N = 100;
  auto res = Extremum::max("|S^DF(u k, w) - S^DF(u, k w) k|");
  for (int t = 0; t < N; ++t) {
    Sample s = draw(rng, t);
    const int n = s.g.dim();
    MatX e = geometry::random_frame(s.g, s.q, rng);
    MatX k = geometry::random_orthogonal(n, rng);
    if (t % 2) k.col(0) *= -1;  // include reflections: K = O(d)
    VecX w = sampling::normal_vector(rng, n);
    VecX x = geometry::frame_join<double>(s.q, e);
    VecX xk = geometry::frame_join<double>(s.q, MatX(e * k));
    // S(u·k, w') and S(u, k w')·k, the latter pushed by the right action.
    VecX lhs = VecX::Zero(x.size()), rhs0 = VecX::Zero(x.size());
    VecX kw = k * w;
    for (int i = 0; i < n; ++i) {
      lhs += constrained_frame_field(s.g, s.alpha, xk, i) * w(i);
      rhs0 += constrained_frame_field(s.g, s.alpha, x, i) * kw(i);
    }
    geometry::Frame<double> d = geometry::frame_split(rhs0);
    VecX rhs = geometry::frame_join<double>(d.q, MatX(d.e * k));
    res.add((lhs - rhs).norm() / (1 + lhs.norm()));
  }
  std::ostringstream os;
  os << N << " random (μ, D, frame u, k ∈ O(d) incl. reflections, w) in dims 3–4, seed "
     << ctx.seed << ": max |S^DF(u·k, w) − S^DF(u, k w)·k| / (1+|S|) = " << res
     << "; tolerance 1e-12 (a few hundred ulp of O(1) sums)";
  return identity_result(res, 1e-12, os.str());
}

// ---- e:Pi-Pi ---------------------------------------------------------------
Result check_pi_pi(const Context& ctx) {
  std::mt19937_64 rng = ctx.rng();
  const int N = 100;
  auto res = Extremum::max("|Pi T rho xi - T rho Pi_F xi|");
  auto res_bad = Extremum::min("defect with Hor and Ver coupled", 1e300);
  for (int t = 0; t < N; ++t) {
    Sample s = draw(rng, t);
    const int n = s.g.dim();
    const int nv = n * (n - 1) / 2;
    MatX e = geometry::random_frame(s.g, s.q, rng);
    Tensor3<double> G = geometry::christoffel(s.g, s.q);
    MatX mu = geometry::metric_matrix(s.g, s.q);
    // Basis of T_uF in ambient coordinates: hl(∂_k), then vertical e·E_ab.
    MatX E(n + n * n, n + nv);
    for (int kk = 0; kk < n; ++kk)
      E.col(kk) = geometry::frame_horizontal_lift<double>(s.g, s.q, e, VecX::Unit(n, kk));
    int c = n;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b, ++c) {
        MatX Eab = MatX::Zero(n, n);
        Eab(a, b) = 1;
        Eab(b, a) = -1;
        E.col(c) = geometry::frame_join<double>(VecX::Zero(n), MatX(e * Eab));
      }
    // ν(ξ, η) = μ(Tρξ, Tρη) + ½ tr(ω(ξ)ᵀ ω(η)), ω(δq, δe) = e^{-1}(δe + Γ̃(δq)e),
    // evaluated from the ambient components (not from the basis' structure).
    auto omega = [&](const VecX& xi) {
      geometry::Frame<double> d = geometry::frame_split(xi);
      return MatX(e.inverse() * (d.e + geometry::contract_first(G, d.q) * e));
    };
    auto nu_gram = [&](double coupling) {
      MatX Ng(n + nv, n + nv);
      for (int i = 0; i < n + nv; ++i)
        for (int j = 0; j < n + nv; ++j) {
          VecX xi = E.col(i), eta = E.col(j);
          MatX wi = omega(xi), wj = omega(eta);
          Ng(i, j) = xi.head(n).dot(mu * eta.head(n)) + 0.5 * (wi.transpose() * wj).trace() +
                     coupling * (xi.head(n).sum() * wj(0, 1) + eta.head(n).sum() * wi(0, 1));
        }
      return Ng;
    };
    // DF = hl(D) ⊕ Ver in basis coordinates.
    MatX P = orthogonal_projection(s.g, s.alpha, s.q);
    const int r = n - s.alpha.rank_codim();
    Eigen::JacobiSVD<MatX> svd(P, Eigen::ComputeFullU);
    MatX B = MatX::Zero(n + nv, r + nv);
    B.topLeftCorner(n, r) = svd.matrixU().leftCols(r);  // basis of D = range Π
    B.bottomRightCorner(nv, nv).setIdentity();
    for (int variant = 0; variant < 2; ++variant) {
      MatX Ng = nu_gram(variant == 0 ? 0.0 : 0.3);
      MatX PF = B * (B.transpose() * Ng * B).inverse() * B.transpose() * Ng;
      VecX cvec = sampling::normal_vector(rng, n + nv);
      VecX xi = E * cvec, xiP = E * (PF * cvec);
      const double d = (P * xi.head(n) - xiP.head(n)).norm() / (1 + xi.head(n).norm());
      if (variant == 0)
        res.add(d);
      else
        res_bad.add(d);
    }
  }
  std::ostringstream os;
  os << N << " random (μ, D, frame u, ξ ∈ T_uF) in dims 3–4, seed " << ctx.seed
     << "; Π_F computed as the ν-orthogonal projection onto hl(D) ⊕ Ver by linear algebra, ν = "
        "μ∘Tρ + ½tr(ωᵀω) (ρ a Riemannian submersion, Hor ⊥ Ver): max |ΠTρξ − TρΠ_Fξ|/(1+|Tρξ|) = "
     << res << " (tolerance 1e-11: rounding of two small linear solves). With a ν coupling Hor "
               "and Ver (hypothesis violated) the identity fails: min defect "
     << res_bad;
  Result rr = identity_result(res, 1e-11, os.str());
  if (!(res_bad > 1e-4)) rr.verdict = Verdict::failed;  // power: the hypothesis matters
  return rr;
}

}  // namespace

void register_constrained_claims(Registry& r) {
  r.add_check("e:nabla-nh", Kind::identity, check_nabla_nh, __FILE__);
  r.add_check("cor:nh-diff", Kind::identity, check_cor_nh_diff, __FILE__);
  r.add_check("prop:Gamma-nh", Kind::statistical, check_gamma_nh, __FILE__);
  r.add_check("e:equ", Kind::identity, check_equ, __FILE__);
  r.add_check("e:Pi-Pi", Kind::identity, check_pi_pi, __FILE__);
}

}  // namespace nhdiff::verify
