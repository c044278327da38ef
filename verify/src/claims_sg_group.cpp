// Claim e:mot-G — Hamiltonian construction on a Lie group with a
// left-invariant metric.  The base process of δΓ = Σ X_{h^i} δW^i is
// δg = Σ u_i(g) δW^i (u_i left-invariant, orthonormal), generator
// ½ Σ u_i u_i = ½Δ + ½ Σ ∇_{u_i} u_i.  Derivation used below: for
// left-invariant fields ∇_X Y = ½([X,Y] − ad*_X Y − ad*_Y X), so
// ∇_{u_i} u_i = −ad*_{u_i} u_i and ⟨Σ_i ∇_{u_i} u_i, Z⟩ = −Σ_i ⟨u_i, [u_i, Z]⟩
// = tr(ad_Z): the sum is the modular vector V, zero iff G is unimodular.
// A single u_i is a geodesic field iff ⟨u_i, [u_i, Z]⟩ = 0 for all Z, which
// fails for a generic orthonormal basis of a non-bi-invariant metric even on
// the unimodular SO(3): the paper's reason ("u_i auto-parallel") is
// sufficient but not what holds; what holds is Σ_i ∇_{u_i} u_i = 0.
#include <array>
#include <cmath>
#include <random>

#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/lie_group.hpp"
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/frame_bm.hpp"
#include "nhdiff/stochastic/lie_group_bm.hpp"
#include "nhdiff/verify/budget.hpp"
#include "nhdiff/verify/sampling.hpp"
#include "sg_common.hpp"

namespace nhdiff::verify::sg {

namespace {

template <class S, class FX, class FF>
S apply_field(const FX& X, const FF& F, const Vec<S>& x) {
  using D = ad::Dual<S>;
  Vec<S> v = X(x);
  Vec<D> xd(x.size());
  for (int i = 0; i < x.size(); ++i) xd(i) = D(x(i), v(i));
  return F(xd).d;
}

MatX random_spd(int k, std::mt19937_64& rng) {
  MatX A = sampling::normal_matrix(rng, k, k);
  return MatX(0.5 * MatX::Identity(k, k) + 0.4 * A * A.transpose() / double(k));
}

struct GroupIdentityStats {
  Extremum gen = Extremum::max("generator identity residual");
  Extremum nabla = Extremum::max("sum of nabla_u_i u_i minus V");
  Extremum max_V = Extremum::max("|V|");
  Extremum min_auto = Extremum::min("max_i |nabla_u_i u_i|, smallest", 1e300);
  Extremum max_auto = Extremum::max("max_i |nabla_u_i u_i|");
  Extremum principal_auto = Extremum::max("|nabla_u_i u_i| in a principal basis");
  Extremum kappa = Extremum::max("cond(mu)");
  int count = 0;
};

/// Generator identity ½Σu_iu_i f = ½Δf + ½V f and Σ∇_{u_i}u_i = V at random
/// points, metrics, orthonormal bases and test functions.
template <class Chart>
GroupIdentityStats group_identities(const geometry::lie::MatrixGroup& grp, Chart chart, int reps,
                                    double qradius, std::mt19937_64& rng) {
  GroupIdentityStats st;
  const int k = grp.dof();
  for (int r = 0; r < reps; ++r) {
    auto G = stochastic::make_left_invariant_group(grp, random_spd(k, rng), chart);
    MatX O = geometry::random_orthogonal(k, rng);
    MatX C = G.orthonormal_basis(O);
    VecX q = geometry::random_point(k, rng, qradius);
    st.kappa.add(spd_cond(G(q)));
    VecX a = geometry::random_vector(k, rng), w = geometry::random_vector(k, rng);
    auto f = [&](const auto& p) {
      using std::sin;
      using Sc = typename std::decay_t<decltype(p)>::Scalar;
      Sc s = sin(p.dot(w.cast<Sc>()) + 0.3);
      for (int i = 0; i < k; ++i) s += a(i) * p(i) * p(i);
      return s;
    };
    double lhs = 0;
    VecX sumnab = VecX::Zero(k);
    auto auto_max = Extremum::max("|nabla_u_i u_i|");
    for (int i = 0; i < k; ++i) {
      VecX ci = C.col(i);
      auto ui = [&](const auto& p) { return G.left_field(p, ci); };
      auto uif = [&](const auto& p) { return apply_field(ui, f, p); };
      lhs += 0.5 * apply_field(ui, uif, q);
      VecX nab = geometry::covariant_derivative(G, ui, ui, q);
      sumnab += nab;
      MatX mu = G(q);
      auto_max.add(std::sqrt(nab.dot(mu * nab)));
    }
    VecX Vc = G.left_field(q, G.modular_vector());
    VecX df = ad::gradient(f, q);
    const double rhs = 0.5 * geometry::laplace_beltrami(G, f, q) + 0.5 * Vc.dot(df);
    const double scale = 1.0 + std::abs(lhs) + max_abs(df);
    st.gen.add(std::abs(lhs - rhs) / scale);
    st.nabla.add(max_abs(sumnab - Vc) / (1.0 + max_abs(Vc)));
    st.max_V.add(G.modular_vector().norm());
    st.min_auto.add(auto_max);
    st.max_auto.add(auto_max);
    // Principal basis (eigenvectors of Gm): each u_i is a geodesic field.
    Eigen::SelfAdjointEigenSolver<MatX> es(G.Gm);
    MatX Cp = es.eigenvectors() * es.eigenvalues().cwiseInverse().cwiseSqrt().asDiagonal();
    for (int i = 0; i < k; ++i) {
      VecX ci = Cp.col(i);
      auto ui = [&](const auto& p) { return G.left_field(p, ci); };
      VecX nab = geometry::covariant_derivative(G, ui, ui, q);
      MatX mu = G(q);
      st.principal_auto.add(std::sqrt(nab.dot(mu * nab)));
    }
    ++st.count;
  }
  return st;
}

Result check_motG(const Context& ctx) {
  Checks c;
  std::mt19937_64 rng(ctx.seed);
  const int reps = 50;
  auto so3 =
      group_identities(stochastic::so3_matrix_group(), stochastic::SO3ExpChart{}, reps, 1.2, rng);
  auto aff = group_identities(stochastic::affine_matrix_group(), stochastic::AffineChart{}, reps,
                              1.0, rng);
  // Exact AD derivatives in double through a matrix exponential and the
  // metric inverse: rounding of a solve of size 3 with the measured
  // condition κ(μ) (largest over both groups): algebraic(3, κ_max).
  const tol::Tol tol = tol::algebraic(3, max_of({so3.kappa, aff.kappa}));
  // Power tests of the identities: the wrong statement must miss by six
  // decades more than the rounding tolerance (it is O(0.1..1), not rounding).
  const double power_thr = 1e6 * tol.value;
  c.evidence("SO(3) generator", Method::other_formula, so3.gen, tol,
             std::to_string(so3.count) +
                 " random non-bi-invariant left-invariant metrics, orthonormal bases, points "
                 "(rotation-vector chart) and test functions: ½Σu_iu_i f by nested AD of the left "
                 "fields against "
                 "½Δf (laplace_beltrami) + ½Vf (modular vector from tr ad), relative; |V| = " +
                 fmt_num(so3.max_V) + " (unimodular: Brownian motion)");
  c.evidence(
      "SO(3) Σ∇u_iu_i = V", Method::other_formula, so3.nabla, tol,
      "Levi-Civita covariant derivative by AD of the metric vs the modular vector from tr ad");
  c.evidence("ax+b generator", Method::other_formula, aff.gen, tol,
             std::to_string(aff.count) +
                 " random left-invariant metrics on ax+b (chart a = e^s); |V| up to " +
                 fmt_num(aff.max_V) + " ≠ 0 (not unimodular: extra drift ½V)");
  c.evidence("ax+b Σ∇u_iu_i = V", Method::other_formula, aff.nabla, tol);
  c.power("ax+b drift ½Σ∇u_iu_i = 0 rejected", aff.max_V, power_thr,
          "the non-unimodular group's drift ½Σ∇u_iu_i is far from 0: |V| = " + fmt_num(aff.max_V));
  // What the paper's wording gets right: individual u_i are NOT geodesic
  // for a generic orthonormal basis; only the sum vanishes.
  c.printed("SO(3) printed reason: each u_i auto-parallel", so3.min_auto, tol.value, power_thr,
            "min over samples of max_i |∇_{u_i}u_i|_μ for a random orthonormal basis = " +
                fmt_num(so3.min_auto) + " (max " + fmt_num(so3.max_auto) +
                "), while for the principal-axes basis it is " + fmt_num(so3.principal_auto) +
                ": 'u_i auto-parallel' holds only for eigenbases of the inertia");
  c.evidence("SO(3) principal basis auto-parallel", Method::closed_form, so3.principal_auto, tol,
             "max |∇_{u_i}u_i| for the principal-axes basis, which is 0 in closed form "
             "(⟨u_i,[u_i,Z]⟩ = 0)");

  // ---------- simulation on ax+b: Hamiltonian (group) construction vs
  // Eells–Elworthy–Malliavin Brownian motion of the same metric.
  {
    MatX Gm(2, 2);
    Gm << 0.8, 0.3, 0.3, 1.1;
    auto G = stochastic::make_left_invariant_group(stochastic::affine_matrix_group(), Gm,
                                                   stochastic::AffineChart{});
    MatX C = G.orthonormal_basis(geometry::random_orthogonal(2, rng));
    // b_0 = 2: the law of s = log a does not depend on b_0 (left-invariant
    // metric, fields g·ĉ_i), while E b_t separates the side of the action
    // by (e^{S11 t/2} − 1)(r(a_0 − 1) − b_0) ≈ −2.1 (see below).
    VecX q0(2);
    q0 << 0.2, 2.0;
    auto s_fun = [](const auto& p) { return p(0); };
    // Predicted drifts of s = log a from the general machinery:
    // group construction ½Σu_iu_i s, Brownian motion ½Δs.
    double gen_group = 0;
    for (int i = 0; i < 2; ++i) {
      VecX ci = C.col(i);
      auto ui = [&](const auto& p) { return G.left_field(p, ci); };
      auto uis = [&](const auto& p) { return apply_field(ui, s_fun, p); };
      gen_group += 0.5 * apply_field(ui, uis, q0);
    }
    const double gen_bm = 0.5 * geometry::laplace_beltrami(G, s_fun, q0);
    const double t = 1.0;
    const long paths = ctx.quick ? 20000 : 200000;
    const int n_fine = 20;
    Eigen::SelfAdjointEigenSolver<MatX> es(G(q0));
    stochastic::FramePoint<2> xq;
    xq.q = q0;
    xq.e = es.eigenvectors() * es.eigenvalues().cwiseInverse().cwiseSqrt().asDiagonal();
    // One coupled ensemble, one Brownian path per sample: the group
    // construction (Lie–Euler), frame-bundle Brownian motion (Euler–Heun +
    // re-orthonormalisation) at h and at 2h.  None of them can stop (both
    // charts are global).
    const stochastic::System grp_sys =
        stochastic::group_bm_system(stochastic::affine_matrix_group(), C);
    const stochastic::System bm_sys = stochastic::frame_bundle_system<2>(G, {}, "ax+b frame BM");
    const auto lie = stochastic::make_scheme("lie-euler"),
               heun = stochastic::make_scheme("euler-heun");
    const MatX g0 = stochastic::AffineChart{}(q0);
    const VecX g0v = Eigen::Map<const VecX>(g0.data(), g0.size());
    const VecX f0 = stochastic::frame_state<2>(xq);
    stochastic::EnsembleOptions o;
    o.paths = paths;
    o.steps = n_fine;
    o.t_end = t;
    o.seed = ctx.seed ^ 0xAFF;
    o.threads = 0;
    const auto obs = [](double, const std::vector<VecX>& x, const std::vector<VecX>&, VecX& y) {
      y.resize(7);
      // vec g (column major): g(0,0) = a first, g(0,1) = b third.  Members 3
      // and 4: the same group system read by a Euclidean scheme (Euler–Heun
      // on the flattened matrix, noise columns vec(g ĉ_i)) at h and 2h.
      y << std::log(x[0](0)), x[1](0), x[2](0), x[2](0) - x[1](0), x[0](2), x[3](2),
          x[4](2) - x[3](2);
    };
    const auto r = stochastic::run_coupled_ensemble({{grp_sys, *lie, g0v},
                                                     {bm_sys, *heun, f0},
                                                     {bm_sys, *heun, f0, 2},
                                                     {grp_sys, *heun, g0v},
                                                     {grp_sys, *heun, g0v, 2}},
                                                    obs, 7, o);
    const long lost = paths - static_cast<long>(r.survivors[0]);
    const double grp_mean = lost == 0 ? r.mean(0, 0) : std::nan(""), grp_se = r.stderr_(0, 0);
    const double bm_mean = r.mean(0, 1), bm_se = r.stderr_(0, 1);
    const double k = kK;
    const double bias = coupled_bias(r.mean(0, 3), r.stderr_(0, 3));
    const double exp_group = q0(0) + t * gen_group, exp_bm = q0(0) + t * gen_bm;
    std::string common = std::to_string(paths) + " paths to t = " + fmt_num(t) + ", seed " +
                         std::to_string(ctx.seed ^ 0xAFF) + "; ½Σu_iu_i s = " + fmt_num(gen_group) +
                         ", ½Δs = " + fmt_num(gen_bm) +
                         " (AD); group_bm_system (lie-euler) and "
                         "frame_bundle_system (euler-heun) on one run_coupled_ensemble; " +
                         std::to_string(lost) +
                         " paths lost (none can stop; any would fail this check)";
    // Lie–Euler moves s by exactly Σ c_i^1 ΔW^i: no discretisation bias.
    c.guard("ax+b no path lost", lost == 0,
            std::to_string(lost) + " paths lost (both charts are global)");
    c.evidence_stat("ax+b group construction E s_t", Method::monte_carlo, grp_mean, exp_group,
                    grp_se, k, 0.0,
                    common + "; Lie–Euler on the group (exact for s: no bias budget)");
    const double tolg = k * grp_se;
    c.evidence_stat(
        "ax+b Brownian motion (frame bundle) E s_t", Method::monte_carlo, bm_mean, exp_bm, bm_se, k,
        bias,
        std::to_string(n_fine) + " Heun steps of δΓ = ΣL_iδW^i; at 2h " + fmt_num(r.mean(0, 2), 6));
    power_alt(c, "ax+b group ≠ Brownian motion", grp_mean, exp_bm, tolg, kPowerFactor,
              "the group construction's mean vs the Brownian-motion prediction (drift ½V)");
    // The side of the action, in closed form.  With S = C Cᵀ (the algebra
    // coefficients of the noise fields), δg = g Σĉ_i∘δW^i gives
    // da = a Σ C_1i∘dW^i, db = a Σ C_2i∘dW^i, Itô drift of b = ½ a S12, so
    // E a_t = a_0 e^{S11 t/2} and E b_t = b_0 + a_0 (S12/S11)(e^{S11 t/2} − 1).
    // The left action δg = Σĉ_i g∘δW^i instead gives db = Σ(C_1i b + C_2i)∘dW^i,
    // E b_t = (b_0 + S12/S11) e^{S11 t/2} − S12/S11.
    {
      const MatX S = C * C.transpose();
      const double a0 = std::exp(q0(0)), b0 = q0(1), rr = S(0, 1) / S(0, 0),
                   E = std::exp(0.5 * S(0, 0) * t);
      const double b_right = b0 + a0 * rr * (E - 1.0), b_left = (b0 + rr) * E - rr;
      const double b_mean = lost == 0 ? r.mean(0, 4) : std::nan(""), b_se = r.stderr_(0, 4);
      c.evidence_stat(
          "ax+b group construction E b_t (side of the action)", Method::monte_carlo, b_mean,
          b_right, b_se, k, 0.0,
          "closed form b_0 + a_0 (S12/S11)(e^{S11 t/2} − 1), S = C Cᵀ. No bias budget: a Lie–Euler "
          "step "
          "g exp(ξ), ξ = [[x, y], [0, 0]], gives b' = b + a y (e^x − 1)/x with (x, y) Gaussian of "
          "covariance hS, so E b' = E b + E a (S12/S11)(e^{S11 h/2} − 1) and E a_n = a_0 e^{S11 "
          "nh/2}: "
          "the sum telescopes to the closed form at every step size");
      power_alt(c, "ax+b left action rejected (E b_t)", b_mean, b_left, k * b_se, kPowerFactor,
                "the left-multiplied group motion's mean (b_0 + S12/S11)e^{S11 t/2} − S12/S11 = " +
                    fmt_num(b_left));
      // The same law through the flattened system that Euclidean schemes
      // read (group_bm_system's noise columns vec(g ĉ_i)): Euler–Heun is weak
      // order 1, so its bias enters as the h-versus-2h difference (coupled
      // members, coupled_bias), and the side of the action is tested again.
      const double bh_mean = r.mean(0, 5), bh_se = r.stderr_(0, 5);
      const double bh_bias = coupled_bias(r.mean(0, 6), r.stderr_(0, 6));
      c.evidence_stat("ax+b group system under euler-heun E b_t (side of the action)",
                      Method::monte_carlo, bh_mean, b_right, bh_se, k, bh_bias,
                      "group_bm_system's flattened noise integrated by Euler–Heun, " +
                          std::to_string(n_fine) + " steps; bias budget |E b(h) − E b(2h)| + " +
                          fmt_num(kBiasSe) + " se = " + fmt_num(bh_bias));
      power_alt(c, "ax+b left action rejected (euler-heun, E b_t)", bh_mean, b_left,
                k * bh_se + bh_bias, kPowerFactor,
                "the left-multiplied law's mean " + fmt_num(b_left));
    }
  }
  // ---------- simulation on SO(3) with a non-bi-invariant metric: group
  // construction and frame-bundle Brownian motion (rotation-vector chart)
  // against E[R_t] = R_0 exp(t M), M = ½Σĉ_i² — the generator acts on the
  // matrix entries as A R = R M (½Σu_iu_i R = R ½Σĉ_i², and V = 0).
  {
    MatX Gm(3, 3);
    Gm << 1.0, 0.25, -0.1, 0.25, 0.6, 0.15, -0.1, 0.15, 1.4;
    auto G = stochastic::make_left_invariant_group(stochastic::so3_matrix_group(), Gm,
                                                   stochastic::SO3ExpChart{});
    MatX C = G.orthonormal_basis(geometry::random_orthogonal(3, rng));
    const auto grpM = stochastic::so3_matrix_group();
    MatX Msum = MatX::Zero(3, 3);
    for (int i = 0; i < 3; ++i) {
      MatX ch = grpM.hat<double>(VecX(C.col(i)));
      Msum += 0.5 * ch * ch;
    }
    VecX q0(3);
    q0 << 0.3, -0.2, 0.1;
    const MatX R0 = stochastic::SO3ExpChart{}(q0);
    const double t = 0.3;
    MatX Mt = Msum * t;
    const MatX ER = R0 * geometry::lie::matrix_exp<double>(Mt);
    const long paths = ctx.quick ? 3000 : 30000;
    const int n_fine = 12;
    Eigen::SelfAdjointEigenSolver<MatX> es(G(q0));
    stochastic::FramePoint<3> xq;
    xq.q = q0;
    xq.e = es.eigenvectors() * es.eigenvalues().cwiseInverse().cwiseSqrt().asDiagonal();
    stochastic::EnsembleOptions o;
    o.paths = paths;
    o.steps = n_fine;
    o.t_end = t;
    o.seed = ctx.seed ^ 0x503;  // both ensembles: the same Brownian path, sample by sample
    o.threads = 0;
    // (a) The group construction in its own ensemble (it needs no chart):
    // Lie–Euler at h and 2h, and the Itô reading (Euler–Maruyama in the
    // embedding, raw drift 0) — none of them can stop.
    const stochastic::System grp_sys = stochastic::group_bm_system(grpM, C, true, "SO(3) group BM");
    const auto lie = stochastic::make_scheme("lie-euler"),
               heun = stochastic::make_scheme("euler-heun");
    const auto em = stochastic::make_scheme("euler-maruyama");
    const VecX R0v = Eigen::Map<const VecX>(R0.data(), 9);
    stochastic::CoupledMember gf{grp_sys, *lie, R0v}, gc{grp_sys, *lie, R0v, 2},
        gi{grp_sys, *em, R0v};
    gi.scheme_options.raw_drift = true;
    const auto gobs = [](double, const std::vector<VecX>& x, const std::vector<VecX>&, VecX& y) {
      y.resize(27);
      y << x[0], x[1] - x[0], x[2];  // vec R: entry i = R(i % 3, i / 3)
    };
    const auto rg_run = stochastic::run_coupled_ensemble({gf, gc, gi}, gobs, 27, o);
    const long grp_lost = paths - static_cast<long>(rg_run.survivors[0]);
    // (b) Frame-bundle Brownian motion in the rotation-vector chart at h and
    // 2h, stopped when |q| > 2.8 (edge of the chart's safe zone): the
    // dropped paths enter the budget (|R_ij| ≤ 1, so E f² ≤ 1).
    const stochastic::System bm_sys = stochastic::frame_bundle_system<3>(
        G, {}, "SO(3) frame BM", [](const VecX& q) { return q.norm() <= 2.8; });
    const VecX f0 = stochastic::frame_state<3>(xq);
    const auto bobs = [](double, const std::vector<VecX>& x, const std::vector<VecX>&, VecX& y) {
      const MatX Rf = stochastic::SO3ExpChart{}(VecX(x[0].head(3)));
      const MatX Rc = stochastic::SO3ExpChart{}(VecX(x[1].head(3)));
      y.resize(18);
      y << Eigen::Map<const VecX>(Rf.data(), 9), Eigen::Map<const VecX>(MatX(Rc - Rf).data(), 9);
    };
    const auto rb_run = stochastic::run_coupled_ensemble(
        {{bm_sys, *heun, f0}, {bm_sys, *heun, f0, 2}}, bobs, 18, o);
    const long stopped = paths - static_cast<long>(rb_run.survivors[0]);
    const double k = kK;
    const SurvivalBias drop = survival_bias(stopped, paths, 1.0, k);
    // The worst entry of each estimate (largest residual/tolerance; a
    // non-finite ratio is the worst) becomes its sub-check.
    struct Entry {
      double est = 0, expected = 0, se = 0, bias = 0;
      double tol() const { return kK * se + bias; }
    };
    Entry worst_g, worst_b;
    auto rg = Extremum::max("residual/tolerance of E R_t (group construction)", -1);
    auto rb = Extremum::max("residual/tolerance of E R_t (frame-bundle BM)", -1);
    auto tol_g = Extremum::max("tolerance of E R_t (group construction)");
    auto ito_miss = Extremum::max("miss of the Itô reading");
    for (int i = 0; i < 9; ++i) {
      const double ex = ER(i % 3, i / 3);
      // both schemes are weak order 1: bias budgets from their own runs at h vs 2h
      // the frame-bundle estimate also carries the dropped-path budget
      const double bias =
          coupled_bias(rb_run.mean(0, 9 + i), rb_run.stderr_(0, 9 + i)) + drop.bound;
      const double biasg = coupled_bias(rg_run.mean(0, 9 + i), rg_run.stderr_(0, 9 + i));
      const double gmean = grp_lost == 0 ? rg_run.mean(0, i) : std::nan("");
      const Entry sg{gmean, ex, rg_run.stderr_(0, i), biasg};
      const Entry sb{rb_run.mean(0, i), ex, rb_run.stderr_(0, i), bias};
      rg.add(std::abs(sg.est - sg.expected) / sg.tol(), i);
      if (rg.where() == i) worst_g = sg;
      rb.add(std::abs(sb.est - sb.expected) / sb.tol(), i);
      if (rb.where() == i) worst_b = sb;
      tol_g.add(sg.tol());
      ito_miss.add(std::abs(rg_run.mean(0, 18 + i) - ex));
    }
    const std::string d =
        std::to_string(paths) + " paths, " + std::to_string(n_fine) +
        " steps to t = " + fmt_num(t) +
        " from R(0.3,−0.2,0.1), non-diagonal inertia Gm, random orthonormal basis; " +
        "group construction (group_bm_system, lie-euler) in its own run_coupled_ensemble (members "
        "at h, "
        "2h and the Itô reading; none can stop, " +
        std::to_string(grp_lost) +
        " lost), not conditioned "
        "on the frame chart; frame-bundle BM (frame_bundle_system, euler-heun + "
        "re-orthonormalisation) "
        "at h and 2h on the same Brownian paths (same seed): " +
        std::to_string(stopped) +
        " paths reached |q| > 2.8 (edge of the rotation-vector chart) and were stopped, " +
        drop.text() +
        " with E f² ≤ 1 (|R_ij| ≤ 1) added to the frame-bundle budget; worst of 9 entries, "
        "bias budgets from the coupled members at h vs 2h";
    c.guard("SO(3) group construction: no path lost", grp_lost == 0,
            std::to_string(grp_lost) + " lost (the group construction cannot stop)");
    c.evidence_stat("SO(3) group construction E R_t", Method::monte_carlo, worst_g.est,
                    worst_g.expected, worst_g.se, k, worst_g.bias, d);
    c.evidence_stat("SO(3) frame-bundle Brownian motion E R_t", Method::monte_carlo, worst_b.est,
                    worst_b.expected, worst_b.se, k, worst_b.bias,
                    "worst of 9 entries, same paths");
    power_alt(c, "SO(3) Itô reading", ito_miss, 0.0, tol_g, kPowerFactor,
              "Euler–Maruyama in the embedding, R ← R(I + Σĉ_iΔW^i): E R_t stays R_0; largest miss "
              "over the 9 "
              "entries against the largest tolerance of the group construction");
  }
  // The printed identity ½Σu_iu_i = ½Δ + ½Σ∇_{u_i}u_i (SO(3) and ax+b) and
  // its Brownian-motion conclusion are what the generator evidence
  // evaluates; the printed reason (each u_i auto-parallel) is its own
  // printed sub-check above.
  c.printed_as("SO(3) generator");
  c.printed_as("ax+b generator");
  return c.result(std::string(ctx.quick ? "quick" : "full") + " mode, seed " +
                  std::to_string(ctx.seed) +
                  ". The printed identity and the Brownian-motion conclusion for unimodular G are "
                  "evaluated by the generator evidence; the printed reason 'u_i is auto-parallel' "
                  "by its own printed sub-check (the reason that holds: Σ_i∇_{u_i}u_i = V = 0, "
                  "tr ad = 0)");
}

}  // namespace

void register_group_claims(Registry& r) {
  r.add_check(
      "e:mot-G", Kind::identity, check_motG, __FILE__,
      Erratum{
          "Section 1 after e:mot-G: since u_i is auto-parallel for the Levi-Civita connection, "
          "δΓ = Σ X_{h^i}(Γ) δW^i yields Brownian motion",
          "The base process has generator ½Σu_iu_i = ½Δ + ½Σ_i∇_{u_i}u_i with Σ_i∇_{u_i}u_i = V, "
          "⟨V, Z⟩ = tr(ad_Z). It is Brownian motion iff G is unimodular (true for SO(3)×R²), "
          "whatever the orthonormal basis; individual u_i need not be geodesic (only for a "
          "principal-axes basis). For non-unimodular G (ax+b) there is the extra drift ½V.",
          "claim e:mot-G check: AD identities on SO(3) and ax+b at random metrics/bases; "
          "max_i|∇_{u_i}u_i| ≠ 0 on SO(3) for random bases while the sum vanishes; ax+b "
          "simulation: group construction vs frame-bundle Brownian motion differ by ½Vt"});
}

}  // namespace nhdiff::verify::sg
