#pragma once
// Chaplygin's ball: a dynamically asymmetric ball (centre of mass at the
// geometric centre, principal moments I1, I2, I3) rolling without slipping
// on the plane z = 0.  Q = SO(3) × R², G = R² translating the centre (a, b),
// base M = SO(3).
//
// SO(3) is not covered by one chart; we use an ATLAS of "Gibbs charts"
// centred at unit quaternions c:
//     R(φ) = R(c) · Rot((1, φ/2)/|(1, φ/2)|),   φ ∈ R³,
// covering every rotation by an angle < π relative to R(c).  At φ = 0 the
// coordinate fields ∂φ_i are the left-invariant fields R ê_i, so a vector
// at the chart centre has the same components in the chart and in the
// left-invariant frame.  Q-coordinates q = (φ1, φ2, φ3, a, b).
//
// Body angular velocity Ω = E(φ) φ̇ with Ω̂ = Rᵀ Ṙ (E by AD of R(φ));
// spatial ω = R Ω.  Kinetic energy ½ Ωᵀ I Ω + ½ m (ȧ² + ḃ²); rolling:
// (ȧ, ḃ) = r (ω_y, −ω_x)  (contact point at −r e3 has zero velocity), i.e.
// D = ker A with A = (da − r (R E dφ)_y, db + r (R E dφ)_x).
// Rotations come from the one SO(3) implementation, geometry/lie/so3.hpp.
//
// On the group (sim_chaplygin_ball.cpp): constrained Brownian motion runs on
// SO(3) × R² through the Lie-group schemes, with fields left-trivialised by
// evaluating the chart model centred at the current rotation at φ = 0.
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/lie/so3.hpp"
#include "nhdiff/geometry/types.hpp"

namespace nhdiff::mechanics {

class ChaplyginModel;

/// m mass, r radius, I1 I2 I3 principal moments of inertia about the centre
/// (defaults: our choice, a clearly asymmetric ball).
struct ChaplyginBallParams {
  double m = 1.0;
  double r = 1.0;
  double I1 = 0.3;
  double I2 = 0.45;
  double I3 = 0.6;
  Eigen::Matrix3d inertia() const { return Eigen::Vector3d(I1, I2, I3).asDiagonal(); }
};

void validate(const ChaplyginBallParams& p);

/// Rotation matrix of the (not necessarily unit) quaternion (w, x, y, z):
/// the standard quadratic formula divided by w² + x² + y² + z²
/// (geometry::lie::SO3Element::from_quaternion).
template <class S>
Mat<S> quaternion_rotation(const S& w, const S& x, const S& y, const S& z) {
  return Mat<S>(geometry::lie::SO3Element<S>::from_quaternion(w, x, y, z).matrix());
}

/// R(φ) in the Gibbs chart centred at the unit quaternion c.
template <class S>
Mat<S> ball_rotation(const Eigen::Quaterniond& c, const Vec<S>& phi) {
  Mat<S> Rc = Eigen::Matrix3d(c.toRotationMatrix()).cast<S>();
  return Rc * quaternion_rotation<S>(S(1.0), 0.5 * phi(0), 0.5 * phi(1), 0.5 * phi(2));
}

/// E(φ): body angular velocity Ω = E φ̇, column i = (Rᵀ ∂_i R)^∨, by AD.
template <class S>
Mat<S> ball_body_jacobian(const Eigen::Quaterniond& c, const Vec<S>& phi) {
  Mat<S> R = ball_rotation(c, phi);
  Mat<S> E(3, 3);
  for (int i = 0; i < 3; ++i) {
    Mat<S> dR = ad::partial_matrix([&](const auto& p) { return ball_rotation(c, p); }, phi, i);
    Mat<S> W = R.transpose() * dR;  // skew
    E(0, i) = W(2, 1);
    E(1, i) = W(0, 2);
    E(2, i) = W(1, 0);
  }
  return E;
}

/// The Chaplygin ball in the Gibbs chart centred at c, as a G-Chaplygin
/// system for chaplygin.hpp.
struct ChaplyginBallSystem {
  ChaplyginBallParams p;
  Eigen::Quaterniond centre = Eigen::Quaterniond::Identity();
  int dim_q() const { return 5; }
  int dim_base() const { return 3; }
  int dim_group() const { return 2; }
  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    Vec<S> phi = q.head(3);
    Mat<S> E = ball_body_jacobian(centre, phi);
    Mat<S> mu = Mat<S>::Zero(5, 5);
    mu.topLeftCorner(3, 3) = E.transpose() * p.inertia().cast<S>() * E;
    mu(3, 3) = S(p.m);
    mu(4, 4) = S(p.m);
    return mu;
  }
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    Vec<S> phi = q.head(3);
    Mat<S> RE = ball_rotation(centre, phi) * ball_body_jacobian(centre, phi);  // ω = RE φ̇
    Mat<S> A = Mat<S>::Zero(2, 5);
    for (int i = 0; i < 3; ++i) {
      A(0, i) = -p.r * RE(1, i);
      A(1, i) = p.r * RE(0, i);
    }
    A(0, 3) = S(1.0);
    A(1, 4) = S(1.0);
    return A;
  }
  template <class S>
  Mat<S> generators(const Vec<S>&) const {
    Mat<S> Z = Mat<S>::Zero(5, 2);
    Z(3, 0) = S(1.0);
    Z(4, 1) = S(1.0);
    return Z;
  }
};

std::unique_ptr<ChaplyginModel> make_chaplygin_ball_model(const ChaplyginBallParams& p,
                                                          const Eigen::Quaterniond& centre);

/// Gibbs coordinates of the rotation q in the chart centred at c
/// (sign of q chosen so that the chart coordinate is finite and small).
Eigen::Vector3d gibbs_coordinates(const Eigen::Quaterniond& c, const Eigen::Quaterniond& q);

/// The atlas centre used for q: among 1 and (1 ± i)/√2, (1 ± j)/√2,
/// (1 ± k)/√2 the one closest to ±q.
Eigen::Quaterniond atlas_centre(const Eigen::Quaterniond& q);

/// Potential F of β on SO(3) with F(identity) = 0, by line integration of β:
/// from the identity to the atlas centre c of q in the identity chart, then
/// from c to q in the chart centred at c (straight coordinate segments).
double ball_potential(const ChaplyginBallParams& p, const Eigen::Quaterniond& q);

/// Left-trivialised constrained Brownian motion fields at the rotation R
/// (any (a, b): the data are R²-invariant): x0 = (Ω_0, v_0) ∈ R⁵ of the
/// Stratonovich drift and the columns (Ω_a, v_a) of the three noise fields
/// (5×3), i.e. X(R, a, b) = (R Ω̂, v).  Computed as the chart components at
/// φ = 0 of constrained_brownian_drift/noise in the chart centred at R.
void ball_left_trivialised_fields(const ChaplyginBallParams& p, const Eigen::Matrix3d& R, VecX& x0,
                                  MatX& X);

/// The start (w, x, y, z, a, b) of `simulate chaplygin_ball`: default
/// (1, 0, 0, 0, 0, 0) overridden by `start`; the quaternion must be unit to
/// 1e-6 (InputError otherwise) and is then normalised.
VecX ball_start_point(const std::map<std::string, double>& start);

}  // namespace nhdiff::mechanics
