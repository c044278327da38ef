// Check of `sasaki_metric`: the Sasaki metric σ built from Tτ and K, its
// coordinate block structure (off-diagonal block μΓ̃), properties (i)–(iii),
// and its Levi-Civita connection on horizontal/vertical lifts (Kowalski's
// formulas), with the Christoffel symbols of σ obtained by applying the
// generic machinery to SasakiMetric<M>.
#include <cmath>

#include "claims_geometry_common.hpp"
#include "nhdiff/geometry/tangent_bundle.hpp"
#include "nhdiff/verify/aggregate.hpp"

namespace nhdiff::verify {
namespace {
using namespace nhdiff::geometry;
// Finite-difference step of the Koszul route (a parameter, not a
// tolerance): truncation ~|∂³μ| h²/6 ≈ 1e-9, rounding |μ|ε/h ≈ 2e-12.
constexpr double kFdStep = 1e-4;

Result check_sasaki(const Context& ctx) {
  auto rng = ctx.rng();
  const int N = geo::n_points(ctx);
  auto r_block = Extremum::max("sasaki_metric block residual");
  auto r_def = Extremum::max("sigma definition residual");
  auto r_i = Extremum::max("(i) residual");
  auto r_ii = Extremum::max("(ii) residual");
  auto r_iii = Extremum::max("(iii) residual");
  auto r_hh = Extremum::max("nabla hh residual");
  auto r_hv = Extremum::max("nabla hv residual");
  auto r_vh = Extremum::max("nabla vh residual");
  auto r_vv = Extremum::max("nabla vv residual");
  auto min_off = Extremum::min("max-entry of the off-diagonal block", 1e300);
  auto kmax = Extremum::max("cond(sigma)");
  auto power = Extremum::min("sign-flipped Kowalski residual");
  auto fd_res = Extremum::max("sigma-complement of Ver vs Koszul lift (normalised)");
  auto fd_change = Extremum::max("measured truncation of the mu differences");
  auto mu_scale = Extremum::max("max |mu|");
  auto fd_miss = Extremum::min("sign-flipped off-diagonal block vs Koszul lift (normalised)");
  auto kmu = Extremum::max("cond(mu)");
  for (int it = 0; it < N; ++it) {
    const int n = geo::sample_dim(it);
    geo::TQPoint p = geo::sample_tq(n, rng);
    const RandomMetric& g = p.g;
    const VecX& q = p.q;
    const VecX& v = p.v;
    MatX mu = g(q);
    kmu.add(geo::cond(mu));
    Tensor3<double> G = christoffel(g, q);
    MatX Gt = contract_first(G, v);  // Γ̃^i_k = Γ^i_jk v^j
    MatX sig = sasaki_metric(g, q, v);
    const double sc = geo::scale_of(sig);
    // Explicit block form [[μ + Γ̃ᵀμΓ̃, Γ̃ᵀμ], [μΓ̃, μ]].
    MatX expl(2 * n, 2 * n);
    expl << mu + Gt.transpose() * mu * Gt, Gt.transpose() * mu, mu * Gt, mu;
    r_block.add(max_abs(sig - expl) / sc);
    min_off.add(max_abs(mu * Gt));
    // Definition σ(X,Y) = μ(TτX,TτY) + μ(KX,KY) through connector().
    VecX X = random_vector(2 * n, rng), Y = random_vector(2 * n, rng);
    VecX KX = connector(g, q, v, X), KY = connector(g, q, v, Y);
    const double sdef = VecX(X.head(n)).dot(mu * VecX(Y.head(n))) + KX.dot(mu * KY);
    const double s2 = sc * (1 + max_abs(X)) * (1 + max_abs(Y));
    r_def.add(std::abs(X.dot(sig * Y) - sdef) / s2);
    // (i) Tτ: (Hor, σ) → (TQ, μ) is an isometry; (ii) Hor ⊥σ Ver;
    // (iii) vl is an isometry onto Ver.
    VecX A = random_vector(n, rng), C = random_vector(n, rng), w = random_vector(n, rng),
         z = random_vector(n, rng);
    VecX hA = horizontal_lift(g, q, v, A), hC = horizontal_lift(g, q, v, C);
    VecX vw = vertical_lift(w), vz = vertical_lift(z);
    const double s3 = sc * (1 + max_abs(A) + max_abs(w)) * (1 + max_abs(C) + max_abs(z));
    r_i.add(std::abs(hA.dot(sig * hC) - A.dot(mu * C)) / s3);
    r_ii.add(std::abs(hA.dot(sig * vz)) / s3);
    r_ii.add(std::abs(vw.dot(sig * hC)) / s3);
    r_iii.add(std::abs(vw.dot(sig * vz) - w.dot(mu * z)) / s3);
    // Independent route for Hor ⊥σ Ver: the σ-orthogonal complement of
    // Ver = {(0, z)} solved from σ's blocks, (A, B) with σ_vq A + σ_vv B = 0,
    // against the horizontal lift (A, −Γ̃(v, A)) whose Γ̃ comes from the
    // Koszul formula with ∂μ by central differences (no AD, no christoffel()).
    double change = 0;
    const VecX Gfd = geo::koszul_fd_contract(g, q, v, A, kFdStep, change);
    const double amp = geo::koszul_amplification(mu, v, A);
    fd_change.add(change);
    mu_scale.add(max_abs(mu));
    const MatX svv = sig.bottomRightCorner(n, n), svq = sig.bottomLeftCorner(n, n);
    const VecX Bsig = -svv.ldlt().solve(VecX(svq * A));
    fd_res.add(max_abs(VecX(Bsig + Gfd)) / amp);
    fd_miss.add(max_abs(VecX(-Bsig + Gfd)) / amp);

    // Kowalski's formulas at u = (q, v), vector fields X, Y on Q.
    RandomVectorField Xf = RandomVectorField::sample(n, rng),
                      Yf = RandomVectorField::sample(n, rng);
    SasakiMetric<RandomMetric> S{g};
    auto hl = [&](const RandomVectorField& F) {
      return [&g, &F, n](const auto& x) {
        using T = typename std::decay_t<decltype(x)>::Scalar;
        Vec<T> qq = x.head(n), vv = x.tail(n);
        return horizontal_lift(g, qq, vv, F(qq));
      };
    };
    auto vl = [n](const RandomVectorField& F) {
      return [&F, n](const auto& x) {
        using T = typename std::decay_t<decltype(x)>::Scalar;
        Vec<T> qq = x.head(n);
        return vertical_lift(F(qq));
      };
    };
    VecX u = join<double>(q, v);
    auto Xh = hl(Xf), Yh = hl(Yf);
    auto Xv = vl(Xf), Yv = vl(Yf);
    VecX Xq = Xf(q), Yq = Yf(q);
    VecX nablaXY = covariant_derivative(g, Xf, Yf, q);
    Tensor4<double> R = riemann(g, q);
    VecX hh = covariant_derivative(S, Xh, Yh, u);
    VecX hv = covariant_derivative(S, Xh, Yv, u);
    VecX vh = covariant_derivative(S, Xv, Yh, u);
    VecX vv = covariant_derivative(S, Xv, Yv, u);
    VecX e_hh =
        horizontal_lift(g, q, v, nablaXY) - 0.5 * vertical_lift(riemann_apply(R, Xq, Yq, v));
    VecX e_hv =
        vertical_lift(nablaXY) + 0.5 * horizontal_lift(g, q, v, riemann_apply(R, v, Yq, Xq));
    VecX e_vh = 0.5 * horizontal_lift(g, q, v, riemann_apply(R, v, Xq, Yq));
    const double s4 = 1 + max_abs(e_hh) + max_abs(e_hv) + max_abs(e_vh) + sc;
    r_hh.add(max_abs(hh - e_hh) / s4);
    r_hv.add(max_abs(hv - e_hv) / s4);
    r_vh.add(max_abs(vh - e_vh) / s4);
    r_vv.add(max_abs(vv) / s4);
    // Power: the same comparison with the curvature terms' signs flipped.
    VecX w_hh =
        horizontal_lift(g, q, v, nablaXY) + 0.5 * vertical_lift(riemann_apply(R, Xq, Yq, v));
    VecX w_vh = -0.5 * horizontal_lift(g, q, v, riemann_apply(R, v, Xq, Yq));
    power.add(max_of({max_abs(hh - w_hh), max_abs(vh - w_vh)}) / s4);
    Eigen::SelfAdjointEigenSolver<MatX> es(sig, Eigen::EigenvaluesOnly);
    kmax.add(max_coeff(es.eigenvalues()) / min_coeff(es.eigenvalues()));
  }
  // Tolerances.  Algebraic parts (σ and the lifts through the Christoffel
  // symbols, a solve with μ of measured condition κ(μ), n ≤ 6):
  // algebraic(6, κ(μ)_max).  Kowalski: the Christoffel symbols of the
  // 2n-dimensional σ solve with σ (measured κ(σ)) and use ∂σ, which contains
  // ∂Γ (nested AD): algebraic(2n = 12, κ(σ)_max), relative to
  // 1 + max|entries|.  Finite differences: the error of ∂μ is at most the
  // measured truncation (∂μ(h) vs ∂μ(2h)) plus rounding |μ|ε/h; residuals
  // are divided by the Koszul amplification, and the σ-block solve adds
  // n³κ(μ)ε, far below.
  const tol::Tol t_alg = tol::algebraic(geo::kMaxDim, kmu);
  const tol::Tol t_kow = tol::algebraic(2 * geo::kMaxDim, kmax);
  const tol::Tol t_fd =
      tol::finite_difference(2, kFdStep, double(fd_change) / (kFdStep * kFdStep), mu_scale);
  Checks c;
  c.evidence("Hor perp_sigma Ver: sigma-complement of Ver vs Koszul lift by finite differences",
             Method::finite_differences, fd_res, t_fd,
             "B solving sigma_vq A + sigma_vv B = 0 against -Gamma~(v,A) from the Koszul formula "
             "with d mu by central differences (h = 1e-4); residual divided by 1.5 |mu^-1| n^2 |v| "
             "|A| (an error of d mu)");
  c.evidence(
      "nabla_{X^h}Y^h = (nabla_X Y)^h - 1/2 (R(X,Y)v)^v", Method::other_formula, r_hh, t_kow,
      "Levi-Civita of sigma by christoffel() of SasakiMetric (AD of sigma) against Kowalski's "
      "formula from the base connection and curvature");
  c.evidence("nabla_{X^h}Y^v = (nabla_X Y)^v + 1/2 (R(v,Y)X)^h", Method::other_formula, r_hv,
             t_kow);
  c.evidence("nabla_{X^v}Y^h = 1/2 (R(v,X)Y)^h", Method::other_formula, r_vh, t_kow);
  c.evidence("nabla_{X^v}Y^v = 0", Method::other_formula, r_vv, t_kow);
  c.consistency("sasaki_metric vs explicit blocks [[mu+G~'muG~, G~'mu],[muG~, mu]]", r_block, t_alg,
                "T'muT + K'muK with K = [Gamma~, I] expanded by hand: the same product");
  c.consistency("sigma(X,Y) vs mu(TtauX,TtauY)+mu(KX,KY)", r_def, t_alg,
                "sasaki_metric is built from connector_matrix, the matrix of connector()");
  c.consistency("(i) Ttau isometry on Hor", r_i, t_alg,
                "K(hl A) = 0 and T tau hl A = A by construction of hl and K from the same Gamma~");
  c.consistency("(ii) Hor perp Ver", r_ii, t_alg, "K(hl A) = 0 by construction");
  c.consistency("(iii) vl isometry", r_iii, t_alg,
                "K(vl w) = w and T tau vl w = 0 by construction");
  c.power("sign-flipped curvature terms rejected", power, t_kow,
          "smallest Kowalski residual over the points with the signs of the curvature terms of "
          "nabla_{X^h}Y^h and nabla_{X^v}Y^h flipped");
  c.power("sign-flipped off-diagonal block rejected", fd_miss, t_fd,
          "sigma with Gamma~ -> -Gamma~ in K: the complement of Ver would be (A, +Gamma~ A)");
  c.info("conditioning",
         fmt::format("max cond(mu) {:.3g}, max cond(sigma) {:.3g}, smallest max-entry "
                     "of mu Gamma~ {:.3g}",
                     kmu.value(), kmax.value(), min_off.value()));
  c.printed_as("Hor perp_sigma Ver: sigma-complement of Ver vs Koszul lift by finite differences");
  c.printed_as("nabla_{X^h}Y^h = (nabla_X Y)^h - 1/2 (R(X,Y)v)^v");
  c.printed_as("nabla_{X^h}Y^v = (nabla_X Y)^v + 1/2 (R(v,Y)X)^h");
  c.printed_as("nabla_{X^v}Y^h = 1/2 (R(v,X)Y)^h");
  c.printed_as("nabla_{X^v}Y^v = 0");
  return c.result(fmt::format(
      "{} seeded points (seed {}), RandomMetric in dims 2..6, v ~ N(0,I), random "
      "non-constant vector fields X, Y; Levi-Civita of sigma = christoffel() "
      "applied to SasakiMetric<M>; R(X,Y) = [nabla_X, nabla_Y] - nabla_[X,Y]. "
      "Off-diagonal block mu Gamma~ is non-zero at every point (smallest max-entry "
      "{:.3g}): sigma is not block-diagonal in (q, qdot). max cond(sigma) {:.3g}. Power: "
      "with the signs of the curvature terms flipped the smallest Kowalski residual is "
      "{:.3g}.",
      N, ctx.seed, min_off.value(), kmax.value(), power.value()));
}

}  // namespace

void register_geometry_sasaki_claim(Registry& r) {
  r.add_check("sasaki_metric", Kind::identity, check_sasaki, __FILE__);
}

}  // namespace nhdiff::verify
