// Mechanics claims of the examples: e:sb_cbm (deterministic parts, the
// snakeboard) and ex:chaplygin-ball (deterministic half: β exact, N).
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <sstream>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/nh_model.hpp"
#include "nhdiff/mechanics/systems/chaplygin_ball.hpp"
#include "nhdiff/mechanics/systems/snakeboard.hpp"
#include "eigen_reduce.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify {
namespace {

using namespace nhdiff::mechanics;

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
    MatX Nab = snakeboard_frame_covariant(p, q);  // columns ∇_{u_a}u_a (geometry's covariant_derivative)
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
    ++n;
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
  const double frob_printed = make_snakeboard_nh_model(SnakeboardParams{}, true)->frobenius_defect(q0);
  const double frob = make_snakeboard_nh_model(SnakeboardParams{})->frobenius_defect(q0);
  std::ostringstream os;
  os << npts << " random (parameters, q) with |cos phi| >= " << delta << ", " << ctx.seed_line()
     << ". Printed forms: max |omega(u_a)| = " << res_span_printed
     << " (printed omega_2 = ... - r cos(phi) d theta does not annihilate s; with it D would even be integrable:"
        " Frobenius defect "
     << frob_printed << "); corrected omega_2 (+ r cos(phi) d theta): max |omega(u_a)| " << res_span
     << ", Frobenius defect " << frob << " (non-holonomic). Frame: |u^T mu u - I| " << res_orth
     << "; |nabla_u1 u1| " << res_nab1 << "; |Pi nabla_ua ua| " << res_perp << " (so nabla_ua ua in D^perp and"
     << " Pi nabla_{Pi ua} ua = 0, |Pi ua - ua| " << res_pinab << "); printed closed forms of nabla_u2 u2,"
     << " nabla_u3 u3 vs AD: " << res_closed << ". Singular set cos(phi) = 0 reported by the rank check: "
     << (reported ? "yes" : "NO") << ". Tolerance 1e-12 (O(1) trigonometric entries, AD first derivatives)";
  const double res = max_of({res_span, res_orth, res_nab1, res_perp, res_closed, res_pinab});
  if (!reported || !(frob > 1e-3)) return identity_result(1.0, 0.0, os.str());
  return identity_result(res, 1e-12, os.str(), /*corrected=*/res_span_printed > 1e-6);
}

/// Uniform random unit quaternion.
Eigen::Quaterniond rand_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  Eigen::Quaterniond q(N(rng), N(rng), N(rng), N(rng));
  return q.normalized();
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
      beta_max.add(max_abs(mc->beta(phi)));
      dbeta_max.add(max_abs(mc->dbeta(phi)));
      // reference density and Jacobians
      MatX R = ball_rotation<double>(c, phi);
      MatX E = ball_body_jacobian<double>(c, phi);
      Eigen::Vector3d gamma = Eigen::Matrix3d(R).transpose() * Eigen::Vector3d(0, 0, 1);
      const double rho =
          1.0 / std::sqrt(1.0 - D * gamma.dot((I + D * Eigen::Matrix3d::Identity()).inverse() * gamma));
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
  std::ostringstream os;
  os << nsets << " random ball parameter sets x " << per << " uniform random rotations (atlas of Gibbs charts), "
     << ctx.seed_line() << ". beta != 0 (max |beta| " << beta_max << "), d beta = 0 (max " << dbeta_max
     << "), H1(SO(3); R) = 0, so beta is exact. log N (line integral of beta) minus log N_ref: half-spread "
     << res << " (constant up to this; tolerance 1e-8: 20-point Gauss-Legendre on segments of length <= 5 of"
        " an analytic integrand). Power: rho taken against d^3omega instead of d^3M gives half-spread >= "
     << res_alt << ", beta with flipped sign >= " << res_flip
     << " (both must exceed 1e-3). max |div(N X)| at sampled points of TM " << div_max
     << " (tolerance 1e-8). The Jacobian |det E||det dM/dphidot|/L to the Liouville volume deviates from 1 by at"
        " most "
     << jac_dev
     << " (L = det mu0 = det(E)^2 det I(gamma)), so N = rho = (1 - D<gamma,(I+D)^-1 gamma>)^(-1/2) relative to the"
        " Liouville volume of mu0, up to a constant.";
  if (!(res_alt > 1e-3) || !(res_flip > 1e-3) || !(beta_max > 1e-3) || dbeta_max > 1e-9 || div_max > 1e-8)
    return identity_result(max_of({res, 1.0}), 1e-8, os.str() + " — power/auxiliary test failed");
  return identity_result(res, 1e-8, os.str());
}

}  // namespace

void register_mechanics_examples_claims(Registry& r) {
  const char* F = __FILE__;
  r.add_check("e:sb_cbm", Kind::identity, check_sb_cbm, F,
              Erratum{"omega_2 = -sin(theta - phi) dx + cos(theta - phi) dy - r cos(phi) d theta, with "
                      "D = ker(omega_1, omega_2) = span{d_phi, d_psi, s}",
                      "omega_2 = -sin(theta - phi) dx + cos(theta - phi) dy + r cos(phi) d theta (the no-slip "
                      "constraint of the axle at +r on the board's axis steered by -phi; omega_1 is the one at -r "
                      "steered by +phi); with it D = span{d_phi, d_psi, s}, "
                      "u1, u2, u3 are orthonormal, nabla_u1 u1 = 0 and nabla_u2 u2, nabla_u3 u3 are as printed "
                      "and lie in D^perp",
                      "with the printed omega_2, omega_2(s) = O(1) at random points and ker(omega_1, omega_2) is "
                      "integrable (Frobenius defect 0, a snakeboard that could not move by gait); with the "
                      "corrected sign every printed statement of e:sb_cbm holds to rounding (claim detail); the sign "
                      "is derived from the lateral velocity of the two axle midpoints, without using s, in "
                      "verify/symbolic/snakeboard_constraints.py (out/snakeboard_constraints.json)"});
  r.add_check("ex:chaplygin-ball", Kind::identity, check_chaplygin_ball, F);
}

}  // namespace nhdiff::verify
