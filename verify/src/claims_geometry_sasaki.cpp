// Check of `sasaki_metric`: the Sasaki metric σ built from Tτ and K, its
// coordinate block structure (off-diagonal block μΓ̃), properties (i)–(iii),
// and its Levi-Civita connection on horizontal/vertical lifts (Kowalski's
// formulas), with the Christoffel symbols of σ obtained by applying the
// generic machinery to SasakiMetric<M>.
#include <cmath>

#include "claims_geometry_common.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/geometry/tangent_bundle.hpp"

namespace nhdiff::verify {
namespace {
using namespace nhdiff::geometry;
using geo::kEps;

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
  auto power = Extremum::max("sign-flipped Kowalski residual");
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
    const double s3 = sc * (1 + max_abs(A) + max_abs(w)) *
                      (1 + max_abs(C) + max_abs(z));
    r_i.add(std::abs(hA.dot(sig * hC) - A.dot(mu * C)) / s3);
    r_ii.add(std::abs(hA.dot(sig * vz)) / s3);
    r_ii.add(std::abs(vw.dot(sig * hC)) / s3);
    r_iii.add(std::abs(vw.dot(sig * vz) - w.dot(mu * z)) / s3);

    // Kowalski's formulas at u = (q, v), vector fields X, Y on Q.
    RandomVectorField Xf = RandomVectorField::sample(n, rng), Yf = RandomVectorField::sample(n, rng);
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
    VecX e_hh = horizontal_lift(g, q, v, nablaXY) - 0.5 * vertical_lift(riemann_apply(R, Xq, Yq, v));
    VecX e_hv = vertical_lift(nablaXY) + 0.5 * horizontal_lift(g, q, v, riemann_apply(R, v, Yq, Xq));
    VecX e_vh = 0.5 * horizontal_lift(g, q, v, riemann_apply(R, v, Xq, Yq));
    const double s4 = 1 + max_abs(e_hh) + max_abs(e_hv) +
                      max_abs(e_vh) + sc;
    r_hh.add(max_abs(hh - e_hh) / s4);
    r_hv.add(max_abs(hv - e_hv) / s4);
    r_vh.add(max_abs(vh - e_vh) / s4);
    r_vv.add(max_abs(vv) / s4);
    // Power: the same comparison with the curvature terms' signs flipped.
    VecX w_hh = horizontal_lift(g, q, v, nablaXY) + 0.5 * vertical_lift(riemann_apply(R, Xq, Yq, v));
    VecX w_vh = -0.5 * horizontal_lift(g, q, v, riemann_apply(R, v, Xq, Yq));
    power.add(max_of({max_abs(hh - w_hh), max_abs(vh - w_vh)}) / s4);
    Eigen::SelfAdjointEigenSolver<MatX> es(sig, Eigen::EigenvaluesOnly);
    kmax.add(max_coeff(es.eigenvalues()) / min_coeff(es.eigenvalues()));
  }
  // Tolerances.  Algebraic parts: n³κ(μ)ε ≤ 1e-12 (n ≤ 6, κ(μ) ≤ 20).
  // Kowalski: Christoffel symbols of the 2n-dimensional σ use σ⁻¹ and ∂σ,
  // which contains ∂Γ (second derivatives of μ by nested AD); each entry is
  // a sum of (2n)³ ≤ 1728 products, so rounding ≤ (2n)³·κ(σ)·ε relative to
  // the scale; with the largest κ(σ) met (printed) this gives the bound.
  const double tol_alg = 1e-12;
  const double tol_kow = 1728.0 * kmax * kEps;
  std::vector<geo::SubCheck> subs = {
      {"sasaki_metric vs explicit blocks [[mu+G~'muG~, G~'mu],[muG~, mu]]", r_block, tol_alg},
      {"sigma(X,Y) vs mu(TtauX,TtauY)+mu(KX,KY)", r_def, tol_alg},
      {"(i) Ttau isometry on Hor", r_i, tol_alg},
      {"(ii) Hor perp Ver", r_ii, tol_alg},
      {"(iii) vl isometry", r_iii, tol_alg},
      {"nabla_{X^h}Y^h = (nabla_X Y)^h - 1/2 (R(X,Y)v)^v", r_hh, tol_kow},
      {"nabla_{X^h}Y^v = (nabla_X Y)^v + 1/2 (R(v,Y)X)^h", r_hv, tol_kow},
      {"nabla_{X^v}Y^h = 1/2 (R(v,X)Y)^h", r_vh, tol_kow},
      {"nabla_{X^v}Y^v = 0", r_vv, tol_kow},
      {"cond(mu) within the bound the algebraic tolerance assumes", kmu, geo::kCondBound, true},
      {"power: sign-flipped curvature terms must be rejected (1/residual)", 1.0 / power, 1.0 / (1e3 * tol_kow)}};
  return geo::combine(
      subs,
      fmt::format("{} seeded points (seed {}), RandomMetric in dims 2..6, v ~ N(0,I), random "
                  "non-constant vector fields X, Y; Levi-Civita of sigma = christoffel() "
                  "applied to SasakiMetric<M>; R(X,Y) = [nabla_X, nabla_Y] - nabla_[X,Y]. "
                  "Off-diagonal block mu Gamma~ is non-zero at every point (smallest max-entry "
                  "{:.3g}): sigma is not block-diagonal in (q, qdot). max cond(sigma) {:.3g}. Power: "
                  "with the signs of the curvature terms flipped the Kowalski residual is "
                  "{:.3g}, far above tolerance.",
                  N, ctx.seed, min_off.value(), kmax.value(), power.value()),
      "Tolerances: algebraic 1e-12 = n^3 kappa(mu) eps; Kowalski (2n)^3 kappa(sigma) eps with "
      "the largest kappa(sigma) met, relative to 1 + max|entries|.");
}

}  // namespace

void register_geometry_sasaki_claim(Registry& r) {
  r.add_check("sasaki_metric", Kind::identity, check_sasaki, __FILE__);
}

}  // namespace nhdiff::verify
