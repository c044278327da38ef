// Mechanics claims of the examples: e:sb_cbm (deterministic parts, the
// snakeboard) and ex:chaplygin-ball (deterministic half: β exact, N).
#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

#include "claims_mechanics_common.hpp"
#include "eigen_reduce.hpp"
#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/nh_model.hpp"
#include "nhdiff/mechanics/systems/chaplygin_ball.hpp"
#include "nhdiff/mechanics/systems/snakeboard.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/tolerance.hpp"
#include "symbolic_anchors.hpp"

namespace nhdiff::verify {
namespace {

using namespace nhdiff::mechanics;
using namespace mcheck;

// ---- sub-check helpers (issue #8 items 3 and 6) ----------------------------

/// The committed SymPy derivation of the snakeboard's constraint forms
/// (verify/symbolic/snakeboard_constraints.py, out/snakeboard_constraints.json):
/// ω1, ω2 and the printed ω2 at six (q, r).
struct SnakeAnchorPoint {
  VecX q;
  double r = 0;
  VecX omega1, omega2, omega2_printed;
};

const std::vector<SnakeAnchorPoint>& snake_anchor() {
  static const std::vector<SnakeAnchorPoint> pts = [] {
    const auto j = nlohmann::json::parse(symbolic_anchor_json("snakeboard_constraints"));
    auto vec = [](const nlohmann::json& a) {
      const auto v = a.get<std::vector<double>>();
      return VecX(Eigen::Map<const VecX>(v.data(), static_cast<Eigen::Index>(v.size())));
    };
    std::vector<SnakeAnchorPoint> out;
    for (const auto& e : j.at("numbers").at("forms_at_points")) {
      SnakeAnchorPoint p;
      p.q = vec(e.at("q"));
      p.r = e.at("r").get<double>();
      p.omega1 = vec(e.at("omega1"));
      p.omega2 = vec(e.at("omega2"));
      p.omega2_printed = vec(e.at("omega2_printed"));
      if (p.q.size() != 5 || p.omega1.size() != 5 || p.omega2.size() != 5 ||
          p.omega2_printed.size() != 5)
        throw std::runtime_error(
            "snakeboard_constraints anchor: q and the forms must have 5 entries");
      out.push_back(p);
    }
    if (out.empty()) throw std::runtime_error("snakeboard_constraints anchor: no points");
    return out;
  }();
  return pts;
}

Result check_sb_cbm(const Context& ctx) {
  auto rng = ctx.rng();
  std::uniform_real_distribution<double> U(-3.2, 3.2), F(0.5, 2.0);
  const int npts = ctx.quick ? 150 : 1000;
  const double delta = 0.1;  // sample points keep |cos φ| ≥ δ
  auto res_span_printed = Extremum::max("printed |omega(u_a)|");
  auto res_span = Extremum::max("|omega(u_a)|");
  auto res_orth = Extremum::max("|u^T mu u - I|");
  auto res_nab1 = Extremum::max("|nabla_u1 u1|");
  auto res_perp = Extremum::max("|Pi nabla_ua ua|");
  auto res_closed = Extremum::max("closed forms of nabla_ua ua vs AD");
  auto res_pinab = Extremum::max("|Pi ua - ua|");
  auto scale = Extremum::max("size of the entries (frame, mu, nabla u)", 1.0);
  auto kappa = Extremum::max("cond(mu), cond of Pi's Gram matrix", 1.0);
  int n = 0;
  for (int s = 0; s < npts; ++s) {
    SnakeboardParams p;
    p.m *= F(rng);
    p.Jphi *= F(rng);
    p.Jpsi *= F(rng);
    p.Jtheta *= F(rng);
    p.r *= F(rng);
    VecX q(5);
    do {
      for (int i = 0; i < 5; ++i) q(i) = U(rng);
    } while (snakeboard_singular_distance(q) < delta);
    auto m = make_snakeboard_nh_model(p);
    m->check_rank(q);  // rank D = 3 here (throws otherwise)
    MatX Up = snakeboard_frame_printed(p, q);
    MatX Wp = snakeboard_forms(p, q, /*printed_sign=*/true), W = snakeboard_forms(p, q);
    res_span_printed.add(max_abs(Wp * Up));
    res_span.add(max_abs(W * Up));
    MatX mu = m->metric(q);
    res_orth.add(max_abs(Up.transpose() * mu * Up - MatX::Identity(3, 3)));
    MatX Nab =
        snakeboard_frame_covariant(p, q);  // columns ∇_{u_a}u_a (geometry's covariant_derivative)
    MatX Pi = m->projection(q);
    res_nab1.add(max_abs(Nab.col(0)));
    res_perp.add(max_abs(Pi * Nab));
    // Π∇_{Πu_a}u_a with Π u_a computed (not assumed equal to u_a).
    res_pinab.add(max_abs((Pi * Up) - Up));
    // printed closed forms: ∇u2u2 = Jψ²c³/(η ε²)(∂θa ∂x + ∂θb ∂y), ∇u3u3 = (c/ε)(∂θa ∂x + ∂θb ∂y)
    VecX sv = snakeboard_s(p, q);
    MatX Ds = ad::jacobian([&](const auto& y) { return snakeboard_s(p, y); }, q);
    const double a = sv(2), b = sv(3), c = sv(4);
    const double eps = p.m * (a * a + b * b) + p.K() * c * c;
    const double eta = p.Jpsi * (1.0 - p.Jpsi * c * c / eps);
    VecX dth = VecX::Zero(5);
    dth(2) = Ds(2, 4);
    dth(3) = Ds(3, 4);
    VecX n2 = p.Jpsi * p.Jpsi * c * c * c / (eta * eps * eps) * dth, n3 = c / eps * dth;
    res_closed.add(max_abs(Nab.col(1) - n2));
    res_closed.add(max_abs(Nab.col(2) - n3));
    scale.add(
        max_of({max_abs(Up) * max_abs(Up) * max_abs(mu), max_abs(W) * max_abs(Up), max_abs(Nab)}));
    kappa.add(max_of({cond(mu), cond_gram(W, mu)}));
    ++n;
  }
  // The committed SymPy derivation: the forms at its six (q, r).
  auto res_sym = Extremum::max("forms vs SymPy anchor");
  auto res_sym_printed = Extremum::max("printed forms vs SymPy anchor's printed omega_2");
  for (const auto& a : snake_anchor()) {
    SnakeboardParams p;
    p.r = a.r;
    const MatX W = snakeboard_forms(p, a.q), Wp = snakeboard_forms(p, a.q, /*printed_sign=*/true);
    res_sym.add(max_of(
        {max_abs(W.row(0).transpose() - a.omega1), max_abs(W.row(1).transpose() - a.omega2)}));
    res_sym_printed.add(max_abs(Wp.row(1).transpose() - a.omega2_printed));
  }
  // The singular set: the rank check reports it, and the printed forms give
  // an integrable D.
  bool reported = false;
  {
    auto m = make_snakeboard_nh_model(SnakeboardParams{});
    VecX q(5);
    q << M_PI / 2, 0.3, 0.1, -0.2, 0.7;
    try {
      m->check_rank(q);
    } catch (const DomainError&) {
      reported = true;
    }
  }
  VecX q0(5);
  q0 << 0.4, 0.1, 0.2, -0.3, 0.9;
  const double frob_printed =
      make_snakeboard_nh_model(SnakeboardParams{}, true)->frobenius_defect(q0);
  const double frob = make_snakeboard_nh_model(SnakeboardParams{})->frobenius_defect(q0);
  // Closed forms and AD first derivatives of O(1) trigonometric entries
  // (~10^3 flops on numbers of the measured size), through the solves of
  // μ^{-1} and Π (size 5, measured condition).
  const tol::Tol t = plus(tol::rounding(1e3, scale), tol::algebraic(5, kappa, scale));
  // The anchor: SymPy evaluated the same trigonometric entries to 16 digits
  // (~10 roundings of O(1) numbers per entry, on both sides).
  const tol::Tol t_sym = tol::rounding(20, 1.0);
  // A D that is integrable has Frobenius defect 0 up to rounding (the
  // printed forms: ~1e-15); a non-holonomic one an O(r) bracket defect.
  // 1e-3 lies ten decades above the rounding and two below r = 0.5.
  const double kFrobFloor = 1e-3;
  Checks c;
  c.guard("singular set cos(phi) = 0 reported by the rank check", reported);
  c.evidence("corrected omega_1, omega_2 annihilate the printed u_a", Method::closed_form, res_span,
             t, "omega_2 = -sin(theta - phi) dx + cos(theta - phi) dy + r cos(phi) d theta");
  c.evidence(
      "forms = SymPy anchor (contact geometry of the two axles)", Method::symbolic, res_sym, t_sym,
      std::to_string(snake_anchor().size()) +
          " (q, r) of verify/symbolic/snakeboard_constraints.py (out/snakeboard_constraints.json): "
          "omega_1, "
          "omega_2 derived from the lateral velocity of the axle midpoints, without using s");
  c.consistency("printed omega_2 as the anchor reads it", res_sym_printed, t_sym,
                "snakeboard_forms(printed_sign) = omega2_printed of the anchor: it shows the print "
                "is coded as printed, not that anything is right (issue 22 item 5)");
  c.evidence("u_a orthonormal for mu", Method::closed_form, res_orth, t, "|u^T mu u - I|");
  c.evidence("nabla_u1 u1 = 0", Method::closed_form, res_nab1, t,
             "geometry's covariant derivative");
  c.evidence("nabla_ua ua in D^perp", Method::closed_form, res_perp, t, "|Pi nabla_ua ua|");
  c.evidence("Pi u_a = u_a", Method::closed_form, res_pinab, t,
             "so Pi nabla_{Pi ua} ua = Pi nabla_ua ua = 0");
  c.evidence("printed closed forms of nabla_u2 u2, nabla_u3 u3", Method::closed_form, res_closed, t,
             "Jpsi^2 c^3/(eta eps^2)(d_theta a d_x + d_theta b d_y) and (c/eps)(...) vs AD");
  c.printed("printed omega_2 (- r cos(phi) d theta) annihilates the printed u_a", res_span_printed,
            t.value, kPowerMargin * t.value,
            "it does not annihilate s; with it D would even be integrable (Frobenius defect " +
                num(frob_printed) + ")");
  c.power("an integrable D is rejected: the corrected D is non-holonomic", frob, kFrobFloor,
          "Frobenius defect at q0 = (0.4, 0.1, 0.2, -0.3, 0.9)");
  std::ostringstream os;
  os << npts << " random (parameters, q) with |cos phi| >= " << delta << ", " << ctx.seed_line();
  c.printed_as("printed closed forms of nabla_u2 u2, nabla_u3 u3");
  c.printed_as("nabla_u1 u1 = 0");
  return c.result(os.str());
}

/// Uniform random unit quaternion (normalised standard-normal 4-vector).
Eigen::Quaterniond rand_quat(std::mt19937_64& rng) {
  const VecX v = geometry::random_vector(4, rng);
  Eigen::Quaterniond q(v(0), v(1), v(2), v(3));
  return q.normalized();
}

// ---- ex:chaplygin-ball, the diffusion half ------------------------------
// The base diffusion A = ½Δ^{μ0} + ½b on SO(3) (e:AM) is symmetric in
// L²(N vol_{μ0}) with N Chaplygin's density ρ(γ) = (1 − D⟨γ,(I + D)^{-1}γ⟩)^{-1/2}
// (the reference formula above, written independently of β): for smooth f, g,
//   ∫ (Af) g N vol = −½ ∫ ⟨df, dg⟩_{μ0} N vol + ½ ∫ g (b − grad log N)·df N vol,
// so ⟨Af, g⟩_N = ⟨f, Ag⟩_N for all f, g iff b = grad_{μ0} log N.  Checked
// (a) pointwise: b (the convention-free drift of e:AM) against μ0^{-1} d log ρ
//     by AD through γ = R(φ)ᵀe3 in the Gibbs charts;
// (b) in integral form by a product rule for the Haar measure in ZYZ Euler
//     angles R = Rz(α) Ry(θ) Rz(ψ): periodic trapezoid rule in α, ψ and
//     Gauss–Legendre in cos θ (dHaar ∝ dα d(cos θ) dψ), at two resolutions;
//     vol_{μ0} = (√det μ0 / |det E|) dHaar in a chart.
struct BallQuadPoint {
  double w;                         // Haar weight × √det μ0/|det E| × ρ
  double w_flat;                    // the same without ρ (the N = 1 alternative)
  std::vector<double> f, lap, bdf;  // per test function: f, Δ^{μ0} f, b·df
};

/// f_k(R) = u_kᵀ R v_k + c_k (s_kᵀ R t_k)²: smooth, not band-limited to one
/// degree, with random directions.
struct BallTest {
  Eigen::Vector3d u, v, s, t;
  double c;
  template <class S>
  S operator()(const Mat<S>& R) const {
    S a(0.0), b(0.0);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        a += u(i) * R(i, j) * v(j);
        b += s(i) * R(i, j) * t(j);
      }
    return a + c * b * b;
  }
};

BallQuadPoint ball_point(const ChaplyginBallParams& p, const Eigen::Quaterniond& q, double haar_w,
                         const std::vector<BallTest>& tests, Extremum& drift_res,
                         Extremum& drift_scale, Extremum& kappa) {
  const double D = p.m * p.r * p.r;
  const Eigen::Matrix3d Ainv = (p.inertia() + D * Eigen::Matrix3d::Identity()).inverse();
  const Eigen::Quaterniond c = atlas_centre(q);
  auto mc = make_chaplygin_ball_model(p, c);
  const VecX phi = gibbs_coordinates(c, q);
  const MatX mu0 = mc->reduced_metric_base(phi), mi = mu0.inverse();
  kappa.add(cond(mu0));
  const Tensor3<double> G = mc->christoffel_base(phi);
  const VecX b = mc->drift(phi);
  // (a) b against μ0^{-1} d log ρ
  const VecX dlogrho = ad::gradient(
      [&](const auto& y) {
        using T = typename std::decay_t<decltype(y)>::Scalar;
        using std::log;
        Mat<T> R = ball_rotation<T>(c, y);
        Vec<T> gam(3);
        for (int i = 0; i < 3; ++i) gam(i) = R(2, i);  // γ = Rᵀ e3
        T qf(0.0);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) qf += gam(i) * Ainv(i, j) * gam(j);
        return T(-0.5 * log(1.0 - D * qf));
      },
      phi);
  drift_res.add((b - mi * dlogrho).norm());
  drift_scale.add(b.norm());
  const MatX E = ball_body_jacobian<double>(c, phi);
  Eigen::Matrix3d R = Eigen::Matrix3d(ball_rotation<double>(c, phi));
  const Eigen::Vector3d gamma = R.transpose() * Eigen::Vector3d(0, 0, 1);
  const double rho = 1.0 / std::sqrt(1.0 - D * gamma.dot(Ainv * gamma));
  BallQuadPoint pt;
  pt.w_flat = haar_w * std::sqrt(mu0.determinant()) / std::abs(E.determinant());
  pt.w = pt.w_flat * rho;
  for (const auto& f : tests) {
    auto fphi = [&](const auto& y) {
      using T = typename std::decay_t<decltype(y)>::Scalar;
      return f(ball_rotation<T>(c, y));
    };
    auto grad = [&](const auto& y) { return ad::gradient(fphi, y); };
    const MatX H = ad::jacobian(grad, phi);
    const VecX df = grad(phi);
    double lap = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double h = H(i, j);
        for (int k = 0; k < 3; ++k) h -= G(k, i, j) * df(k);
        lap += mi(i, j) * h;
      }
    pt.f.push_back(fphi(phi));
    pt.lap.push_back(lap);
    pt.bdf.push_back(b.dot(df));
  }
  return pt;
}

/// Symmetry defects on the n-point product rule: for each pair (f, g) of
/// test functions, |⟨Af, g⟩ − ⟨f, Ag⟩| / (‖Af‖‖g‖ + ‖f‖‖Ag‖) in L²(w),
/// for the generator with drift sign s and weight N (flat: N = 1).
struct BallSymmetry {
  double defect = 0, defect_flip = 0, defect_flat = 0;
  std::vector<double> s1, s2;  // normalised ⟨Af, g⟩, ⟨f, Ag⟩ per pair (correct generator)
};

BallSymmetry ball_symmetry(const ChaplyginBallParams& p, const std::vector<BallTest>& tests, int n,
                           Extremum& drift_res, Extremum& drift_scale, Extremum& kappa) {
  std::vector<double> t, wt;
  gauss_legendre_01(n, t, wt);
  std::vector<BallQuadPoint> pts;
  for (int ia = 0; ia < n; ++ia)
    for (int ib = 0; ib < n; ++ib)
      for (int ic = 0; ic < n; ++ic) {
        const double al = 2 * M_PI * ia / n, ps = 2 * M_PI * ic / n, th = std::acos(2 * t[ib] - 1);
        const Eigen::Quaterniond q = Eigen::AngleAxisd(al, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(ps, Eigen::Vector3d::UnitZ());
        pts.push_back(ball_point(p, q, wt[ib] / (n * n), tests, drift_res, drift_scale, kappa));
      }
  const int K = static_cast<int>(tests.size());
  BallSymmetry out;
  auto d0 = Extremum::max("symmetry defect"), d1 = Extremum::max("symmetry defect, -b"),
       d2 = Extremum::max("symmetry defect, N = 1");
  for (int a = 0; a < K; ++a)
    for (int c = 0; c < K; ++c) {
      if (a == c) continue;
      for (int var = 0; var < 3; ++var) {
        const double sgn = var == 1 ? -1.0 : 1.0;
        double S1 = 0, S2 = 0, Af2 = 0, Ag2 = 0, f2 = 0, g2 = 0;
        for (const auto& q : pts) {
          const double w = var == 2 ? q.w_flat : q.w;
          const double Af = 0.5 * (q.lap[a] + sgn * q.bdf[a]),
                       Ag = 0.5 * (q.lap[c] + sgn * q.bdf[c]);
          S1 += w * Af * q.f[c];
          S2 += w * q.f[a] * Ag;
          Af2 += w * Af * Af;
          Ag2 += w * Ag * Ag;
          f2 += w * q.f[a] * q.f[a];
          g2 += w * q.f[c] * q.f[c];
        }
        const double scale = std::sqrt(Af2 * g2) + std::sqrt(f2 * Ag2);
        const double def = std::abs(S1 - S2) / scale;
        if (var == 0) {
          d0.add(def);
          out.s1.push_back(S1 / scale);
          out.s2.push_back(S2 / scale);
        } else if (var == 1) {
          d1.add(def);
        } else {
          d2.add(def);
        }
      }
    }
  out.defect = d0;
  out.defect_flip = d1;
  out.defect_flat = d2;
  return out;
}

Result check_chaplygin_ball(const Context& ctx) {
  // Reference (Chaplygin 1903; Borisov & Mamaev, Math. Notes 70 (2001)): with
  // γ = Rᵀe3, ω the body angular velocity, D = m r², 𝕀(γ) = I + D(1 − γγᵀ)
  // and M = 𝕀(γ) ω (angular momentum about the contact point), the reduced
  // flow on (M, γ) preserves ρ(γ) d³M d²γ, ρ = (1 − D⟨γ, (I + D)^{-1}γ⟩)^{-1/2}.
  // Lifted to SO(3) × R³ (ρ depends on γ only; Haar measure disintegrates
  // over γ ∈ S² as area × uniform measure on the circles), the preserved
  // measure is ρ d³M dHaar(R).  In a Gibbs chart (φ, φ̇):
  //   dHaar = |det E(φ)| d³φ,  d³M = |det ∂M/∂φ̇| d³φ̇  (Jacobians by AD),
  // so relative to the Liouville volume L d³φ d³φ̇ of μ0 (geometry's
  // Pfaffian) the reference density is N_ref = ρ |det E| |det ∂M/∂φ̇| / L.
  // The machinery's N = e^F (F = ∫β, line integration from the identity
  // through the atlas) must equal N_ref up to a constant.
  auto rng = ctx.rng();
  const int nsets = ctx.quick ? 3 : 8, per = ctx.quick ? 12 : 30;
  std::uniform_real_distribution<double> U(0.5, 2.0), V(-1.0, 1.0);
  auto res = Extremum::max("half-spread of log N - log N_ref");
  auto res_alt = Extremum::min("half-spread with rho against d^3omega", 1e300);
  auto res_flip = Extremum::min("half-spread with beta flipped", 1e300);
  auto beta_max = Extremum::max("|beta|");
  auto dbeta_max = Extremum::max("|d beta|");
  auto div_max = Extremum::max("|div(N X)|");
  auto jac_dev = Extremum::max("Jacobian deviation from 1");
  auto quad_change = Extremum::max("|F(20-point rule) - F(30-point rule)|");
  auto f_max = Extremum::max("|F|");
  auto kappa_mu0 = Extremum::max("cond(mu0)", 1.0);
  int n = 0;
  for (int k = 0; k < nsets; ++k) {
    ChaplyginBallParams p;
    p.m *= U(rng);
    p.r *= U(rng);
    p.I1 *= U(rng);
    p.I2 *= U(rng);
    p.I3 *= U(rng);
    const double D = p.m * p.r * p.r;
    const Eigen::Matrix3d I = p.inertia();
    std::vector<double> dlog, dalt, dflip;
    for (int s = 0; s < per; ++s) {
      Eigen::Quaterniond q = rand_quat(rng);
      Eigen::Quaterniond c = atlas_centre(q);
      auto mc = make_chaplygin_ball_model(p, c);
      VecX phi = gibbs_coordinates(c, q);
      VecX phidot(3);
      phidot << V(rng), V(rng), V(rng);
      VecX z(6);
      z << phi, phidot;
      // machinery
      const double F = ball_potential(p, q);
      // Quadrature error estimate of ball_potential's 20-point composite rule:
      // the same two segments (identity → atlas centre c, then c → q, line
      // integrals from the Gibbs origin of each chart) with 30 points.
      {
        auto seg = [&](const Eigen::Quaterniond& centre, const VecX& x) {
          auto m = make_chaplygin_ball_model(p, centre);
          auto b = [&](const VecX& w) { return VecX(m->beta(w)); };
          const VecX o = VecX::Zero(3);
          return line_integral_potential<double>(b, o, x, 20) -
                 line_integral_potential<double>(b, o, x, 30);
        };
        double d = seg(c, phi);
        if (c.vec().norm() > 0) {
          const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
          d += seg(id, VecX(gibbs_coordinates(id, c)));
        }
        quad_change.add(std::abs(d));
        f_max.add(std::abs(F));
      }
      beta_max.add(max_abs(mc->beta(phi)));
      dbeta_max.add(max_abs(mc->dbeta(phi)));
      kappa_mu0.add(cond(mc->reduced_metric_base(phi)));
      // reference density and Jacobians
      MatX R = ball_rotation<double>(c, phi);
      MatX E = ball_body_jacobian<double>(c, phi);
      Eigen::Vector3d gamma = Eigen::Matrix3d(R).transpose() * Eigen::Vector3d(0, 0, 1);
      const double rho =
          1.0 /
          std::sqrt(1.0 - D * gamma.dot((I + D * Eigen::Matrix3d::Identity()).inverse() * gamma));
      MatX Ig = I + D * (Eigen::Matrix3d::Identity() - gamma * gamma.transpose());
      auto Mmap = [&](const auto& w) {
        using T = typename std::decay_t<decltype(w)>::Scalar;
        return Vec<T>(Ig.cast<T>() * (E.cast<T>() * w));
      };
      MatX dM = ad::jacobian(Mmap, phidot);
      const double L = std::abs(mc->liouville_density(z));
      const double jac = std::abs(E.determinant()) * std::abs(dM.determinant()) / L;
      jac_dev.add(std::abs(jac - 1.0));
      const double Nref = rho * jac;
      dlog.push_back(F - std::log(Nref));
      // wrong alternatives: ρ taken w.r.t. d³ω d²γ instead of d³M d²γ, and β with its sign flipped
      dalt.push_back(F - std::log(Nref / std::abs(Ig.determinant())));
      dflip.push_back(-F - std::log(Nref));
      if (s < 3) {
        auto m0 = make_chaplygin_ball_model(p, Eigen::Quaterniond::Identity());
        VecX zz(6);
        zz << V(rng), V(rng), V(rng), V(rng), V(rng), V(rng);
        div_max.add(std::abs(m0->density_divergence(zz, VecX::Zero(3))));
      }
      ++n;
    }
    auto spread = [](const std::vector<double>& d, const char* label) {
      auto lo = Extremum::min(label, 1e300), hi = Extremum::max(label, -1e300);
      for (double x : d) {
        lo.add(x);
        hi.add(x);
      }
      return 0.5 * (hi - lo);
    };
    res.add(spread(dlog, "log N - log N_ref"));
    res_alt.add(spread(dalt, "log N - log N_ref, rho against d^3omega"));
    res_flip.add(spread(dflip, "log N - log N_ref, beta flipped"));
  }
  // The diffusion half (reversibility): b = grad_{μ0} log ρ pointwise, and the
  // ρ-symmetry of A = ½Δ^{μ0} + ½b by Haar quadrature at three resolutions.
  ChaplyginBallParams pb;  // defaults: the asymmetric ball of `nhdiff simulate`
  std::vector<BallTest> tests;
  std::uniform_real_distribution<double> Cc(0.5, 1.5);
  for (int k = 0; k < 3; ++k) {
    BallTest bt;
    const VecX w = geometry::random_vector(12, rng);
    bt.u = w.segment(0, 3);
    bt.v = w.segment(3, 3);
    bt.s = w.segment(6, 3);
    bt.t = w.segment(9, 3);
    bt.c = Cc(rng);
    tests.push_back(bt);
  }
  // Three rules n³ (quick 8, 12, 16; full 10, 14, 18 nodes per angle).  The
  // product rule converges spectrally for these analytic integrands (the
  // defect falls by ~10^2 per step of 4 nodes), so the error of the middle
  // rule is estimated by its change to the fine one, and the fine rule's
  // error is smaller still.  Tolerance for the fine rule's defect: the
  // quadrature rule of the policy on the largest change (middle → fine) of
  // the normalised inner products ⟨Af, g⟩, ⟨f, Ag⟩, plus the rounding of
  // ~10^4 O(1) terms.  The coarse rule enters the detail only, to show the
  // convergence.
  const int n_lo = ctx.quick ? 8 : 10, n_mid = ctx.quick ? 12 : 14, n_hi = ctx.quick ? 16 : 18;
  auto drift_res = Extremum::max("|b - mu0^-1 d log rho|"), drift_scale = Extremum::max("|b|");
  const BallSymmetry lo = ball_symmetry(pb, tests, n_lo, drift_res, drift_scale, kappa_mu0);
  const BallSymmetry mid = ball_symmetry(pb, tests, n_mid, drift_res, drift_scale, kappa_mu0);
  const BallSymmetry hi = ball_symmetry(pb, tests, n_hi, drift_res, drift_scale, kappa_mu0);
  auto qerr = Extremum::max("change of the inner products between the rules");
  for (std::size_t i = 0; i < hi.s1.size(); ++i) {
    qerr.add(std::abs(hi.s1[i] - mid.s1[i]));
    qerr.add(std::abs(hi.s2[i] - mid.s2[i]));
  }
  const tol::Tol sym_tol = plus(tol::quadrature(qerr), tol::rounding(1e4, 1.0));
  // b vs μ0^{-1} d log ρ: both by AD of O(1) data through ~10^3 flops and the
  // 3×3 solve with μ0 (measured condition), on numbers of size 1 + |b|.
  const tol::Tol drift_tol = plus(tol::rounding(1e3, 1 + double(drift_scale)),
                                  tol::algebraic(3, kappa_mu0, 1 + double(drift_scale)));
  // The line integral F of β (line_integral_potential: 20-point
  // Gauss–Legendre on pieces of coordinate length ≤ 1 of an analytic
  // integrand): its quadrature error is estimated by the change to a
  // 30-point rule on the same segments (the policy's quadrature rule), plus
  // the rounding of F and of log N_ref (~10^3 flops on numbers of size
  // 1 + |F|).  The half-spread of log N − log N_ref is at most the largest
  // error of one sample.
  const tol::Tol t_line = plus(tol::quadrature(quad_change), tol::rounding(1e3, 1 + double(f_max)));
  // div(N X) differentiates e^F X (AD through the line integral): the rule
  // change of F does not bound that of ∇F, so this sub-check keeps the
  // earlier fixed bound (not derived; its residual sits at rounding level).
  const tol::Tol t_div = tol::fixed(1e-8,
                                    "earlier bound for div(N X) through the 20-point line integral "
                                    "(not derived: the rule change of grad F is not measured)");
  // dβ by AD of β (second derivatives through the Gibbs chart, ~10^4 flops)
  // and the μ0 solve, on numbers of size 1 + |β|.
  const tol::Tol t_dbeta = plus(tol::rounding(1e4, 1 + double(beta_max)),
                                tol::algebraic(3, kappa_mu0, 1 + double(beta_max)));
  // A wrong density differs from ρ by a non-constant O(0.1) function of γ:
  // a half-spread above 1e-3 (many decades above t_line) rejects it.
  constexpr double kSpreadPowerFloor = 1e-3;
  // β and b must be visibly non-zero for the branch to be non-trivial.
  constexpr double kNontrivialFloor = 1e-3;
  Checks c;
  c.guard("beta != 0 (the measure-exists branch is not trivial)", beta_max > kNontrivialFloor,
          "max |beta| " + num(beta_max));
  c.guard("b != 0 on the default ball", double(drift_scale) > kNontrivialFloor,
          "max |b| " + num(drift_scale));
  c.evidence("N = e^F equals Chaplygin's density rho up to a constant", Method::closed_form, res,
             t_line,
             "half-spread of log N - log N_ref over random rotations (N_ref = rho |det E| |det "
             "dM/dphidot| / L, "
             "rho = (1 - D<gamma,(I+D)^-1 gamma>)^(-1/2), Chaplygin 1903 / Borisov-Mamaev 2001)");
  c.evidence("d beta = 0", Method::closed_form, dbeta_max, t_dbeta,
             "H1(SO(3); R) = 0, so beta is exact");
  c.evidence("div(N X) = 0 at sampled points of TM", Method::other_formula, div_max, t_div,
             "N = e^F by line integration of beta, div by AD through the Sasaki metric");
  c.evidence("b = grad_mu0 log rho (e:AM drift vs Chaplygin's density)", Method::closed_form,
             drift_res, drift_tol,
             "at the " +
                 std::to_string(n_lo * n_lo * n_lo + n_mid * n_mid * n_mid + n_hi * n_hi * n_hi) +
                 " quadrature rotations; d log rho by AD through gamma = R^T e3");
  c.evidence("<A f, g>_rho = <f, A g>_rho by Haar quadrature", Method::quadrature, hi.defect,
             sym_tol,
             std::to_string(tests.size()) +
                 " random test functions u.Rv + c (s.Rt)^2, all ordered pairs: "
                 "normalised defect at " +
                 std::to_string(n_hi) + "^3 nodes (" + num(mid.defect) + " at " +
                 std::to_string(n_mid) + "^3, " + num(lo.defect) + " at " + std::to_string(n_lo) +
                 "^3); ZYZ Euler product rule (trapezoid in the azimuths, Gauss-Legendre in cos "
                 "theta); change of "
                 "the inner products " +
                 std::to_string(n_mid) + "^3 -> " + std::to_string(n_hi) + "^3: " + num(qerr));
  // Issue 22 item 5: ρ against d³ω is the same alternative as β flipped
  // (log det I_g = −2F + const for the ball, so both shift log N by the
  // same non-constant function: identical misses); it is reported, not
  // counted as a second power test.
  c.info(
      "rho against d^3omega instead of d^3M (the same alternative as beta flipped)",
      "half-spread " + num(res_alt.value()) + " vs " + num(res_flip.value()) + " for beta flipped");
  c.power("beta with flipped sign is rejected", res_flip, kSpreadPowerFloor,
          "smallest half-spread over the parameter sets");
  c.power("symmetry with -b is rejected", hi.defect_flip, kPowerMargin * sym_tol.value,
          "normalised defect");
  c.power("symmetry with N = 1 is rejected", hi.defect_flat, kPowerMargin * sym_tol.value,
          "normalised defect");
  c.info("Jacobian to the Liouville volume",
         "|det E||det dM/dphidot|/L deviates from 1 by at most " + num(jac_dev) +
             " (L = det mu0 = det(E)^2 det I(gamma)), so N = rho relative to the Liouville volume "
             "of mu0");
  c.info("entropy production",
         "zero entropy production with the density set to rho holds by construction and is not "
         "counted as evidence");
  std::ostringstream os;
  os << nsets << " random ball parameter sets x " << per
     << " uniform random rotations (atlas of Gibbs charts), " << ctx.seed_line()
     << "; diffusion half on the default ball (m " << pb.m << ", r " << pb.r << ", I = (" << pb.I1
     << ", " << pb.I2 << ", " << pb.I3 << "))";
  c.printed_as("N = e^F equals Chaplygin's density rho up to a constant");
  c.printed_as("b = grad_mu0 log rho (e:AM drift vs Chaplygin's density)");
  return c.result(os.str());
}

}  // namespace

void register_mechanics_examples_claims(Registry& r) {
  const char* F = __FILE__;
  r.add_check(
      "e:sb_cbm", Kind::identity, check_sb_cbm, F,
      Erratum{
          "omega_2 = -sin(theta - phi) dx + cos(theta - phi) dy - r cos(phi) d theta, with "
          "D = ker(omega_1, omega_2) = span{d_phi, d_psi, s}",
          "omega_2 = -sin(theta - phi) dx + cos(theta - phi) dy + r cos(phi) d theta (the no-slip "
          "constraint of the axle at +r on the board's axis steered by -phi; omega_1 is the one at "
          "-r "
          "steered by +phi); with it D = span{d_phi, d_psi, s}, "
          "u1, u2, u3 are orthonormal, nabla_u1 u1 = 0 and nabla_u2 u2, nabla_u3 u3 are as printed "
          "and lie in D^perp",
          "with the printed omega_2, omega_2(s) = O(1) at random points and ker(omega_1, omega_2) "
          "is "
          "integrable (Frobenius defect 0, a snakeboard that could not move by gait); with the "
          "corrected sign every printed statement of e:sb_cbm holds to rounding (claim detail); "
          "the sign "
          "is derived from the lateral velocity of the two axle midpoints, without using s, in "
          "verify/symbolic/snakeboard_constraints.py (out/snakeboard_constraints.json)"});
  r.add_check("ex:chaplygin-ball", Kind::identity, check_chaplygin_ball, F);
}

}  // namespace nhdiff::verify
