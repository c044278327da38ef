// Checks of the claims owned by the geometry layer: hv_dec,
// prop_Omega_formula, sigma_volume here; sasaki_metric in
// claims_geometry_sasaki.cpp; e:hor-om-coord in claims_geometry_frame.cpp.
#include <cmath>

#include "claims_geometry_common.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/geometry/parallel_transport.hpp"
#include "nhdiff/geometry/tangent_bundle.hpp"

namespace nhdiff::verify {

void register_geometry_sasaki_claim(Registry& r);
void register_geometry_frame_claim(Registry& r);

namespace {
using namespace nhdiff::geometry;
using geo::kEps;

// Algebraic identities among O(1) quantities built with μ⁻¹ (condition
// number κ(μ) ≤ 20 on RandomMetric, checked below) from sums of at most n³
// products, n ≤ 6: rounding ≤ n³·κ·ε ≈ 216·20·2.2e-16 ≈ 1e-12 relative to
// the scale (1 + max |entry|).
constexpr double kAlgTol = 1e-12;

using geo::cond;

// ---------------------------------------------------------------- hv_dec
Result check_hv_dec(const Context& ctx) {
  auto rng = ctx.rng();
  const int N = geo::n_points(ctx);
  OdeOptions opt;
  opt.abs_tol = 1e-12;
  opt.rel_tol = 1e-12;
  // Global error of the controlled RKF78 run over t ∈ [0, 1] (≤ ~50 steps,
  // each with local error ≤ tol·(1+|x|)): bounded by 100·tol (safety factor
  // 100) relative to the scale, plus rounding of the O(n³) right-hand side.
  const double ode_tol = 100 * opt.abs_tol + 1e-12;
  auto alg = Extremum::max("projector/kernel identity residual");
  auto ode_pt = Extremum::max("ODE parallel transport residual");
  auto ode_flow_q = Extremum::max("base curve residual");
  auto metric_pres = Extremum::max("mu(v,w) conservation residual");
  auto kmax = Extremum::max("cond(mu)");
  for (int i = 0; i < N; ++i) {
    const int n = geo::sample_dim(i);
    geo::TQPoint p = geo::sample_tq(n, rng);
    const auto& g = p.g;
    kmax.add(cond(g(p.q)));
    VecX A = random_vector(n, rng), B = random_vector(n, rng), w = random_vector(n, rng);
    VecX X = join<double>(A, B);
    HVSplit<double> hv = hv_dec(g, p.q, p.v, X);
    MatX Ph = horizontal_projector(g, p.q, p.v), Pv = vertical_projector(g, p.q, p.v);
    MatX I = MatX::Identity(2 * n, 2 * n);
    const double sc = geo::scale_of(Ph);
    auto upd = [&](double r) { alg.add(r / sc); };
    upd(max_abs(hv.hor + hv.ver - X));
    upd(max_abs(Ph * Ph - Ph));
    upd(max_abs(Pv * Pv - Pv));
    upd(max_abs(Ph + Pv - I));
    upd(max_abs(Ph * X - hv.hor));
    upd(max_abs(Pv * X - hv.ver));
    upd(max_abs(tangent_projection(hv.ver)));                 // Ver ⊂ ker Tτ
    upd(max_abs(tangent_projection(hv.hor) - A));           // Tτ hor = Tτ X
    upd(max_abs(Pv * vertical_lift(w) - vertical_lift(w)));  // ker Tτ ⊂ Ver
    upd(max_abs(connector(g, p.q, p.v, hv.hor)));             // K kills Hor
    upd(max_abs(connector(g, p.q, p.v, vertical_lift(w)) - w));

    // Parallel transport along c(t) = q + tA' + ½t²Z by the ODE horiz_cond,
    // against the flow of the horizontal part of hv_dec applied to
    // (ċ(t), arbitrary vertical junk) — which must not depend on the junk.
    VecX A1 = 0.5 * A, Z = 0.5 * random_vector(n, rng), J1 = random_vector(n, rng),
         J2 = random_vector(n, rng);
    VecX q0 = p.q;
    auto curve = [q0, A1, Z](const auto& t) {
      using S = std::decay_t<decltype(t)>;
      Vec<S> c(q0.size());
      for (int k = 0; k < q0.size(); ++k) c(k) = q0(k) + t * A1(k) + 0.5 * t * t * Z(k);
      return c;
    };
    MatX V0(n, 2);
    V0.col(0) = p.v;
    V0.col(1) = w;
    MatX V1 = parallel_transport(g, curve, 0.0, 1.0, V0, opt);
    auto flow = [&](double t, const VecX& x) {
      VecX qq = x.head(n), vv = x.segment(n, n), ww = x.segment(2 * n, n);
      VecX cd = curve_velocity(curve, t);
      VecX h1 = hv_dec(g, qq, vv, join<double>(cd, std::sin(3 * t) * J1)).hor;
      VecX h2 = hv_dec(g, qq, ww, join<double>(cd, std::cos(2 * t) * J2)).hor;
      VecX dx(3 * n);
      dx << h1.head(n), h1.tail(n), h2.tail(n);
      return dx;
    };
    VecX x0(3 * n);
    x0 << p.q, p.v, w;
    VecX x1 = integrate_ode(flow, x0, 0.0, 1.0, opt);
    const double s1 = 1.0 + max_abs(V1);
    ode_flow_q.add(max_abs(x1.head(n) - curve(1.0)) / s1);
    ode_pt.add(max_abs(x1.segment(n, n) - V1.col(0)) / s1);
    ode_pt.add(max_abs(x1.segment(2 * n, n) - V1.col(1)) / s1);
    // Metric compatibility along the transport: μ(v, w) is conserved.
    MatX mu0 = g(p.q), mu1 = g(curve(1.0));
    const VecX v1 = V1.col(0), w1 = V1.col(1);
    const double ip_sc = 1.0 + std::abs(p.v.dot(mu0 * p.v)) + std::abs(w.dot(mu0 * w));
    metric_pres.add(std::abs(v1.dot(mu1 * w1) - p.v.dot(mu0 * w)) / ip_sc);
    metric_pres.add(std::abs(v1.dot(mu1 * v1) - p.v.dot(mu0 * p.v)) / ip_sc);
  }
  std::vector<geo::SubCheck> subs = {
      {"projector/kernel identities", alg, kAlgTol},
      {"flow of hv_dec hor part vs ODE parallel transport (v, w)", ode_pt, ode_tol},
      {"base curve of that flow", ode_flow_q, ode_tol},
      {"mu(v,w) conserved by ODE transport", metric_pres, ode_tol},
      {"cond(mu) within the bound the tolerance assumes", kmax, geo::kCondBound, true}};
  return geo::combine(
      subs,
      fmt::format("{} seeded points (seed {}), RandomMetric in dims 2..6 (max cond {:.3g}); "
                  "P_hor^2=P_hor, P_ver^2=P_ver, P_hor+P_ver=1, Ver=ker Ttau, K(hor)=0, "
                  "K(vl w)=w; then v, w transported along a quadratic curve over [0,1] by "
                  "horiz_cond (RKF78, abs=rel=1e-12) vs the flow of the hv_dec horizontal part "
                  "with t-dependent vertical junk added.",
                  N, ctx.seed, kmax.value()),
      "Tolerances: algebraic = n^3 kappa eps with n<=6, kappa<=20 (1e-12, relative to "
      "1+max|P|); ODE = 100 x requested tolerance (safety factor 100 for the global error "
      "of <= ~50 controlled steps) + 1e-12 rounding.");
}

// ------------------------------------------------------ prop_Omega_formula
Result check_omega(const Context& ctx) {
  auto rng = ctx.rng();
  const int N = geo::n_points(ctx);
  auto r_expr = Extremum::max("Omega_expression(X,Y) residual");
  auto r_dtheta = Extremum::max("-d(theta) residual");
  auto r_formula = Extremum::max("(A,B,C,D) formula residual");
  auto r_basis = Extremum::max("Omega_expression basis residual");
  auto kmax = Extremum::max("cond(mu)");
  for (int i = 0; i < N; ++i) {
    const int n = geo::sample_dim(i);
    geo::TQPoint p = geo::sample_tq(n, rng);
    const auto& g = p.g;
    kmax.add(cond(g(p.q)));
    MatX W = riemannian_omega(g, p.q, p.v);
    MatX Wd = omega_by_exterior_derivative(g, p.q, p.v);
    const double sc = geo::scale_of(W);
    r_dtheta.add(max_abs(W - Wd) / sc);
    VecX X = random_vector(2 * n, rng), Y = random_vector(2 * n, rng);
    const double e_expr = omega_expression(g, p.q, p.v, X, Y);
    const double e_coord = X.dot(W * Y);
    // `formula` written out literally with X = (A, B), Y = (C, D).
    VecX A = X.head(n), B = X.tail(n), C = Y.head(n), D = Y.tail(n);
    Tensor3<double> dmu = metric_derivatives(g, p.q);  // dmu(j,i,k) = ∂_j μ_ik
    MatX mu = g(p.q);
    double e_form = 0;
    for (int ii = 0; ii < n; ++ii)
      for (int j = 0; j < n; ++j) {
        double c = 0;
        for (int k = 0; k < n; ++k) c += dmu(j, ii, k) * p.v(k);
        e_form += c * (A(ii) * C(j) - A(j) * C(ii)) + mu(ii, j) * (A(ii) * D(j) - C(ii) * B(j));
      }
    const double s2 = sc * (1.0 + max_abs(X)) * (1.0 + max_abs(Y));
    r_expr.add(std::abs(e_expr - e_coord) / s2);
    r_formula.add(std::abs(e_form - e_coord) / s2);
    // Omega_expression on coordinate basis vectors rebuilds the whole matrix.
    MatX We(2 * n, 2 * n);
    for (int a = 0; a < 2 * n; ++a)
      for (int b = 0; b < 2 * n; ++b)
        We(a, b) = omega_expression(g, p.q, p.v, VecX(VecX::Unit(2 * n, a)),
                                    VecX(VecX::Unit(2 * n, b)));
    r_basis.add(max_abs(We - W) / sc);
  }
  std::vector<geo::SubCheck> subs = {
      {"Omega_expression(X,Y) vs riemannian_omega", r_expr, kAlgTol},
      {"Omega_expression on basis vs riemannian_omega matrix", r_basis, kAlgTol},
      {"formula (A,B,C,D) vs riemannian_omega", r_formula, kAlgTol},
      {"riemannian_omega vs -d(theta) by AD", r_dtheta, kAlgTol},
      {"cond(mu) within the bound the tolerance assumes", kmax, geo::kCondBound, true}};
  return geo::combine(
      subs,
      fmt::format("{} seeded points (seed {}), RandomMetric in dims 2..6 (max cond {:.3g}), "
                  "random X, Y in T(TQ); Omega = -d theta, wedge and d without 1/2.",
                  N, ctx.seed, kmax.value()),
      "Tolerance n^3 kappa eps (n<=6, kappa<=20) = 1e-12 relative to "
      "(1+max|Omega|)(1+|X|)(1+|Y|).");
}

// ------------------------------------------------------------ sigma_volume
Result check_sigma_volume(const Context& ctx) {
  auto rng = ctx.rng();
  const int N = geo::n_points(ctx);
  auto r_sd_pf = Extremum::max("sqrt det sigma vs Pf residual");
  auto r_pf_det = Extremum::max("Pf vs det mu residual");
  auto min_pf = Extremum::min("Pf/det mu", 1e300);
  auto max_offdiag = Extremum::max("off-diagonal block of sigma");
  auto max_qq_dev = Extremum::max("qq block of sigma minus mu");
  for (int i = 0; i < N; ++i) {
    const int n = geo::sample_dim(i);
    geo::TQPoint p = geo::sample_tq(n, rng);
    const auto& g = p.g;
    MatX sig = sasaki_metric(g, p.q, p.v);
    MatX mu = g(p.q);
    const double sd = std::sqrt(sig.determinant());
    const double pf = liouville_volume_density(g, p.q, p.v);  // Ω^n/n! coefficient
    const double dm = mu.determinant();
    Eigen::SelfAdjointEigenSolver<MatX> es(sig, Eigen::EigenvaluesOnly);
    const double ks = max_coeff(es.eigenvalues()) / min_coeff(es.eigenvalues());
    // Relative error of an LU determinant / Pfaffian of a 2n×2n matrix is
    // ≲ 2n·κ·ε; the residual below is divided by that factor.
    const double norm = 2.0 * n * ks;
    r_sd_pf.add(std::abs(sd - pf) / std::abs(dm) / norm);
    r_pf_det.add(std::abs(pf - dm) / std::abs(dm) / norm);
    min_pf.add(pf / dm);
    // The paper's proof asserts σ(∂q^i, ∂q̇^j) = 0 and σ(∂q^i, ∂q^j) = μ_ij
    // in coordinates: record how far from true that is.
    max_offdiag.add(max_abs(sig.bottomLeftCorner(n, n)));
    max_qq_dev.add(max_abs(sig.topLeftCorner(n, n) - mu));
  }
  // Orientation: Ω^m/m! must be a positive multiple of the σ-volume in the
  // symplectic ordering; a sign error shows as pf/det μ = −1.
  const double orient = std::abs(min_of({0.0, min_pf}));
  std::vector<geo::SubCheck> subs = {
      {"sqrt det sigma vs Pf(Omega) in symplectic ordering (rel. / (2n cond sigma))", r_sd_pf,
       16 * kEps},
      {"Pf(Omega) vs det mu (rel. / (2n cond sigma))", r_pf_det, 16 * kEps},
      {"orientation: negative Pf/det mu", orient, 16 * kEps}};
  return geo::combine(
      subs,
      fmt::format("{} seeded points (seed {}), RandomMetric in dims 2..6, v ~ N(0, I); "
                  "sigma built from T tau and K (sasaki_metric), Omega^m/m! coefficient on "
                  "dq1^dv1^...^dqm^dvm = Pfaffian of Omega in that ordering. The statement "
                  "holds, but the paper's proof is wrong in coordinates: it uses "
                  "sigma(dq^i, dqdot^j) = 0 and sigma(dq^i, dq^j) = mu_ij, whereas the "
                  "off-diagonal block is mu Gamma~ (max |entry| {:.3g} here) and the qq block "
                  "is mu + Gamma~^T mu Gamma~ (max deviation from mu {:.3g}); "
                  "det sigma = det(mu)^2 still holds because sigma = T^T diag(mu, mu) T with "
                  "T = [[I, 0], [Gamma~, I]] unimodular.",
                  N, ctx.seed, max_offdiag.value(), max_qq_dev.value()),
      "Tolerance 16 eps on the relative error divided by 2n cond(sigma) (LU determinant and "
      "Parlett-Reid Pfaffian backward error).");
}

}  // namespace

void register_geometry_claims(Registry& r) {
  r.add_check("hv_dec", Kind::identity, check_hv_dec, __FILE__);
  r.add_check("prop_Omega_formula", Kind::identity, check_omega, __FILE__);
  r.add_check("sigma_volume", Kind::identity, check_sigma_volume, __FILE__);
  register_geometry_sasaki_claim(r);
  register_geometry_frame_claim(r);
}

}  // namespace nhdiff::verify
