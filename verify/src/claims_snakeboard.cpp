// Checks of the stochastic snakeboard (paper Section 5.3): e:sb_X, e:XIto,
// e:E[g] and e:Z.
//
// Everything is derived from the general machinery, never from the printed
// closed forms:
//  * the generator of constrained Brownian motion in frame-free form
//    (constrained_diffusion.hpp, constrained_generator_hessian, in two
//    different orthonormal bases of T_qQ), times σ², plus the control
//    hl(U): its action on functions of (φ, ψ) gives the drift and diffusion
//    matrix of X = π∘Γ^u (e:sb_X);
//  * the horizontal lift hl of the principal connection with horizontal
//    space D ∩ (D ∩ V)^⊥ (nh_symmetry.hpp, a minimum-norm KKT solve): the
//    horizontal lift of a diffusion with generator ½a^{ij}∂_i∂_j + b^i∂_i is
//    L^h = ½a^{ij}H_iH_j + b^iH_i (H_i = hl(∂_i); the first-order terms of
//    a Stratonovich representation lift with hl because the coefficients
//    are basic), so the Itô drift of X^h is b^iH_i + ½a^{ij}(DH_j)H_i, by
//    AD (e:XIto);
//  * the connection form A of the same connection and prop:mean-re
//    (c' = c(A(V_0) + ½Σ_a A(V_a)²) in the matrix representation of SE(2)),
//    snakeboard_mean_generator (e:E[g]);
//  * Monte Carlo of Γ^u and of (X^h, E[g|X]) with common random numbers
//    on the batch engine (SnakeboardJointSde: the functors of
//    snakeboard_joint_system on SIMD lanes, snakeboard_joint_batch_run):
//    E[Γ_t] = E[E[g_t|X]·X^h_t] in homogeneous coordinates (e:Z).
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "condition_number.hpp"
#include "eigen_reduce.hpp"
#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/mechanics/constrained_diffusion.hpp"
#include "nhdiff/mechanics/nh_symmetry.hpp"
#include "nhdiff/mechanics/snakeboard_sde.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/schemes.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/sampling.hpp"
#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::verify {
namespace {

using namespace nhdiff::mechanics;

// Sample points keep |cos φ| ≥ 0.1: the connection and the frame are smooth
// there, and the KKT matrix of the lift has condition number ≲ 1e3.
constexpr double kDelta = 0.1;

// Thresholds of the power tests against the prints (what "the print is
// wrong" must clear at every point, far above any rounding): relative gaps
// of 0.1 % (e:sb_X, the σ² coefficient of e:XIto) and 1e-6 (e:E[g]).
constexpr double kPrintGap = 1e-3;
constexpr double kPrintGapEg = 1e-6;

/// κ of the solves behind the snakeboard quantities at q: μ^{-1} nested in
/// the KKT Gram C μ^{-1} Cᵀ of the horizontal lift (C = [Φ; Tπ]) and in the
/// constraint Gram Φ μ^{-1} Φᵀ of Π (conditions multiply), plus the
/// connection form's Vᵀ μ V (adds).
double snakeboard_kappa(const SnakeboardParams& p, const VecX& q) {
  SnakeboardSystem sys{p};
  const MatX mu = sys.metric<double>(q), mi = mu.inverse();
  const MatX Phi = sys.constraint_forms<double>(q), Tpi = base_projection_matrix<double>(sys);
  MatX C(Phi.rows() + Tpi.rows(), Phi.cols());
  C << Phi, Tpi;
  const MatX V = sys.action_generators<double>(q);
  const double kkt = condition_number(MatX(C * mi * C.transpose())),
               pi = condition_number(MatX(Phi * mi * Phi.transpose()));
  return condition_number(mu) * (kkt > pi ? kkt : pi) +
         condition_number(MatX(V.transpose() * mu * V));
}

struct Sample {
  SnakeboardParams p;
  VecX q;
  double t = 0.0;
};

Sample random_sample(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-3.2, 3.2), F(0.5, 2.0), S(0.05, 1.0), T(0.0, 10.0);
  Sample s;
  s.p.m *= F(rng);
  s.p.Jphi *= F(rng);
  s.p.Jpsi *= F(rng);
  s.p.Jtheta *= F(rng);
  s.p.r *= F(rng);
  s.p.sigma = S(rng);
  s.p.a_phi *= F(rng);
  s.p.w_phi *= F(rng);
  s.p.a_psi *= F(rng);
  s.p.w_psi *= F(rng);
  s.q.resize(5);
  do {
    for (int i = 0; i < 5; ++i) s.q(i) = U(rng);
  } while (snakeboard_singular_distance(s.q) < kDelta);
  s.t = T(rng);
  return s;
}

// A μ-orthonormal basis of T_qQ: L^{-T} of μ = LLᵀ, rotated by O.
MatX orthonormal_basis(const MatX& mu, const MatX& O) {
  MatX L = linalg::cholesky(mu);
  MatX Linv = linalg::lower_solve(L, MatX::Identity(mu.rows(), mu.cols()));
  return Linv.transpose() * O;
}

MatX random_rotation(std::mt19937_64& rng, int n) {
  // Row by row (the transpose of normal_matrix's column order), as before.
  const MatX A = sampling::normal_matrix(rng, n, n).transpose();
  Eigen::HouseholderQR<MatX> qr(A);
  return qr.householderQ();
}

// The drift b (2) and diffusion matrix a (2×2) of X = π∘Γ^u at q, from the
// generator σ²A_nh + hl(U) of Γ^u applied to (φ, ψ) and to centred
// products, with A_nh the frame-free constrained generator in the basis u.
struct BaseGenerator {
  VecX b;
  MatX a;
};
BaseGenerator projected_generator(const SnakeboardParams& p, const VecX& q, double t,
                                  const MatX& u) {
  SnakeboardSystem sys{p};
  SnakeboardMetric g{p};
  ConstraintForms<SnakeboardSystem> al{sys};
  const double s2 = p.sigma * p.sigma;
  VecX U = snakeboard_gait_velocity(p, t);
  VecX hlU = nh_horizontal_lift<double>(sys, q, U);
  BaseGenerator G;
  G.b.resize(2);
  G.a.resize(2, 2);
  for (int i = 0; i < 2; ++i) {
    auto fi = [i](const auto& r) { return r(i); };
    G.b(i) = s2 * constrained_generator_hessian(g, al, fi, q, u) + hlU(i);
    for (int j = 0; j < 2; ++j) {
      auto fij = [i, j, &q](const auto& r) { return (r(i) - q(i)) * (r(j) - q(j)); };
      G.a(i, j) = s2 * constrained_generator_hessian(g, al, fij, q, u);
    }
  }
  return G;
}

struct Closed {
  double a, b, c, eps, eta, dth_a, dth_b;
};
Closed closed_forms(const SnakeboardParams& p, const VecX& q) {
  VecX sv = snakeboard_s(p, q);
  MatX Ds = ad::jacobian([&](const auto& y) { return snakeboard_s(p, y); }, q);
  Closed c;
  c.a = sv(2);
  c.b = sv(3);
  c.c = sv(4);
  c.eps = p.m * (c.a * c.a + c.b * c.b) + p.K() * c.c * c.c;
  c.eta = p.Jpsi * (1.0 - p.Jpsi * c.c * c.c / c.eps);
  c.dth_a = Ds(2, 4);
  c.dth_b = Ds(3, 4);
  return c;
}

// ------------------------------------------------------------------ e:sb_X
Result check_sb_X(const Context& ctx) {
  auto rng = ctx.rng();
  const int npts = ctx.quick ? 60 : 400;
  auto res = Extremum::max("derived vs corrected (drift, diffusion)");
  auto frame = Extremum::max("generator in two bases");
  auto lift = Extremum::max("|T pi hl(U) - U|");
  auto basic = Extremum::max("fibre dependence of the projected generator");
  auto gap = Extremum::min("relative gap of the printed diffusion", 1e300);
  auto gap_sigma = Extremum::min("relative gap of the print when sigma = 1", 1e300);
  auto kappa = Extremum::max("condition of the solves");
  for (int k = 0; k < npts; ++k) {
    Sample s = random_sample(rng);
    kappa.add(snakeboard_kappa(s.p, s.q));
    SnakeboardMetric g{s.p};
    MatX mu = g(s.q);
    BaseGenerator G1 =
        projected_generator(s.p, s.q, s.t, orthonormal_basis(mu, MatX::Identity(5, 5)));
    BaseGenerator G2 =
        projected_generator(s.p, s.q, s.t, orthonormal_basis(mu, random_rotation(rng, 5)));
    frame.add(max_abs(G1.b - G2.b) + max_abs(G1.a - G2.a));
    // The same base point, another point of the fibre (x, y, θ moved): the
    // projected generator must not change (it is a diffusion on M).
    VecX q2 = s.q;
    q2(2) += 1.3;
    q2(3) -= 0.7;
    q2(4) += 0.9;
    if (snakeboard_singular_distance(q2) >= kDelta) {
      BaseGenerator G3 =
          projected_generator(s.p, q2, s.t, orthonormal_basis(g(q2), MatX::Identity(5, 5)));
      basic.add(max_abs(G1.b - G3.b) + max_abs(G1.a - G3.a));
    }
    SnakeboardSystem sys{s.p};
    VecX U = snakeboard_gait_velocity(s.p, s.t);
    lift.add(max_abs(VecX(nh_horizontal_lift<double>(sys, s.q, U).head(2)) - U));
    const Closed c = closed_forms(s.p, s.q);
    const double s2 = s.p.sigma * s.p.sigma;
    // Corrected e:sb_X: δX = U δt + σ Jφ^{-1/2} δW¹ ∂φ + σ η^{-1/2} δW² ∂ψ
    // (no Itô correction: the ψ-noise depends on φ only).
    MatX a_c = MatX::Zero(2, 2);
    a_c(0, 0) = s2 / s.p.Jphi;
    a_c(1, 1) = s2 / c.eta;
    const double scale = max_abs(a_c) + max_abs(U);
    res.add((max_abs(G1.b - U) + max_abs(G1.a - a_c)) / scale);
    // Printed: Jψ^{-1/2} δW¹ ∂φ + η^{-1/2} δW² ∂ψ, no σ.
    MatX a_p = MatX::Zero(2, 2);
    a_p(0, 0) = 1.0 / s.p.Jpsi;
    a_p(1, 1) = 1.0 / c.eta;
    gap.add(max_abs(a_p - G1.a) / max_abs(G1.a));
    // Even at σ = 1 the print is wrong unless Jφ = Jψ.
    gap_sigma.add(std::abs(1.0 / s.p.Jpsi - 1.0 / s.p.Jphi) * s.p.Jphi);
  }
  // AD second derivatives (exact up to rounding) through the KKT and Π
  // solves, n = 5, κ measured (worst over the points).
  const tol::Tol tol_id = tol::algebraic(5, kappa);
  Checks c;
  c.evidence("derived generator of X = corrected e:sb_X", Method::closed_form, res, tol_id,
             "σ²A_nh + hl(U) on φ, ψ and centred products vs drift U, diffusion diag(σ²/Jφ, "
             "σ²/η(φ)); relative to "
             "|a| + |U|");
  c.evidence("same generator in two orthonormal bases", Method::other_formula, frame, tol_id,
             "L^{-T} of μ = LLᵀ, and rotated by a random O");
  c.evidence("projected generator independent of the fibre point", Method::other_formula, basic,
             tol_id, "(x, y, θ) moved by (1.3, −0.7, 0.9)");
  c.consistency("Tπ hl(U) = U", lift, tol_id, "a constraint of the lift's KKT system");
  std::ostringstream pg;
  pg << "min over points of the relative gap of the printed diffusion matrix (noise J_psi^{-1/2} "
        "dW^1 d_phi + "
        "eta^{-1/2} dW^2 d_psi, no sigma); required > "
     << kPrintGap;
  c.printed("printed e:sb_X (rejected only if it fails at every point)", gap, tol_id.value,
            kPrintGap, pg.str());
  std::ostringstream gs;
  gs << "with sigma = 1 the print would still be wrong by |1/Jpsi - 1/Jphi| Jphi >= "
     << gap_sigma.value();
  c.info("print at sigma = 1", gs.str());
  std::ostringstream os;
  os << npts << " random (parameters, gait, sigma in [0.05, 1], t in [0, 10], q with |cos phi| >= "
     << kDelta << "), " << ctx.seed_line()
     << ". Derived from the frame-free generator of constrained Brownian motion (times sigma^2) "
        "plus hl(U) applied"
        " to phi, psi and centred products";
  return c.result(os.str());
}

// ------------------------------------------------------------------ e:XIto
Result check_XIto(const Context& ctx) {
  auto rng = ctx.rng();
  const int npts = ctx.quick ? 60 : 400;
  auto res_drift = Extremum::max("Ito drift: derived vs corrected");
  auto res_diff = Extremum::max("diffusion: derived vs sigma^2 (u1 u1^T + u2 u2^T)");
  auto res_engine = Extremum::max("Ito drift of the shipped X^h equation vs derived");
  auto gap = Extremum::min("relative gap of the printed Ito drift", 1e300);
  auto relgap_term = Extremum::min("printed sigma^2 term / derived", 1e300);
  auto relgap_term_max = Extremum::max("printed sigma^2 term / derived");
  auto kappa = Extremum::max("condition of the solves");
  for (int k = 0; k < npts; ++k) {
    Sample s = random_sample(rng);
    kappa.add(snakeboard_kappa(s.p, s.q));
    SnakeboardSystem sys{s.p};
    SnakeboardMetric g{s.p};
    const MatX mu = g(s.q);
    BaseGenerator G =
        projected_generator(s.p, s.q, s.t, orthonormal_basis(mu, random_rotation(rng, 5)));
    MatX H = nh_horizontal_lift_matrix<double>(sys, s.q);  // 5×2
    // (DH_j)[H_i] by AD of q ↦ vec H(q).
    auto vecH = [&](const auto& y) {
      using S = typename std::decay_t<decltype(y)>::Scalar;
      Mat<S> Hy = nh_horizontal_lift_matrix<S>(sys, y);
      Vec<S> v(10);
      for (int j = 0; j < 2; ++j) v.segment(5 * j, 5) = Hy.col(j);
      return v;
    };
    MatX J = ad::jacobian(vecH, s.q);  // 10×5
    VecX drift = H * G.b;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) drift += 0.5 * G.a(i, j) * (J.middleRows(5 * j, 5) * H.col(i));
    MatX diff = H * G.a * H.transpose();
    // Printed (and corrected) closed forms.
    const Closed c = closed_forms(s.p, s.q);
    const VecX U = snakeboard_gait_velocity(s.p, s.t);
    const double s2 = s.p.sigma * s.p.sigma;
    auto closed = [&](double coef) {
      VecX d(5);
      d(0) = U(0);
      d(1) = U(1);
      d(2) = -s.p.Jpsi * c.a * c.c / c.eps * U(1) + coef * c.dth_a;
      d(3) = -s.p.Jpsi * c.b * c.c / c.eps * U(1) + coef * c.dth_b;
      d(4) = -s.p.Jpsi * c.c * c.c / c.eps * U(1);
      return d;
    };
    const double printed_coef = s2 * c.c * c.c * c.c / (2.0 * c.eta * c.eps * c.eps);
    const double corrected_coef = s.p.Jpsi * s.p.Jpsi * printed_coef;
    VecX d_c = closed(corrected_coef), d_p = closed(printed_coef);
    const double scale = max_abs(d_c) + max_abs(diff);
    res_drift.add(max_abs(drift - d_c) / scale);
    MatX Uf = snakeboard_frame_printed(s.p, s.q);
    res_diff.add(max_abs(diff - s2 * Uf.leftCols(2) * Uf.leftCols(2).transpose()) / scale);
    gap.add(max_abs(d_p - drift) / scale);
    if (std::abs(corrected_coef * c.dth_a) + std::abs(corrected_coef * c.dth_b) > 1e-8) {
      relgap_term.add(printed_coef / corrected_coef);
      relgap_term_max.add(printed_coef / corrected_coef);
    }
    // The shipped X^h equation (rows 5..9 of snakeboard_joint_system's
    // drift and noise): its Itô drift is the Stratonovich drift + ½ΣDX_iX_i.
    auto sde = stochastic::make_sde(kSnakeboardJointDim, 3, stochastic::NoiseClass::general,
                                    stochastic::Calculus::stratonovich, SnakeboardJointDrift{s.p},
                                    SnakeboardJointNoise{s.p});
    VecX x = snakeboard_joint_start(s.q);
    VecX ito = sde.drift(s.t, x) + stochastic::stratonovich_correction(sde, s.t, x);
    res_engine.add(max_abs(VecX(ito.segment(5, 5)) - drift) / scale);
  }
  const tol::Tol tol_id = tol::algebraic(5, kappa);  // AD through the KKT and Π solves, κ measured
  Checks c;
  c.evidence("Itô drift of X^h = corrected e:XIto", Method::closed_form, res_drift, tol_id,
             "b^i H_i + ½ a^ij (DH_j) H_i from the derived generator of X and the generic lift H_i "
             "= hl(∂_i) by AD; "
             "relative to |drift| + |diffusion|");
  c.evidence("diffusion of X^h = σ²(u1 u1ᵀ + u2 u2ᵀ) of the printed frame", Method::other_formula,
             res_diff, tol_id, "relative");
  c.evidence("shipped X^h equation's Itô drift = derived", Method::other_formula, res_engine,
             tol_id, "snakeboard_joint_system rows 5..9, Stratonovich + AD correction; relative");
  std::ostringstream pg;
  pg << "printed/derived coefficient in [" << relgap_term.value() << ", " << relgap_term_max.value()
     << "] = 1/Jpsi^2 (the print lacks the factor Jpsi^2 of nabla_u2 u2); |min - 1| required > "
     << kPrintGap << "; relative gap of the printed drift at least " << gap.value()
     << " (zero only where d_theta a = d_theta b = 0)";
  c.printed("printed σ² term c³/(2ηε²) ∂_θ a of e:XIto", std::abs(relgap_term.value() - 1.0),
            tol_id.value, kPrintGap, pg.str());
  std::ostringstream os;
  os << npts << " random (parameters, gait, sigma, t, q with |cos phi| >= " << kDelta << "), "
     << ctx.seed_line();
  return c.result(os.str());
}

// ------------------------------------------------------------------ e:E[g]
Result check_Eg(const Context& ctx) {
  auto rng = ctx.rng();
  std::uniform_real_distribution<double> Ug(-3.0, 3.0);
  const int npts = ctx.quick ? 150 : 1000;
  auto res_struct = Extremum::max("connection: A u1, A u2, (A u3)_Q - u3, A V - I");
  auto res = Extremum::max("derived vs corrected closed form");
  auto gap = Extremum::min("relative gap of the printed derivative", 1e300);
  auto trans_ratio = Extremum::max("|printed translation / derived translation - sqrt(eps)|");
  auto rot_rate = Extremum::max("rotation block decay rate sigma^2 c^2/(2 eps)");
  auto literal_gap = Extremum::max("literal b(phi, psi) vs b(phi, theta)");
  auto shipped = Extremum::max("shipped smooth mean generator vs generic");
  auto kappa = Extremum::max("condition of the solves");
  for (int k = 0; k < npts; ++k) {
    Sample s = random_sample(rng);
    kappa.add(snakeboard_kappa(s.p, s.q));
    SnakeboardSystem sys{s.p};
    MatX A = nh_connection_matrix<double>(sys, s.q);
    MatX Uf = snakeboard_frame_printed(s.p, s.q);
    MatX V = sys.action_generators<double>(s.q);
    res_struct.add(max_abs(A * Uf.col(0)) + max_abs(A * Uf.col(1)) +
                   max_abs(V * (A * Uf.col(2)) - Uf.col(2)) +
                   max_abs(A * V - MatX::Identity(3, 3)));
    MatX M = snakeboard_mean_generator(s.p, s.t, s.q);
    // The shipped smooth closed form (what snakeboard_joint_system runs).
    shipped.add(max_abs(snakeboard_mean_generator_smooth(s.p, s.q) - M) /
                (max_abs(M) + s.p.sigma * s.p.sigma));
    VecX abg(3);
    abg << Ug(rng), Ug(rng), Ug(rng);
    MatX g0 = MatX::Identity(3, 3);
    g0(0, 0) = std::cos(abg(2));
    g0(0, 1) = -std::sin(abg(2));
    g0(1, 0) = std::sin(abg(2));
    g0(1, 1) = std::cos(abg(2));
    g0(0, 2) = abg(0);
    g0(1, 2) = abg(1);
    MatX dg = g0 * M;  // d/dt E[g] at E[g] = g0
    const Closed c = closed_forms(s.p, s.q);
    const double s2 = s.p.sigma * s.p.sigma, x = s.q(2), y = s.q(3);
    MatX Mc = MatX::Zero(3, 3);
    Mc(0, 0) = Mc(1, 1) = -c.c * c.c;
    Mc(0, 2) = -c.c * (c.b - x * c.c);
    Mc(1, 2) = c.c * (c.a + y * c.c);
    Mc *= s2 / (2.0 * c.eps);
    const double scale = max_abs(dg) + s2;
    res.add(max_abs(dg - g0 * Mc) / scale);
    VecX pr = snakeboard_mean_printed_rhs(s.p, s.q, abg);
    MatX dp = MatX::Zero(3, 3);
    dp(0, 0) = -std::sin(abg(2)) * pr(2);
    dp(0, 1) = -std::cos(abg(2)) * pr(2);
    dp(1, 0) = std::cos(abg(2)) * pr(2);
    dp(1, 1) = -std::sin(abg(2)) * pr(2);
    dp(0, 2) = pr(0);
    dp(1, 2) = pr(1);
    gap.add(max_abs(dp - dg) / scale);
    // The printed translation is the derived one times sqrt(eps).
    VecX td = dg.block(0, 2, 2, 1);
    if (td.norm() > 1e-6) trans_ratio.add((pr.head(2) - std::sqrt(c.eps) * td).norm() / td.norm());
    rot_rate.add(s2 * c.c * c.c / (2.0 * c.eps));
    literal_gap.add(max_abs(snakeboard_mean_printed_rhs(s.p, s.q, abg, true) - pr));
  }
  const tol::Tol tol_id = tol::algebraic(5, kappa);  // KKT and VᵀμV solves, κ measured
  Checks c;
  c.evidence("prop:mean-re with the generic connection = corrected e:E[g]", Method::closed_form,
             res, tol_id,
             "E[g](A(hl U) + ½Σ_a (σ A u_a)²) vs E[g] σ²/(2ε) [[−c², 0, −c(b − x c)], [0, −c², c(a "
             "+ y c)], [0, 0, 0]]; "
             "relative to |dg| + σ²");
  c.evidence("printed frame: u1, u2 horizontal, u3 vertical for the generic connection",
             Method::other_formula, res_struct, tol_id,
             "|A u1| + |A u2| + |(A u3)_Q − u3| + |A V − I|");
  c.evidence("shipped smooth mean generator = generic derivation", Method::other_formula, shipped,
             tol_id,
             "snakeboard_mean_generator_smooth (what snakeboard_joint_system runs); relative");
  c.evidence("printed translation = √ε × derived", Method::closed_form, trans_ratio, tol_id,
             "the print's σ² c/(2√ε) for σ² c/(2ε); relative to the derived translation");
  std::ostringstream pg;
  pg << "min over points of the relative gap of the printed derivative, required > " << kPrintGapEg
     << "; (ii) the print sets d gamma/dt = 0 and keeps E[g] in SE(2), but the linear part "
        "contracts at the rate "
        "sigma^2 c^2/(2 eps) (up to "
     << rot_rate.value()
     << " here); (iii) the literal b(phi, psi) vs b(phi, theta) changes the value by up to "
     << literal_gap.value();
  c.printed("printed e:E[g] (rejected only if it fails at every point)", gap, tol_id.value,
            kPrintGapEg, pg.str());
  std::ostringstream os;
  os << npts << " random (parameters, gait, sigma, t, q with |cos phi| >= " << kDelta
     << ", E[g] = (a, b, gamma) in SE(2)), " << ctx.seed_line()
     << ". The Monte Carlo of e:Z checks the derived ODE";
  return c.result(os.str());
}

// ------------------------------------------------------------------ e:Z
// Observables of the joint state: 0,1 Γ − Z; 2,3 Γ − Z_printed; 4,5 Γ − X^h
// (E[g] = e); 6,7 Γ (x, y); 8,9 Z (x, y).
void observe_joint(double, const VecX& x, VecX& y) {
  y.resize(10);
  const double xh = x(7), yh = x(8);
  const double zx = x(10) * xh + x(11) * yh + x(12), zy = x(13) * xh + x(14) * yh + x(15);
  const double ga = x(18);
  const double px = std::cos(ga) * xh - std::sin(ga) * yh + x(16),
               py = std::sin(ga) * xh + std::cos(ga) * yh + x(17);
  y << x(2) - zx, x(3) - zy, x(2) - px, x(3) - py, x(2) - xh, x(3) - yh, x(2), x(3), zx, zy;
}

Result check_Z(const Context& ctx) {
  SnakeboardParams p;  // built-in defaults
  p.sigma = 0.3;
  VecX q0(5);
  q0 << 0.0, 0.0, 3.0, -2.0, 0.5;  // away from the origin: see the detail
  // The joint state on the batch engine (SnakeboardJointSde: the functors
  // of snakeboard_joint_system on SIMD lanes, Euler–Heun).
  stochastic::EnsembleOptions o;
  o.paths = ctx.quick ? 10000 : 100000;
  const int steps = ctx.quick ? 100 : 200;
  o.t_end = ctx.quick ? 2.0 : 4.0;
  for (int i = 1; i <= 4; ++i) o.times.push_back(o.t_end * i / 4.0);
  o.threads = 0;
  o.seed = ctx.seed;
  o.steps = 2 * steps;
  // A fine member (2·steps) and a coarsen-2 member (steps) on the same
  // Brownian path: y = (the fine observables (10), coarse − fine of Γ − Z (2)).
  // Euler–Heun is weak order 1, so the fine bias is about coarse − fine, and
  // on one path that difference has a standard error far below the marginal
  // one (formerly the coarse run used an independent stream, and the budget
  // carried 2√(se_c² + se_f²)).
  const stochastic::CoupledObserve pair_observe = [](double t, const std::vector<VecX>& x,
                                                     const std::vector<VecX>&, VecX& y) {
    VecX yf, yc;
    observe_joint(t, x[0], yf);
    observe_joint(t, x[1], yc);
    y.resize(12);
    y << yf, yc(0) - yf(0), yc(1) - yf(1);
  };
  const auto fine = snakeboard_joint_batch_pair(p, snakeboard_joint_start(q0), o, pair_observe, 12);
  const double k = tol::kSigma;
  auto worst = Extremum::max("|E[Gamma - Z]| / (k se + bias)");
  auto bias_max = Extremum::max("bias budget");
  auto se_max = Extremum::max("se of Gamma - Z");
  // In acceptance bands of the derived form's comparison at the same time
  // and coordinate, k se + bias (issue 22 item 3: a power test rejects by
  // >= 3 bands, the rule of the printed forms).
  auto pw_printed = Extremum::max("|E[Gamma - Z_printed]| / (k se + bias)");
  auto pw_naive = Extremum::max("|E[Gamma - X^h]| / se");
  double w_est = 0, w_se = 0, w_bias = 0;
  std::ostringstream tab;
  for (std::size_t i = 0; i < o.times.size(); ++i) {
    for (int c = 0; c < 2; ++c) {
      const double m = fine.mean(i, c), se = fine.stderr_(i, c);
      const double bias = std::abs(fine.mean(i, 10 + c)) + 2.0 * fine.stderr_(i, 10 + c);
      const double ratio = std::abs(m) / (k * se + bias);
      if (!(ratio <= worst.value())) {
        w_est = m;
        w_se = se;
        w_bias = bias;
      }
      worst.add(ratio);
      bias_max.add(bias);
      se_max.add(se);
      pw_printed.add(std::abs(fine.mean(i, 2 + c)) / (k * se + bias));
      pw_naive.add(std::abs(fine.mean(i, 4 + c)) / fine.stderr_(i, 4 + c));
    }
    tab << " t=" << o.times[i] << ": E Gamma (" << fine.mean(i, 6) << ", " << fine.mean(i, 7)
        << "), E Z (" << fine.mean(i, 8) << ", " << fine.mean(i, 9) << "), E[Gamma - Z] ("
        << fine.mean(i, 0) << " +- " << fine.stderr_(i, 0) << ", " << fine.mean(i, 1) << " +- "
        << fine.stderr_(i, 1) << "), E[Gamma - "
        << "Z_printed] (" << fine.mean(i, 2) << ", " << fine.mean(i, 3) << "), P(tau <= t) "
        << fine.p_stopped(i) << " +- " << fine.p_stopped_stderr(i) << ";";
  }
  std::ostringstream os;
  os << "Direct Monte Carlo of Gamma^u (e:sb_gamma_u) and of (X^h, E[g|X]) (the mean "
        "reconstruction ODE of "
        "e:E[g] as derived, along each path of X^h) with common random numbers in one state "
        "(SnakeboardJointSde; Gamma^u and X^h share W1, W2), Euler-Heun on the batch engine; "
        "built-in "
        "parameters with sigma = "
     << p.sigma
     << ", start (phi, psi, x, y, theta) = (0, 0, 3, -2, 0.5) (the identity holds from any start; "
        "away "
        "from the origin the linear part of E[g] acts on a long vector, which gives the check "
        "power "
        "against the print), "
     << o.paths << " paths at " << 2 * steps << " steps (fine, " << ctx.seed_line() << ") and "
     << steps << " steps (a coarsen-2 member on the same Brownian paths, run_batch_coupled) on [0, "
     << o.t_end << "]; paths stop at |cos phi| < delta = " << p.delta
     << " and means are conditional on survival (survival depends on W1 only, so E[Gamma 1_surv] = "
        "E[Z 1_surv]). Z = E[g|X] (x^h, y^h, 1)^T in homogeneous coordinates (E[g] is affine, not "
        "in SE(2)); "
        "theta is not reconstructed this way."
     << tab.str();
  Checks c;
  std::ostringstream ev;
  ev << "worst of " << 2 * o.times.size() << " comparisons (x, y at " << o.times.size()
     << " times) by |E[Gamma - Z]| / (k se + bias), bias = |coarse - fine| + 2 se(diff); worst "
        "ratio "
     << worst.value() << ", max bias " << bias_max.value() << ", max se " << se_max.value();
  c.guard("every comparison finite", std::isfinite(worst.value()),
          "a NaN ratio would hide behind a finite worst");
  c.evidence_stat("E[Gamma_t] = E[E[g_t|X] X^h_t] (derived e:E[g])", Method::monte_carlo, w_est,
                  0.0, w_se, k, w_bias, ev.str());
  // Power is required against the print only; E[g] = e is reported (the
  // board's fibre motion is small at this sigma, so it is rejected weakly).
  c.power("printed e:E[g] ODE rejected", pw_printed, 3.0,
          "max over times and x, y of |E[Gamma - Z_printed]| / (k se + bias), in acceptance bands "
          "of the derived form's comparison there; threshold 3 bands");
  std::ostringstream nv;
  nv << "with E[g] = e (no reconstruction) |E[Gamma - X^h]| reaches " << pw_naive.value() << " se";
  c.info("no reconstruction", nv.str());
  // Dropped paths (verify/budget.hpp's rule: budget them, or show that no
  // budget is needed).  The stop |cos phi| < delta is an event of the phi
  // path, which is X-measurable (phi is a coordinate of X^h, driven by W1
  // alone), and Z = E[g|X] X^h; so E[(Gamma - Z) 1{tau > t}] =
  // E[(E[g|X] - E[g|X]) X^h 1{tau > t}] = 0 exactly: the conditional mean
  // that the check tests is zero on survivors too, at any P(tau <= t).  The
  // coupled run stops a path when either member's phi leaves the band; the
  // coarse member's phi is a function of the same W1 path, so the joint
  // stop is X-measurable as well.
  std::ostringstream dp;
  dp << "P(tau <= t) up to " << fine.p_stopped(fine.p_stopped.size() - 1)
     << " (the fine or the coarse member's phi); no survival-bias budget: the stop is "
        "X-measurable (both phi paths are functions of W1), so the identity holds conditionally "
        "on it";
  c.info("dropped paths", dp.str());
  c.printed_as("E[Gamma_t] = E[E[g_t|X] X^h_t] (derived e:E[g])");
  return c.result(os.str());
}

}  // namespace

void register_snakeboard_claims(Registry& r) {
  r.add_check(
      "e:sb_X", Kind::identity, check_sb_X, __FILE__,
      Erratum{
          "e:sb_X: dX = (U_phi + U_psi) dt + J_psi^{-1/2} dW^1 d_phi + eta(X)^{-1/2} dW^2 d_psi",
          "dX = (U_phi + U_psi) dt + sigma J_phi^{-1/2} dW^1 d_phi + sigma eta(phi)^{-1/2} dW^2 "
          "d_psi "
          "(the noise strength sigma of e:sb_cbm is dropped, and the phi-noise has J_phi, the "
          "metric "
          "coefficient of d phi, not J_psi); Stratonovich and Ito forms coincide",
          "Generator of constrained Brownian motion (frame-free form, two orthonormal bases) "
          "applied "
          "to functions of (phi, psi) at random parameters and points, plus the generic horizontal "
          "lift of the control; see the claim detail"});
  r.add_check(
      "e:XIto", Kind::identity, check_XIto, __FILE__,
      Erratum{
          "e:XIto: the sigma^2 terms of the x- and y-rows are sigma^2 c^3/(2 eta eps^2) d_theta a "
          "and "
          "sigma^2 c^3/(2 eta eps^2) d_theta b",
          "sigma^2 J_psi^2 c^3/(2 eta eps^2) d_theta a and sigma^2 J_psi^2 c^3/(2 eta eps^2) "
          "d_theta b "
          "(the Ito correction 1/2 sigma^2 nabla_{u2} u2 = 1/2 sigma^2 (Du2)u2 carries the J_psi^2 "
          "of "
          "the printed nabla_{u2} u2); the other rows are right",
          "Ito drift of the horizontal lift of the derived e:sb_X by AD of the generic horizontal "
          "lift, and the Stratonovich-to-Ito correction of the shipped X^h equation by AD, at "
          "random "
          "parameters and points; see the claim detail"});
  r.add_check(
      "e:E[g]", Kind::identity, check_Eg, __FILE__,
      Erratum{
          "e:E[g]: d/dt (a_t, b_t, gamma_t) = sigma^2 c/(2 sqrt(eps)) (-(a + y c) sin gamma - (b - "
          "x c) "
          "cos gamma, (a + y c) cos gamma - (b(phi_t, psi_t) - x c) sin gamma, 0) with E[g_t] = "
          "(a_t, "
          "b_t, gamma_t) in SE(2)",
          "E[g_t] is an affine 3x3 matrix that leaves SE(2): d/dt E[g] = E[g] sigma^2/(2 eps) "
          "[[-c^2, 0, "
          "-c(b - x c)], [0, -c^2, c(a + y c)], [0, 0, 0]] with a, b, c at (phi_t, theta_t) and "
          "(x, "
          "y) = (x_t, y_t) of X^h. At E[g] in SE(2) the translation rows are the printed ones "
          "divided "
          "by sqrt(eps) (sigma^2 c/(2 eps), not sigma^2 c/(2 sqrt eps)), the linear part contracts "
          "at "
          "the rate sigma^2 c^2/(2 eps) instead of staying a rotation, and b(phi_t, psi_t) is a "
          "misprint for b(phi_t, theta_t)",
          "prop:mean-re with the generic connection form of H = D cap (D cap V)^perp and the "
          "printed "
          "frame (verified horizontal/vertical), at random parameters and points; Monte Carlo of "
          "e:Z "
          "(E[Gamma_t] = E[E[g_t|X] X^h_t] with this ODE, and rejected with the printed one)"});
  r.add_check("e:Z", Kind::statistical, check_Z, __FILE__);
}

}  // namespace nhdiff::verify
