#pragma once
// SO3Element<S>: an element of the rotation group SO(3), in the manner of
// Sophus (typed element, group operations, exp/log and their differentials),
// templated on the scalar so that double, ad::Dual and ceres::Jet all pass.
//
// Storage and invariant.  The element stores its 3×3 rotation matrix R with
// the invariant RᵀR = I, det R = +1.  We chose the matrix over a unit
// quaternion because every user of the library (the Lie schemes, whose state
// is vec(g), the reconstruction, the frame bundles) works with matrices, and
// a matrix has no double cover (no sign to choose).  Constructors keep the
// invariant: exp (Rodrigues, exact up to rounding), from_quaternion (any
// non-zero quaternion, the quadratic formula divided by |q|²), products and
// inverses (rounding accumulates as O(n ε) after n products; `defect()`
// measures it and `normalized()` restores it).  from_matrix checks the
// invariant to a stated tolerance; from_matrix_unchecked is for data already
// known to be a rotation.
//
// Conventions (docs/conventions.md, geometry/lie_group.hpp): ω ∈ R³ with
// hat(ω) v = ω × v; left-invariant field of ω at R is R hat(ω); Ad_R = R.
// Differentials of exp (Chirikjian; Solà–Deray–Atchuthan, "A micro Lie
// theory"), θ = |ω|, A = sinθ/θ, B = (1−cosθ)/θ², C = (θ−sinθ)/θ³,
// D = (1 − A/(2B))/θ²:
//   exp(ω + δ) = exp(J_l(ω) δ) exp(ω) + O(δ²) = exp(ω) exp(J_r(ω) δ) + O(δ²),
//   J_l(ω) = I + B ω̂ + C ω̂²,     J_r(ω) = J_l(−ω) = J_l(ω)ᵀ,
//   J_l⁻¹(ω) = I − ½ ω̂ + D ω̂²,   J_r⁻¹(ω) = I + ½ ω̂ + D ω̂².
// J_l⁻¹ is singular at θ = 2π (B = 0); for θ < π it is smooth.
// Below θ² = 1e-2 all coefficients are polynomials in θ² (lie/series.hpp),
// so derivatives through them are exact at and near the identity.
// log returns the rotation vector with angle in [0, π]; at angle π it is
// two-valued (exp(log R) = R still holds; derivatives are meaningful only
// below π − δ).
#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string>

#include "nhdiff/geometry/lie/series.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mutation.hpp"

namespace nhdiff::geometry::lie {

template <class S>
class SO3Element {
 public:
  using Scalar = S;
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;

  /// The identity.
  SO3Element() : R_(Matrix3::Identity()) {}

  static SO3Element identity() { return SO3Element(); }

  /// R taken as is (caller guarantees the invariant, e.g. a product of
  /// rotations).
  static SO3Element from_matrix_unchecked(const Matrix3& R) { return SO3Element(R); }

  /// R checked: InputError unless ‖RᵀR − I‖_F ≤ tol and det R > 0 (values).
  static SO3Element from_matrix(const Matrix3& R, double tol = 1e-9) {
    SO3Element g(R);
    const double d = g.defect();
    if (!(d <= tol) || !(ad::value(R.determinant()) > 0.0))
      throw InputError("SO3Element::from_matrix: not a rotation (|R^T R - I| = " +
                       std::to_string(d) + ", need <= " + std::to_string(tol) + " and det R = +1)");
    return g;
  }

  /// Rotation of the quaternion (w, x, y, z) (need not be unit: the
  /// quadratic formula is divided by |q|²).  InputError if q = 0.
  static SO3Element from_quaternion(const S& w, const S& x, const S& y, const S& z) {
    const S n = w * w + x * x + y * y + z * z;
    if (!(ad::value(n) > 0.0))
      throw InputError("SO3Element::from_quaternion: the quaternion (w, x, y, z) must be non-zero");
    Matrix3 R;
    R(0, 0) = (w * w + x * x - y * y - z * z) / n;
    R(0, 1) = 2.0 * (x * y - w * z) / n;
    R(0, 2) = 2.0 * (x * z + w * y) / n;
    R(1, 0) = 2.0 * (x * y + w * z) / n;
    R(1, 1) = (w * w - x * x + y * y - z * z) / n;
    R(1, 2) = 2.0 * (y * z - w * x) / n;
    R(2, 0) = 2.0 * (x * z - w * y) / n;
    R(2, 1) = 2.0 * (y * z + w * x) / n;
    R(2, 2) = (w * w - x * x - y * y + z * z) / n;
    return SO3Element(R);
  }

  /// Unit quaternion (w, x, y, z) of R with w ≥ 0 (Shepperd's method: the
  /// largest of 1 + tr R, 1 + 2R_ii − tr R is square-rooted, so no
  /// cancellation; the branch depends on values only).
  std::array<S, 4> quaternion() const {
    using std::sqrt;
    const Matrix3& R = R_;
    const S tr = R(0, 0) + R(1, 1) + R(2, 2);
    const double c[4] = {ad::value(tr), ad::value(R(0, 0)), ad::value(R(1, 1)), ad::value(R(2, 2))};
    int k = 0;
    for (int i = 1; i < 4; ++i)
      if (c[i] > c[k]) k = i;
    std::array<S, 4> q;
    if (k == 0) {
      const S s = S(2.0) * sqrt(S(1.0) + tr);  // 4w
      q = {S(0.25) * s, (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s};
    } else {
      const int i = k - 1, j = (i + 1) % 3, l = (i + 2) % 3;
      const S s = S(2.0) * sqrt(S(1.0) + R(i, i) - R(j, j) - R(l, l));  // 4 q_i
      q[0] = (R(l, j) - R(j, l)) / s;
      q[1 + i] = S(0.25) * s;
      q[1 + j] = (R(j, i) + R(i, j)) / s;
      q[1 + l] = (R(l, i) + R(i, l)) / s;
      if (ad::value(q[0]) < 0.0)
        for (auto& v : q) v = -v;
    }
    return q;
  }

  static Matrix3 hat(const Vector3& w) {
    Matrix3 W;
    W << S(0.0), -w(2), w(1), w(2), S(0.0), -w(0), -w(1), w(0), S(0.0);
    return W;
  }
  /// vee of the skew part (exact inverse of hat on so(3)).
  static Vector3 vee(const Matrix3& W) {
    return Vector3(S(0.5) * (W(2, 1) - W(1, 2)), S(0.5) * (W(0, 2) - W(2, 0)),
                   S(0.5) * (W(1, 0) - W(0, 1)));
  }

  /// Rodrigues: exp(ω̂) = I + A ω̂ + B ω̂².
  static SO3Element exp(const Vector3& w) {
    const S x = w.dot(w);
    const Matrix3 W = hat(w);
    // mutant: the second-order Rodrigues term with the wrong sign
    if (NHDIFF_MUTANT("so3_exp_rodrigues_sign"))
      return SO3Element(
          Matrix3(Matrix3::Identity() + detail::sinc_x(x) * W - detail::cosc_x(x) * (W * W)));
    return SO3Element(
        Matrix3(Matrix3::Identity() + detail::sinc_x(x) * W + detail::cosc_x(x) * (W * W)));
  }

  /// Rotation vector with angle in [0, π].
  Vector3 log() const {
    using std::atan2;
    using std::sqrt;
    const Matrix3& R = R_;
    const Vector3 a = vee(Matrix3(S(0.5) * (R - R.transpose())));  // sinθ · n
    const S s2 = a.dot(a);
    const S c = S(0.5) * (R.trace() - S(1.0));
    const double s2v = ad::value(s2), cv = ad::value(c);
    if (s2v < 1e-4 && cv > 0.0) {
      // θ/sinθ = asin(s)/s as a series in s² (smooth at the identity); the
      // first omitted term, (63/2816) s¹⁰, is < 3e-22 for s² < 1e-4.
      const S f = S(1.0) + s2 / 6.0 + S(3.0 / 40.0) * s2 * s2 + S(5.0 / 112.0) * s2 * s2 * s2 +
                  S(35.0 / 1152.0) * s2 * s2 * s2 * s2;
      return Vector3(a * f);
    }
    if (cv < 0.0 && s2v < 1e-2) {
      // Near π: sinθ is small and a loses the axis; read it from the
      // symmetric part, (R + Rᵀ)/2 = I + B ω̂², ω̂² = ω ωᵀ − θ² I.
      const S s = sqrt(s2);
      const S theta = atan2(s, c);
      const S x = theta * theta;
      Matrix3 M = (S(0.5) * (R + R.transpose()) - Matrix3::Identity()) / detail::cosc_x(x);
      for (int i = 0; i < 3; ++i) M(i, i) += x;  // = ω ωᵀ
      int k = 0;
      for (int i = 1; i < 3; ++i)
        if (ad::value(M(i, i)) > ad::value(M(k, k))) k = i;
      Vector3 w = M.col(k) / sqrt(M(k, k));
      if (ad::value(w.dot(a)) < 0.0) w = -w;
      return w;
    }
    const S s = sqrt(s2);
    const S theta = atan2(s, c);
    return Vector3(a * (theta / s));
  }

  Matrix3 Adjoint() const { return R_; }

  static Matrix3 left_jacobian(const Vector3& w) {
    const S x = w.dot(w);
    const Matrix3 W = hat(w);
    return Matrix3(Matrix3::Identity() + detail::cosc_x(x) * W + detail::sinc3_x(x) * (W * W));
  }
  static Matrix3 right_jacobian(const Vector3& w) { return left_jacobian(Vector3(-w)); }
  static Matrix3 left_jacobian_inverse(const Vector3& w) {
    const S x = w.dot(w);
    const Matrix3 W = hat(w);
    return Matrix3(Matrix3::Identity() - S(0.5) * W + detail::dcoef_x(x) * (W * W));
  }
  static Matrix3 right_jacobian_inverse(const Vector3& w) {
    return left_jacobian_inverse(Vector3(-w));
  }

  SO3Element inverse() const { return SO3Element(Matrix3(R_.transpose())); }
  SO3Element operator*(const SO3Element& o) const { return SO3Element(Matrix3(R_ * o.R_)); }
  SO3Element& operator*=(const SO3Element& o) {
    R_ = Matrix3(R_ * o.R_);
    return *this;
  }
  Vector3 operator*(const Vector3& p) const { return Vector3(R_ * p); }

  const Matrix3& matrix() const { return R_; }
  /// ‖RᵀR − I‖_F of the value (distance from the invariant).
  double defect() const {
    Eigen::Matrix3d Rv;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Rv(i, j) = ad::value(R_(i, j));
    return (Rv.transpose() * Rv - Eigen::Matrix3d::Identity()).norm();
  }
  /// The rotation of R's quaternion (restores the invariant to rounding;
  /// for R within O(ε) of SO(3) it moves R by O(ε)).
  SO3Element normalized() const {
    const std::array<S, 4> q = quaternion();
    return from_quaternion(q[0], q[1], q[2], q[3]);
  }

 private:
  explicit SO3Element(const Matrix3& R) : R_(R) {}
  Matrix3 R_;
};

using SO3d = SO3Element<double>;

}  // namespace nhdiff::geometry::lie
