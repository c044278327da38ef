#pragma once
// The two-wheeled robot of the paper's Section 5.1 as a G-Chaplygin system.
//
// Q = T² × SE(2) with coordinates q = (psi1, psi2, x, y, theta) (indices
// 0..4), G = SE(2) acting on the LEFT on (x, y, theta) (CLAIMS.md), base
// M = Q/G = T² with coordinates (psi1, psi2) = the first two coordinates of q.
//
// Everything here is a generic functor of the scalar type S so that
// automatic differentiation (ad::Dual, ceres::Jet) passes through.  Nothing
// here is a derived quantity: the metric, the constraint one-form A and the
// group action are the input data; the reduced metric, curvature, β, b are
// computed from them by the general machinery (chaplygin.hpp).
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::mechanics {

/// Physical parameters of the robot (names as in DESIGN.md / the paper).
///  m0 mass of the body without wheels, mw mass of one wheel, Jw moment of
///  inertia of one wheel about its axle, J0 moment of inertia of the body
///  about the vertical axis (the θθ-entry of μ), l distance from the centre
///  of mass to the midpoint of the wheel axle, R wheel radius, 2c distance
///  between the wheels' contact points.  m = m0 + 2 mw.
/// Defaults (our choice, the paper fixes none): a small cart of 1 kg with
/// light wheels, centre of mass displaced by l = 0.1; with them μ is
/// positive definite (J0·m > (m0 l)² is the condition on the θ-(x,y) block).
struct RobotParams {
  double m0 = 1.0;
  double mw = 0.1;
  double Jw = 0.02;
  double J0 = 0.3;
  double l = 0.1;
  double R = 0.3;
  double c = 0.2;
  double m() const { return m0 + 2.0 * mw; }
};

/// Names of the robot's parameters and coordinates, in DESIGN.md order.
inline std::vector<std::string> robot_param_names() {
  return {"m0", "mw", "Jw", "J0", "l", "R", "c"};
}
inline std::vector<std::string> robot_coord_names() { return {"psi1", "psi2", "x", "y", "theta"}; }

/// Validate the parameters: every quantity that must be positive is, and the
/// metric is positive definite (J0·m > (m0·l)²).  InputError names the
/// offending parameter.
inline void validate(const RobotParams& p) {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << "robot: parameter " << name << " = " << v << " must be positive";
      throw InputError(os.str());
    }
  };
  pos(p.m0, "m0");
  pos(p.Jw, "Jw");
  pos(p.J0, "J0");
  pos(p.R, "R");
  pos(p.c, "c");
  if (!(p.mw >= 0.0)) throw InputError("robot: parameter mw must be non-negative");
  if (!std::isfinite(p.l)) throw InputError("robot: parameter l must be finite");
  if (!(p.J0 * p.m() > p.m0 * p.l * p.m0 * p.l)) {
    std::ostringstream os;
    os << "robot: parameters J0 = " << p.J0 << ", l = " << p.l << ", m0 = " << p.m0
       << ", mw = " << p.mw << " make the metric singular (need J0*(m0+2mw) > (m0*l)^2)";
    throw InputError(os.str());
  }
}

/// The kinetic-energy metric μ on Q (Section 5.1):
///   μ = Jw(dψ1² + dψ2²) + m(dx² + dy²) + 2 m0 l cosθ dy·dθ − 2 m0 l sinθ dx·dθ + J0 dθ².
struct RobotMetric {
  RobotParams p;
  int dim() const { return 5; }
  template <class S>
  Mat<S> operator()(const Vec<S>& q) const {
    using std::cos;
    using std::sin;
    Mat<S> mu = Mat<S>::Zero(5, 5);
    const S th = q(4);
    mu(0, 0) = S(p.Jw);
    mu(1, 1) = S(p.Jw);
    mu(2, 2) = S(p.m());
    mu(3, 3) = S(p.m());
    mu(4, 4) = S(p.J0);
    mu(2, 4) = mu(4, 2) = -p.m0 * p.l * sin(th);
    mu(3, 4) = mu(4, 3) = p.m0 * p.l * cos(th);
    return mu;
  }
};

/// ξ1 of e:xi_i: ∂ψ1 − (R/2)(cosθ ∂x + sinθ ∂y + (1/c) ∂θ).
template <class S>
Vec<S> robot_xi1(const RobotParams& p, const Vec<S>& q) {
  using std::cos;
  using std::sin;
  Vec<S> v = Vec<S>::Zero(5);
  const S th = q(4);
  v(0) = S(1.0);
  v(2) = -0.5 * p.R * cos(th);
  v(3) = -0.5 * p.R * sin(th);
  v(4) = S(-0.5 * p.R / p.c);
  return v;
}

/// ξ2 of e:xi_i: ∂ψ2 − (R/2)(cosθ ∂x + sinθ ∂y − (1/c) ∂θ).
template <class S>
Vec<S> robot_xi2(const RobotParams& p, const Vec<S>& q) {
  using std::cos;
  using std::sin;
  Vec<S> v = Vec<S>::Zero(5);
  const S th = q(4);
  v(1) = S(1.0);
  v(2) = -0.5 * p.R * cos(th);
  v(3) = -0.5 * p.R * sin(th);
  v(4) = S(0.5 * p.R / p.c);
  return v;
}

/// The se(2) ≅ R³-valued constraint one-form A of Section 5.1 as a 3×5
/// matrix (rows: the x-, y-, θ-components; columns: dψ1 dψ2 dx dy dθ).
/// D = ker A.
template <class S>
Mat<S> robot_connection(const RobotParams& p, const Vec<S>& q) {
  using std::cos;
  using std::sin;
  const S x = q(2), y = q(3), th = q(4);
  const double h = 0.5 * p.R, k = 0.5 * p.R / p.c;
  Mat<S> A = Mat<S>::Zero(3, 5);
  A(0, 0) = h * cos(th) + k * y;
  A(0, 1) = h * cos(th) - k * y;
  A(0, 2) = S(1.0);
  A(0, 4) = y;
  A(1, 0) = h * sin(th) - k * x;
  A(1, 1) = h * sin(th) + k * x;
  A(1, 3) = S(1.0);
  A(1, 4) = -x;
  A(2, 0) = S(k);
  A(2, 1) = S(-k);
  A(2, 4) = S(1.0);
  return A;
}

/// Infinitesimal generators of the left SE(2) action (a, b, φ)·(x, y, θ) =
/// (R_φ(x, y) + (a, b), θ + φ) for the basis (e_x, e_y, e_θ) of se(2):
/// columns of a 5×3 matrix, ξ_Q = (ξx − ξθ y)∂x + (ξy + ξθ x)∂y + ξθ ∂θ.
template <class S>
Mat<S> robot_generators(const RobotParams&, const Vec<S>& q) {
  Mat<S> Z = Mat<S>::Zero(5, 3);
  Z(2, 0) = S(1.0);
  Z(3, 1) = S(1.0);
  Z(2, 2) = -q(3);
  Z(3, 2) = q(2);
  Z(4, 2) = S(1.0);
  return Z;
}

/// Finite left action of g = (a, b, φ) ∈ SE(2) on q.
template <class S>
Vec<S> robot_act(const Vec<S>& g, const Vec<S>& q) {
  using std::cos;
  using std::sin;
  Vec<S> out = q;
  out(2) = cos(g(2)) * q(2) - sin(g(2)) * q(3) + g(0);
  out(3) = sin(g(2)) * q(2) + cos(g(2)) * q(3) + g(1);
  out(4) = q(4) + g(2);
  return out;
}

/// The robot as a G-Chaplygin system for the generic machinery of
/// chaplygin.hpp: Q-coordinates q = (x_M, f) with x_M = (psi1, psi2) the base
/// and f = (x, y, theta) the fibre.
struct RobotSystem {
  RobotParams p;
  /// metric and connection take SIMD batches (the batch engine runs it on lanes)
  static constexpr bool simd_lanes = true;
  RobotMetric metric_obj() const { return RobotMetric{p}; }
  int dim_q() const { return 5; }
  int dim_base() const { return 2; }
  int dim_group() const { return 3; }
  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    return RobotMetric{p}(q);
  }
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    return robot_connection(p, q);
  }
  template <class S>
  Mat<S> generators(const Vec<S>& q) const {
    return robot_generators(p, q);
  }
  /// Spanning fields of D (columns): ξ1, ξ2.
  template <class S>
  Mat<S> constraint_fields(const Vec<S>& q) const {
    Mat<S> B(5, 2);
    B.col(0) = robot_xi1(p, q);
    B.col(1) = robot_xi2(p, q);
    return B;
  }
};

/// The mean motion of the robot's constrained Brownian motion started at q0
/// (claim sec5:robot-backward-drift; `nhdiff simulate robot` runs the SDE).
/// The Itô drift of q is ½ b^h(q) (b of e:AM, ^h the horizontal lift; the
/// Itô correction Σ_a u_a^h u_a^h q vanishes, checked by the claim).  For the
/// robot, b is constant on the base T² and every horizontal vector has
/// ẋ + iẏ ∝ e^{iθ} (the x, y rows of ξ1, ξ2), so with z = x + iy
///   ½ b^h z (q) = w e^{i(θ − θ0)},  w := ½ (b^h x + i b^h y)(q0),
///   ½ b^h θ = ω/2 constant,
/// and θ_t = θ0 + (ω/2) t + (additive Gaussian noise of variance σ_θ² t),
/// σ_θ² = Σ_a (u_a^h θ)² (constant).  Hence (E e^{iθ_s} = e^{i(θ0 + ωs/2) − σ_θ² s/2})
///   derived:  E[z_t] = z0 + w ∫_0^t e^{(iω/2 − σ_θ²/2) s} ds,
/// which saturates at z0 + w/(σ_θ²/2 − iω/2), while the printed statement
/// (E[q_t] is the horizontal lift of the integral curve of ½b) gives
///   printed:  z(t) = z0 + w ∫_0^t e^{iωs/2} ds   (= z0 + w t when ω = 0).
/// ψ and θ are linear in t in both.
struct RobotMeanLaw {
  VecX q0;                    ///< start (psi1, psi2, x, y, theta)
  VecX half_bh;               ///< ½ b^h(q0), the Itô drift of q at q0
  double sigma_theta2 = 0.0;  ///< σ_θ² = Σ_a (u_a^h θ)²
  /// E[q_t] by the derived law (x, y damped by E e^{iθ}).
  VecX derived(double t) const;
  /// The lifted integral curve of ½b (the paper's printed law).
  VecX printed(double t) const;
};
/// The law above for the robot `p` started at `q0` (5 entries); InputError
/// for invalid parameters (validate) or a q0 of the wrong size / not finite.
RobotMeanLaw robot_mean_law(const RobotParams& p, const VecX& q0);

}  // namespace nhdiff::mechanics
