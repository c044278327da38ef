#pragma once
// SE2Element<S>: an element of the rigid motions SE(2) of the plane, in the
// manner of Sophus, templated on the scalar (double, ad::Dual, ceres::Jet).
//
// Storage and invariant.  The rotation is stored as the unit complex number
// z = (cos ω, sin ω), invariant |z| = 1, and the translation t ∈ R²; the
// homogeneous matrix is [[Re z, −Im z, t1], [Im z, Re z, t2], [0, 0, 1]].
// exp and products keep |z| = 1 up to rounding (O(n ε) after n products;
// `normalized()` restores it); from_angle is exact up to rounding.
//
// Algebra coordinates ξ = (v1, v2, ω) (translation first, as geometry's
// SE2: hat ξ = [[ω̂, v], [0, 0]]).  With θ = ω, A = sinθ/θ, B = (1−cosθ)/θ²,
// C = (θ − sinθ)/θ³ (polynomials in θ² below θ² = 1e-2, lie/series.hpp):
//   exp ξ = (z = e^{iθ}, t = V v),  V = [[A, −θB], [θB, A]],
//   exp(ξ + δ) = exp(J_l(ξ) δ) exp(ξ) + O(δ²) = exp(ξ) exp(J_r(ξ) δ) + O(δ²),
//   J_r(ξ) = [[A, θB, θC v1 − B v2], [−θB, A, B v1 + θC v2], [0, 0, 1]],
//   J_l(ξ) = J_r(−ξ),
// and the inverses by the block formula [[M, u], [0, 1]]⁻¹ =
// [[M⁻¹, −M⁻¹u], [0, 1]] with M⁻¹ = Mᵀ/(A² + θ²B²) = Mᵀ/(2B) (M is a
// rotation-scaling; singular only at θ = 2πk, k ≠ 0).
// log returns ω ∈ (−π, π].
#include <Eigen/Dense>
#include <cmath>

#include "nhdiff/geometry/lie/series.hpp"
#include "nhdiff/geometry/types.hpp"

namespace nhdiff::geometry::lie {

template <class S>
class SE2Element {
 public:
  using Scalar = S;
  using Vector2 = Eigen::Matrix<S, 2, 1>;
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using Matrix2 = Eigen::Matrix<S, 2, 2>;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;

  SE2Element() : c_(S(1.0)), s_(S(0.0)), t_(Vector2::Zero()) {}
  static SE2Element identity() { return SE2Element(); }
  /// Rotation by the angle w followed by the translation t (g·p = R(w) p + t).
  static SE2Element from_angle(const S& w, const Vector2& t) {
    using std::cos;
    using std::sin;
    return SE2Element(cos(w), sin(w), t);
  }
  /// From a homogeneous 3×3 matrix (its rotation block taken as is).
  static SE2Element from_matrix_unchecked(const Mat<S>& g) {
    return SE2Element(g(0, 0), g(1, 0), Vector2(g(0, 2), g(1, 2)));
  }

  static Matrix3 hat(const Vector3& xi) {
    Matrix3 X = Matrix3::Zero();
    X(0, 1) = -xi(2);
    X(1, 0) = xi(2);
    X(0, 2) = xi(0);
    X(1, 2) = xi(1);
    return X;
  }
  static Vector3 vee(const Matrix3& X) {
    return Vector3(X(0, 2), X(1, 2), S(0.5) * (X(1, 0) - X(0, 1)));
  }

  static SE2Element exp(const Vector3& xi) {
    using std::cos;
    using std::sin;
    const S w = xi(2);
    const S x = w * w;
    const S A = detail::sinc_x(x), B = w * detail::cosc_x(x);  // sinω/ω, (1−cosω)/ω
    return SE2Element(cos(w), sin(w), Vector2(A * xi(0) - B * xi(1), B * xi(0) + A * xi(1)));
  }
  /// (v1, v2, ω), ω ∈ (−π, π].
  Vector3 log() const {
    using std::atan2;
    const S w = atan2(s_, c_);
    const S x = w * w;
    const S A = detail::sinc_x(x), B = w * detail::cosc_x(x);
    const S den = A * A + B * B;
    return Vector3((A * t_(0) + B * t_(1)) / den, (-B * t_(0) + A * t_(1)) / den, w);
  }

  /// Ad_g = [[R, (t2, −t1)ᵀ], [0, 1]] in (v1, v2, ω).
  Matrix3 Adjoint() const {
    Matrix3 A = Matrix3::Identity();
    A.template topLeftCorner<2, 2>() = rotation();
    A(0, 2) = t_(1);
    A(1, 2) = -t_(0);
    return A;
  }

  static Matrix3 right_jacobian(const Vector3& xi) {
    const S th = xi(2), x = th * th;
    const S A = detail::sinc_x(x), B = detail::cosc_x(x), C = detail::sinc3_x(x);
    Matrix3 J = Matrix3::Identity();
    J(0, 0) = A;
    J(0, 1) = th * B;
    J(1, 0) = -th * B;
    J(1, 1) = A;
    J(0, 2) = th * C * xi(0) - B * xi(1);
    J(1, 2) = B * xi(0) + th * C * xi(1);
    return J;
  }
  static Matrix3 left_jacobian(const Vector3& xi) { return right_jacobian(Vector3(-xi)); }
  static Matrix3 right_jacobian_inverse(const Vector3& xi) {
    return block_inverse(right_jacobian(xi), xi);
  }
  static Matrix3 left_jacobian_inverse(const Vector3& xi) {
    return block_inverse(left_jacobian(xi), xi);
  }

  SE2Element inverse() const {
    const Matrix2 Rt = rotation().transpose();
    return SE2Element(c_, -s_, Vector2(-(Rt * t_)));
  }
  SE2Element operator*(const SE2Element& o) const {
    return SE2Element(c_ * o.c_ - s_ * o.s_, s_ * o.c_ + c_ * o.s_,
                      Vector2(rotation() * o.t_ + t_));
  }
  Vector2 operator*(const Vector2& p) const { return Vector2(rotation() * p + t_); }

  Matrix2 rotation() const {
    Matrix2 R;
    R << c_, -s_, s_, c_;
    return R;
  }
  const Vector2& translation() const { return t_; }
  S angle() const {
    using std::atan2;
    return atan2(s_, c_);
  }
  Matrix3 matrix() const {
    Matrix3 g = Matrix3::Identity();
    g.template topLeftCorner<2, 2>() = rotation();
    g(0, 2) = t_(0);
    g(1, 2) = t_(1);
    return g;
  }
  /// | |z| − 1 | of the value.
  double defect() const { return std::abs(std::hypot(ad::value(c_), ad::value(s_)) - 1.0); }
  SE2Element normalized() const {
    using std::sqrt;
    const S n = sqrt(c_ * c_ + s_ * s_);
    return SE2Element(c_ / n, s_ / n, t_);
  }

 private:
  SE2Element(const S& c, const S& s, const Vector2& t) : c_(c), s_(s), t_(t) {}
  static Matrix3 block_inverse(const Matrix3& J, const Vector3& xi) {
    const S th = xi(2);
    const S twoB = S(2.0) * detail::cosc_x(S(th * th));  // = det M = A² + θ²B²
    Matrix2 Mi = J.template topLeftCorner<2, 2>().transpose() / twoB;
    Matrix3 out = Matrix3::Identity();
    out.template topLeftCorner<2, 2>() = Mi;
    const Vector2 u(J(0, 2), J(1, 2));
    const Vector2 v = -(Mi * u);
    out(0, 2) = v(0);
    out(1, 2) = v(1);
    return out;
  }
  S c_, s_;
  Vector2 t_;
};

using SE2d = SE2Element<double>;

}  // namespace nhdiff::geometry::lie
