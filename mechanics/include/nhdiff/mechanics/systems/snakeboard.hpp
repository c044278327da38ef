#pragma once
// The snakeboard of the paper's Section 5.3 (metric of Bullo–Lewis, front
// axle angle = −back axle angle): a non-holonomic system that is not
// G-Chaplygin.  Q = T² × SE(2), coordinates q = (phi, psi, x, y, theta)
// (indices 0..4).
//   ω1 = −sin(θ+φ) dx + cos(θ+φ) dy − r cos φ dθ
//   ω2 = −sin(θ−φ) dx + cos(θ−φ) dy + r cos φ dθ,   D = ker(ω1, ω2)
// NOTE: the paper prints ω2 with "− r cos φ dθ".  With that sign the printed
// field s is NOT in ker ω2 and ker(ω1, ω2) is integrable (the board could
// not move by gait); the sign used here is the one for which the printed s,
// u1, u2, u3 span D, and the one the rolling constraints of two axles at ±r
// along the heading with steering angles ±φ give (claim e:sb_cbm).
//   μ = m(dx² + dy²) + K dθ² + Jφ dφ² + Jψ dψ² + 2 Jψ dψ·dθ,  K = Jθ + Jψ + Jφ.
// SINGULAR SET: cos φ = 0, where ω1 = ±ω2 and D jumps from rank 3 to rank 4
// (and the printed field s vanishes).  `snakeboard_singular_distance`
// measures |cos φ|; the rank check of nonholonomic.hpp reports a point of
// the singular set as a DomainError.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mechanics/adapters.hpp"

namespace nhdiff::mechanics {

/// Parameters (DESIGN.md names).  J0 is the board's own moment of inertia
/// (listed by the paper, it does not enter the Bullo–Lewis metric); sigma
/// the noise strength; (a_phi, w_phi), (a_psi, w_psi) the gait
/// u_φ = a_φ sin(ω_φ t), u_ψ = a_ψ sin(ω_ψ t).  Defaults: our choice.
struct SnakeboardParams {
  double m = 1.0;
  double J0 = 0.5;
  double Jphi = 0.2;
  double Jpsi = 0.3;
  double Jtheta = 0.4;
  double r = 0.5;
  double sigma = 0.1;
  double a_phi = 0.5;
  double w_phi = 1.0;
  double a_psi = 0.5;
  double w_psi = 1.0;
  /// Paths are stopped where |cos φ| < delta (the singular set cos φ = 0,
  /// where D drops rank); ensembles report P(τ ≤ t).  delta = 0: never
  /// stop — the SDEs use the smooth frame (snakeboard_frame_smooth), with
  /// which the process crosses the set continuously.  Our choice; in [0, 1).
  double delta = 0.05;
  double K() const { return Jtheta + Jpsi + Jphi; }
};

inline std::vector<std::string> snakeboard_param_names() {
  return {"m",     "J0",    "Jphi",  "Jpsi",  "Jtheta", "r",
          "sigma", "a_phi", "w_phi", "a_psi", "w_psi",  "delta"};
}
inline std::vector<std::string> snakeboard_coord_names() {
  return {"phi", "psi", "x", "y", "theta"};
}

inline void validate(const SnakeboardParams& p) {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << "snakeboard: parameter " << name << " = " << v << " must be positive (metric singular)";
      throw InputError(os.str());
    }
  };
  pos(p.m, "m");
  pos(p.Jphi, "Jphi");
  pos(p.Jpsi, "Jpsi");
  pos(p.r, "r");
  // The (ψ, θ) block [[Jψ, Jψ], [Jψ, K]] is positive definite iff K > Jψ, i.e. Jθ + Jφ > 0.
  if (!(p.Jtheta + p.Jphi > 0.0))
    throw InputError("snakeboard: parameters Jtheta + Jphi must be positive (metric singular)");
  if (!(p.sigma >= 0.0) || !std::isfinite(p.sigma))
    throw InputError("snakeboard: parameter sigma must be finite and non-negative");
  if (!(p.delta >= 0.0 && p.delta < 1.0))
    throw InputError(
        "snakeboard: parameter delta (stop where |cos phi| < delta; 0 = never) must lie in [0, 1)");
  for (double v : {p.a_phi, p.w_phi, p.a_psi, p.w_psi})
    if (!std::isfinite(v))
      throw InputError("snakeboard: gait parameters a_phi w_phi a_psi w_psi must be finite");
}

/// Distance-like measure of the singular set: |cos φ|.
inline double snakeboard_singular_distance(const VecX& q) { return std::abs(std::cos(q(0))); }

struct SnakeboardMetric {
  SnakeboardParams p;
  int dim() const { return 5; }
  template <class S>
  Mat<S> operator()(const Vec<S>&) const {
    Mat<S> mu = Mat<S>::Zero(5, 5);
    mu(0, 0) = S(p.Jphi);
    mu(1, 1) = S(p.Jpsi);
    mu(2, 2) = S(p.m);
    mu(3, 3) = S(p.m);
    mu(4, 4) = S(p.K());
    mu(1, 4) = mu(4, 1) = S(p.Jpsi);
    return mu;
  }
};

/// The constraint forms (ω1; ω2) as a 2×5 matrix; `printed_sign` = true
/// gives the paper's printed ω2 (− r cos φ dθ), false the corrected one.
template <class S>
Mat<S> snakeboard_forms(const SnakeboardParams& p, const Vec<S>& q, bool printed_sign = false) {
  using std::cos;
  using std::sin;
  const S ph = q(0), th = q(4);
  Mat<S> W = Mat<S>::Zero(2, 5);
  W(0, 2) = -sin(th + ph);
  W(0, 3) = cos(th + ph);
  W(0, 4) = -p.r * cos(ph);
  W(1, 2) = -sin(th - ph);
  W(1, 3) = cos(th - ph);
  W(1, 4) = (printed_sign ? -p.r : p.r) * cos(ph);
  return W;
}

/// The printed field s = a ∂x + b ∂y + c ∂θ.
template <class S>
Vec<S> snakeboard_s(const SnakeboardParams& p, const Vec<S>& q) {
  using std::cos;
  using std::sin;
  const S ph = q(0), th = q(4);
  Vec<S> s = Vec<S>::Zero(5);
  s(2) = -p.r * (cos(ph) * cos(th - ph) + cos(ph) * cos(th + ph));
  s(3) = -p.r * (cos(ph) * sin(th - ph) + cos(ph) * sin(th + ph));
  s(4) = sin(2.0 * ph);
  return s;
}

/// The printed frame u1, u2, u3 of D (columns of a 5×3 matrix):
/// u1 = Jφ^{-1/2}∂φ, u2 = η^{-1/2}(∂ψ − Jψ (c/ε) s), u3 = ε^{-1/2} s with
/// ε = m(a² + b²) + K c², η = Jψ(1 − Jψ c²/ε).
template <class S>
Mat<S> snakeboard_frame_printed(const SnakeboardParams& p, const Vec<S>& q) {
  using std::sqrt;
  Vec<S> s = snakeboard_s(p, q);
  const S a = s(2), b = s(3), c = s(4);
  const S eps = p.m * (a * a + b * b) + p.K() * c * c;
  const S eta = p.Jpsi * (1.0 - p.Jpsi * c * c / eps);
  Mat<S> U = Mat<S>::Zero(5, 3);
  U(0, 0) = S(1.0 / std::sqrt(p.Jphi));
  Vec<S> u2 = -p.Jpsi * (c / eps) * s;
  u2(1) += S(1.0);
  U.col(1) = u2 / sqrt(eta);
  U.col(2) = s / sqrt(eps);
  return U;
}

/// ũ3 (the vertical unit field, a 5-vector) and k = sin φ/C of the smooth frame.
template <class S>
struct SnakeboardSmoothParts {
  Vec<S> u3;
  S k;
};
template <class S>
SnakeboardSmoothParts<S> snakeboard_smooth_parts(const SnakeboardParams& p, const Vec<S>& q) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S cp = cos(q(0)), sp = sin(q(0)), th = q(4);
  const S C = sqrt(p.m * p.r * p.r * cp * cp + p.K() * sp * sp);
  SnakeboardSmoothParts<S> out{Vec<S>::Zero(5), sp / C};
  out.u3(2) = -p.r * cp * cos(th) / C;
  out.u3(3) = -p.r * cp * sin(th) / C;
  out.u3(4) = sp / C;
  return out;
}

/// The frame (u1, u2, ũ3) with ũ3 = sign(cos φ)·u3, written so that it is
/// smooth on all of Q, the singular set cos φ = 0 included.  With
/// C(φ) = (m r² cos²φ + K sin²φ)^{1/2} > 0 one has ε = 4 cos²φ C², so
///   ũ3 = (−r cos φ cos θ ∂x − r cos φ sin θ ∂y + sin φ ∂θ)/C,
///   Jψ (c/ε) s = Jψ k ũ3 with k = sin φ/C (the signs cancel),
///   η = Jψ(1 − Jψ k²) ≥ Jψ(Jθ + Jφ)/K > 0,  u2 = η^{-1/2}(∂ψ − Jψ k ũ3).
/// Off the singular set this is the printed frame with the sign of u3
/// flipped where cos φ < 0, which leaves the generator ½Σ u_a u_a and the
/// law of the constrained Brownian motion unchanged; the extension across
/// cos φ = 0 is the continuous one (there D has rank 4 and the printed u3
/// jumps).  The lifts are branch-free.
template <class S>
Mat<S> snakeboard_frame_smooth(const SnakeboardParams& p, const Vec<S>& q) {
  using std::sqrt;
  const SnakeboardSmoothParts<S> sm = snakeboard_smooth_parts(p, q);
  const S eta = p.Jpsi * (1.0 - p.Jpsi * sm.k * sm.k);
  Mat<S> U = Mat<S>::Zero(5, 3);
  U(0, 0) = S(1.0 / std::sqrt(p.Jphi));
  U.col(2) = sm.u3;
  Vec<S> u2 = -p.Jpsi * sm.k * sm.u3;
  u2(1) += S(1.0);
  U.col(1) = u2 / sqrt(eta);
  return U;
}

/// hl(U) = U_φ ∂φ + U_ψ (∂ψ − Jψ k ũ3) in the smooth form above (equal to
/// the generic lift of nh_symmetry.hpp off the singular set).
template <class S>
Vec<S> snakeboard_lift_smooth(const SnakeboardParams& p, const Vec<S>& q, const Vec<S>& U) {
  const SnakeboardSmoothParts<S> sm = snakeboard_smooth_parts(p, q);
  Vec<S> v = Vec<S>(-p.Jpsi * sm.k * U(1) * sm.u3);
  v(0) = U(0);
  v(1) = U(1);
  return v;
}

/// The snakeboard as a non-holonomic system for nonholonomic.hpp.
struct SnakeboardSystem {
  SnakeboardParams p;
  bool printed_sign = false;  // true: the paper's printed ω2 (for the erratum check)
  int dim_q() const { return 5; }
  int rank() const { return 3; }
  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    return SnakeboardMetric{p}(q);
  }
  template <class S>
  Mat<S> constraint_forms(const Vec<S>& q) const {
    return snakeboard_forms(p, q, printed_sign);
  }
  // Symmetry (nh_symmetry.hpp): G = SE(2) acting on the left on (x, y, θ),
  // (a, b, γ)·(x, y, θ) = (a + x cos γ − y sin γ, b + x sin γ + y cos γ, θ + γ);
  // Lie-algebra basis (v1, v2, ω) as in geometry::SE2::hat, generators
  // (E1)_Q = ∂x, (E2)_Q = ∂y, (E3)_Q = −y ∂x + x ∂y + ∂θ.  Base M = T² = (φ, ψ).
  int dim_group() const { return 3; }
  template <class S>
  Mat<S> action_generators(const Vec<S>& q) const {
    Mat<S> V = Mat<S>::Zero(5, 3);
    V(2, 0) = S(1.0);
    V(3, 1) = S(1.0);
    V(2, 2) = -q(3);
    V(3, 2) = q(2);
    V(4, 2) = S(1.0);
    return V;
  }
  std::vector<int> base_indices() const { return {0, 1}; }
};

/// Old name of ConstraintForms (adapters.hpp), kept for one release.
template <class Sys>
using AnnihilatorOf = ConstraintForms<Sys>;

/// The gait velocities (u_φ'(t), u_ψ'(t)) of u_φ = a_φ sin(ω_φ t),
/// u_ψ = a_ψ sin(ω_ψ t): the control U = u_φ' ∂φ + u_ψ' ∂ψ on M.
template <class S>
Vec<S> snakeboard_gait_velocity(const SnakeboardParams& p, const S& t) {
  using std::cos;
  Vec<S> U(2);
  U(0) = p.a_phi * p.w_phi * cos(p.w_phi * t);
  U(1) = p.a_psi * p.w_psi * cos(p.w_psi * t);
  return U;
}

}  // namespace nhdiff::mechanics
