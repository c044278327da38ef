// Checks of the claims owned by the geometry layer: hv_dec,
// prop_Omega_formula, sigma_volume here; sasaki_metric in
// claims_geometry_sasaki.cpp; e:hor-om-coord in claims_geometry_frame.cpp.
#include <cmath>

#include "claims_geometry_common.hpp"
#include "nhdiff/geometry/parallel_transport.hpp"
#include "nhdiff/geometry/tangent_bundle.hpp"
#include "nhdiff/verify/aggregate.hpp"

namespace nhdiff::verify {

void register_geometry_sasaki_claim(Registry& r);
void register_geometry_frame_claim(Registry& r);

namespace {
using namespace nhdiff::geometry;

using geo::cond;

// Finite-difference step of the Koszul route (a parameter of the
// independent computation, not a tolerance): central differences of μ with
// h = 1e-4 have truncation ~|∂³μ| h²/6 ≈ 1e-9 and rounding |μ|ε/h ≈ 2e-12.
constexpr double kFdStep = 1e-4;

// ---------------------------------------------------------------- hv_dec
Result check_hv_dec(const Context& ctx) {
  auto rng = ctx.rng();
  const int N = geo::n_points(ctx);
  OdeOptions opt;
  opt.abs_tol = geo::kOdeStepTol;
  opt.rel_tol = geo::kOdeStepTol;
  auto alg = Extremum::max("projector/kernel identity residual");
  auto ode_pt = Extremum::max("ODE parallel transport residual");
  auto ode_flow_q = Extremum::max("base curve residual");
  auto metric_pres = Extremum::max("mu(v,w) conservation residual");
  auto fd_res = Extremum::max("hv_dec/K vs Koszul finite differences (normalised)");
  auto fd_change = Extremum::max("measured truncation of the mu differences");
  auto mu_scale = Extremum::max("max |mu|");
  auto miss_flip = Extremum::min("sign-flipped K vs Koszul (normalised)");
  auto miss_first = Extremum::min("first-kind Christoffel K vs Koszul (normalised)");
  auto kmax = Extremum::max("cond(mu)");
  auto steps = Extremum::max("RKF78 steps (upper bound) of one sample's two solves");
  for (int i = 0; i < N; ++i) {
    const int n = geo::sample_dim(i);
    geo::TQPoint p = geo::sample_tq(n, rng);
    const auto& g = p.g;
    const MatX mu_q = g(p.q);
    kmax.add(cond(mu_q));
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
    upd(max_abs(tangent_projection(hv.ver)));                // Ver ⊂ ker Tτ
    upd(max_abs(tangent_projection(hv.hor) - A));            // Tτ hor = Tτ X
    upd(max_abs(Pv * vertical_lift(w) - vertical_lift(w)));  // ker Tτ ⊂ Ver
    upd(max_abs(connector(g, p.q, p.v, hv.hor)));            // K kills Hor
    upd(max_abs(connector(g, p.q, p.v, vertical_lift(w)) - w));

    // Independent route: the Levi-Civita connector from the Koszul formula
    // with ∂μ by central differences of the metric's values (no AD, no
    // christoffel()): K(A, B) = B + Γ̃(v, A), hor = (A, −Γ̃(v, A)),
    // ver = (0, B + Γ̃(v, A)).  Residuals are divided by the amplification of
    // an error in ∂μ (koszul_amplification), so that they are errors of ∂μ.
    double change = 0;
    const VecX Gfd = geo::koszul_fd_contract(g, p.q, p.v, A, kFdStep, change);
    const double amp = geo::koszul_amplification(mu_q, p.v, A);
    fd_change.add(change);
    mu_scale.add(max_abs(mu_q));
    const VecX K_lib = connector(g, p.q, p.v, X), K_fd = B + Gfd;
    fd_res.add(max_of({max_abs(K_lib - K_fd), max_abs(VecX(VecX(hv.hor.tail(n)) + Gfd)),
                       max_abs(VecX(VecX(hv.ver.tail(n)) - K_fd))}) /
               amp);
    // Plausible mistakes the route rejects: the sign of Γ flipped in K, and
    // the Christoffel symbols of the first kind (μ⁻¹ not applied).
    const VecX Gamma_lib = K_lib - B;
    miss_flip.add(max_abs(VecX(B - Gamma_lib - K_fd)) / amp);
    miss_first.add(max_abs(VecX(B + mu_q * Gamma_lib - K_fd)) / amp);

    // Parallel transport along c(t) = q + tA' + ½t²Z by the ODE horiz_cond,
    // against the flow of the horizontal part of hv_dec applied to
    // (ċ(t), arbitrary vertical junk) — which must not depend on the junk.
    VecX A1 = 0.5 * A, Z = 0.5 * random_vector(n, rng), J1 = random_vector(n, rng),
         J2 = random_vector(n, rng);
    VecX q0 = p.q;
    long curve_calls = 0, flow_calls = 0;
    long* cc = &curve_calls;
    auto curve = [q0, A1, Z, cc](const auto& t) {
      using S = std::decay_t<decltype(t)>;
      ++*cc;
      Vec<S> c(q0.size());
      for (int k = 0; k < q0.size(); ++k) c(k) = q0(k) + t * A1(k) + 0.5 * t * t * Z(k);
      return c;
    };
    MatX V0(n, 2);
    V0.col(0) = p.v;
    V0.col(1) = w;
    MatX V1 = parallel_transport(g, curve, 0.0, 1.0, V0, opt);
    const long pt_calls = curve_calls;
    auto flow = [&](double t, const VecX& x) {
      ++flow_calls;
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
    // Each right-hand side of horiz_cond (parallel_transport) evaluates the
    // curve twice (c(t) and its velocity by AD), and RKF78 evaluates 13
    // stages per attempted step: (calls/2)/13 counts the attempted steps,
    // an upper bound of the accepted ones; the flow's evaluations are
    // counted directly.
    steps.add((0.5 * static_cast<double>(pt_calls) + static_cast<double>(flow_calls)) /
              geo::kRkf78Stages);
    const double s1 = 1.0 + max_abs(V1);
    ode_flow_q.add(max_abs(VecX(x1.head(n) - curve(1.0))) / s1);
    ode_pt.add(max_abs(VecX(x1.segment(n, n) - V1.col(0))) / s1);
    ode_pt.add(max_abs(VecX(x1.segment(2 * n, n) - V1.col(1))) / s1);
    // Metric compatibility along the transport: μ(v, w) is conserved.
    MatX mu0 = g(p.q), mu1 = g(curve(1.0));
    const VecX v1 = V1.col(0), w1 = V1.col(1);
    const double ip_sc = 1.0 + std::abs(p.v.dot(mu0 * p.v)) + std::abs(w.dot(mu0 * w));
    metric_pres.add(std::abs(v1.dot(mu1 * w1) - p.v.dot(mu0 * w)) / ip_sc);
    metric_pres.add(std::abs(v1.dot(mu1 * v1) - p.v.dot(mu0 * p.v)) / ip_sc);
  }
  // Tolerances.  Projector/kernel identities: entries of products of
  // matrices with at most 2n ≤ 12 terms, each rounded once, relative to the
  // scale 1 + max|P|: rounding(n³ = 216) is a generous count of the
  // operations.  Finite differences: the error of ∂μ is at most the
  // measured truncation (∂μ(h) vs ∂μ(2h), the largest over the samples)
  // plus rounding |μ|ε/h, i.e. finite_difference(2, h, D, |μ|) with D h² =
  // that truncation.  ODE: two controlled RKF78 solves (per-step tolerance
  // 1e-12 relative to 1 + |x|) whose errors add at most linearly over the
  // counted steps (an upper bound, the largest over the samples).
  const tol::Tol t_alg = tol::rounding(216.0);
  const double D = double(fd_change) / (kFdStep * kFdStep);
  const tol::Tol t_fd = tol::finite_difference(2, kFdStep, D, mu_scale);
  const tol::Tol t_ode = tol::ode(opt.abs_tol, steps);
  Checks c;
  c.evidence("hv_dec and K vs the Koszul formula by finite differences of mu",
             Method::finite_differences, fd_res, t_fd,
             "K(A,B), the vertical and horizontal parts of hv_dec against B + Gamma~(v,A) with "
             "Gamma^k_ij = 1/2 mu^kl (d_i mu_jl + d_j mu_il - d_l mu_ij), d mu by central "
             "differences (h = 1e-4) of the metric's values; residual divided by the amplification "
             "1.5 |mu^-1| n^2 |v| |A| (an error of d mu)");
  c.evidence("flow of hv_dec hor part vs ODE parallel transport (v, w)", Method::ode, ode_pt, t_ode,
             "the library's horiz_cond ODE (parallel_transport) against integrate_ode of the "
             "horizontal part of hv_dec(c', junk): the slot and sign of Gamma in hv_dec; both use "
             "christoffel(), whose values the finite-difference sub-check tests");
  c.consistency("base curve of that flow", ode_flow_q, t_ode,
                "the base curve of the flow against c(1) in closed form: it holds for any "
                "connection (the horizontal lift projects to the curve by construction)");
  c.evidence("mu(v,w) conserved by ODE transport", Method::ode, metric_pres, t_ode,
             "metric compatibility of the connection whose transport the library integrates");
  c.consistency("projector/kernel identities", alg, t_alg,
                "P_hor^2 = P_hor, P_ver^2 = P_ver, P_hor + P_ver = I, Ver = ker T tau, K(hor) = 0, "
                "K(vl w) = w: all built from the same Gamma~ (P_ver = [[0,0],[Gamma~, I]], P_hor = "
                "[[I,0],[-Gamma~,0]]), so they hold by construction");
  c.power("sign-flipped K rejected", miss_flip, t_fd,
          "min over the points of |B - Gamma~(v,A) - K_fd| (normalised) must exceed the "
          "finite-difference tolerance");
  c.power("first-kind Christoffel symbols (mu^-1 not applied) rejected", miss_first, t_fd,
          "min over the points of |B + mu Gamma~(v,A) - K_fd| (normalised)");
  c.info("conditioning", fmt::format("max cond(mu) {:.3g}; max measured truncation of d mu {:.3g}; "
                                     "at most {:.3g} RKF78 steps per sample (counted)",
                                     kmax.value(), fd_change.value(), steps.value()));
  c.printed_as("hv_dec and K vs the Koszul formula by finite differences of mu");
  return c.result(fmt::format(
      "{} seeded points (seed {}), RandomMetric in dims 2..6; v, w transported along a quadratic "
      "curve over [0,1] by horiz_cond (RKF78, abs = rel = 1e-12) vs the flow of the hv_dec "
      "horizontal part with t-dependent vertical junk added.",
      N, ctx.seed));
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
        We(a, b) =
            omega_expression(g, p.q, p.v, VecX(VecX::Unit(2 * n, a)), VecX(VecX::Unit(2 * n, b)));
    r_basis.add(max_abs(We - W) / sc);
  }
  // Tolerances.  Omega_expression goes through the connector, i.e. the
  // Christoffel symbols (a solve with μ of measured condition κ):
  // algebraic(n = 6, κ_max).  −dθ by AD and the literal formula are sums of
  // at most 2n² = 72 products of the entries, no solve: rounding(72).  All
  // relative to the scales in the detail.
  const tol::Tol t_conn = tol::algebraic(geo::kMaxDim, kmax);
  const tol::Tol t_sum = tol::rounding(2.0 * geo::kMaxDim * geo::kMaxDim);
  Checks c;
  c.evidence(
      "Omega_expression(X,Y) vs riemannian_omega", Method::other_formula, r_expr, t_conn,
      "mu(T tau X, KY) - mu(T tau Y, KX) through the connector (Christoffel symbols) against "
      "the coordinate matrix built from d mu; relative to (1+max|Omega|)(1+|X|)(1+|Y|)");
  c.evidence("Omega_expression on basis vs riemannian_omega matrix", Method::other_formula, r_basis,
             t_conn, "the same two routes on all coordinate basis pairs; relative to 1+max|Omega|");
  c.evidence("riemannian_omega vs -d(theta) by AD", Method::other_formula, r_dtheta, t_sum,
             "exterior derivative of the Liouville form theta = mu_ij qdot^j dq^i by AD; relative "
             "to 1+max|Omega|");
  c.consistency("formula (A,B,C,D) vs riemannian_omega", r_formula, t_sum,
                "the check writes out the same coordinate formula that riemannian_omega codes");
  c.info("conditioning", fmt::format("max cond(mu) {:.3g}", kmax.value()));
  c.printed_as("Omega_expression(X,Y) vs riemannian_omega");
  return c.result(
      fmt::format("{} seeded points (seed {}), RandomMetric in dims 2..6, random X, Y "
                  "in T(TQ); Omega = -d theta, wedge and d without 1/2.",
                  N, ctx.seed));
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
  auto miss_cometric = Extremum::max("sqrt det sigma' vs Pf, vertical block mu^-1");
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
    // Power (issue 22 item 5): the same construction with the cometric μ⁻¹
    // in the vertical block, σ' = Tᵀ diag(μ, μ⁻¹) T with T = [[I, 0], [Γ̃, I]]
    // read off σ (its lower-left block is μΓ̃): √det σ' = 1 ≠ det μ.
    {
      const MatX Gt = mu.ldlt().solve(MatX(sig.bottomLeftCorner(n, n)));
      MatX T = MatX::Identity(2 * n, 2 * n);
      T.bottomLeftCorner(n, n) = Gt;
      MatX D = MatX::Zero(2 * n, 2 * n);
      D.topLeftCorner(n, n) = mu;
      D.bottomRightCorner(n, n) = mu.inverse();
      const MatX sig_wrong = T.transpose() * D * T;
      miss_cometric.add(std::abs(std::sqrt(sig_wrong.determinant()) - pf) / std::abs(dm) / norm);
    }
    max_offdiag.add(max_abs(sig.bottomLeftCorner(n, n)));
    max_qq_dev.add(max_abs(sig.topLeftCorner(n, n) - mu));
  }
  // Orientation: Ω^m/m! must be a positive multiple of the σ-volume in the
  // symplectic ordering; a sign error shows as pf/det μ = −1.
  const double orient = std::abs(min_of({0.0, min_pf}));
  // Tolerance: the relative error of an LU determinant / Parlett–Reid
  // Pfaffian of a 2n×2n matrix is ≲ 2n·κ(σ)·ε; residuals are divided by
  // 2n·κ(σ) of their own sample, so the bound is rounding of one
  // operation (safety 10 for the constant of the bound).
  const tol::Tol t_det = tol::rounding(1.0);
  Checks c;
  c.evidence(
      "sqrt det sigma vs Pf(Omega) in symplectic ordering", Method::other_formula, r_sd_pf, t_det,
      "det of the Sasaki matrix (built from T tau and K) by LU against the Pfaffian of Omega "
      "(built from d mu); relative error divided by 2n cond(sigma)");
  c.evidence(
      "Pf(Omega) vs det mu", Method::other_formula, r_pf_det, t_det,
      "Pfaffian by skew elimination against the LU determinant of mu; relative error divided "
      "by 2n cond(sigma)");
  c.evidence("orientation: negative Pf/det mu", Method::other_formula, orient, t_det,
             "Pf/det mu must be +1: a sign error of the ordering shows as -1");
  c.power("vertical block mu^-1 (the cometric) instead of mu rejected", miss_cometric,
          1e3 * t_det.value,
          "largest relative miss over the points, required > 10^3 x the tolerance: with the "
          "cometric, det sigma' = 1 for every metric");
  c.info(
      "structural",
      "det sigma = det(mu)^2 holds for any connection term Gamma~ (T is unimodular) and Pf(Omega) "
      "= det mu for any d mu term, so this claim cannot detect a mistake in K or in Omega's d mu "
      "part (hv_dec, sasaki_metric and prop_Omega_formula do); it detects a wrong vertical "
      "block, a wrong ordering or orientation");
  c.info(
      "proof in coordinates",
      fmt::format("off-diagonal block mu Gamma~ max |entry| {:.3g}, qq block minus mu max {:.3g}",
                  max_offdiag.value(), max_qq_dev.value()));
  c.printed_as("sqrt det sigma vs Pf(Omega) in symplectic ordering");
  return c.result(
      fmt::format("{} seeded points (seed {}), RandomMetric in dims 2..6, v ~ N(0, I); "
                  "sigma built from T tau and K (sasaki_metric), Omega^m/m! coefficient on "
                  "dq1^dv1^...^dqm^dvm = Pfaffian of Omega in that ordering. The statement "
                  "holds, but the paper's proof is wrong in coordinates: it uses "
                  "sigma(dq^i, dqdot^j) = 0 and sigma(dq^i, dq^j) = mu_ij, whereas the "
                  "off-diagonal block is mu Gamma~ (max |entry| {:.3g} here) and the qq block "
                  "is mu + Gamma~^T mu Gamma~ (max deviation from mu {:.3g}); "
                  "det sigma = det(mu)^2 still holds because sigma = T^T diag(mu, mu) T with "
                  "T = [[I, 0], [Gamma~, I]] unimodular.",
                  N, ctx.seed, max_offdiag.value(), max_qq_dev.value()));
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
