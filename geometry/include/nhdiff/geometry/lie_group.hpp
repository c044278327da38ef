#pragma once
// Matrix Lie groups used by the paper: SO(2), SO(3), SE(2), SE(3), and a
// general matrix group given by a basis of its Lie algebra.  Conventions
// (docs/conventions.md):
//  * Group elements are matrices; SE(k) elements are homogeneous
//    (k+1)×(k+1) matrices [[R, t], [0, 1]].
//  * Lie algebra coordinates ξ: so(2): ω;  so(3): ω ∈ R³ with hat(ω)v = ω×v;
//    se(2): (v1, v2, ω);  se(3): (v, ω) — translation first, rotation last.
//  * Ad_g ξ = vee(g hat(ξ) g⁻¹),  ad_ξ η = vee([hat ξ, hat η]).
//  * Left-invariant field of ξ at g: g·hat(ξ) (velocity of g exp(tξ));
//    right-invariant field: hat(ξ)·g (velocity of exp(tξ) g).
//  * Groups act on points on the left, g·p = R p + t; the associated right
//    action is p·g = g⁻¹·p.  The infinitesimal generator of a left action is
//    ξ_Q(q) = d/dt|₀ exp(tξ)·q, computed by AD of the action.
// exp/log use truncated Taylor series below a small angle: polynomials in θ²
// that keep every derivative (no constant branch), so AD through exp at the
// identity is exact.  log on SO(3)/SE(3) is two-valued at angle π: there
// exp(log R) = R holds, derivatives are only meaningful below π − δ.
#include <array>
#include <cmath>
#include <vector>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/lie/se2.hpp"
#include "nhdiff/geometry/lie/series.hpp"
#include "nhdiff/geometry/lie/so3.hpp"
#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/geometry/types.hpp"

namespace nhdiff::geometry::lie {

// Series coefficients: lie/series.hpp (detail::sinc_x, cosc_x, sinc3_x, dcoef_x).

/// General matrix exponential by scaling and squaring: A is scaled by 2^-s
/// so that ‖A‖₁ ≤ 1/2, a degree-16 Taylor polynomial is evaluated (error
/// < 1e-19 relative) and squared s times.  s depends only on values, so
/// derivatives pass through exactly.
template <class S>
Mat<S> matrix_exp(const Mat<S>& A) {
  const int n = static_cast<int>(A.rows());
  double norm1 = 0.0;
  for (int j = 0; j < n; ++j) {
    double c = 0.0;
    for (int i = 0; i < n; ++i) c += std::abs(ad::value(A(i, j)));
    norm1 = std::max(norm1, c);
  }
  int s = 0;
  while (norm1 > 0.5 && s < 1000) {
    norm1 *= 0.5;
    ++s;
  }
  Mat<S> X = A * S(std::ldexp(1.0, -s));
  Mat<S> I = Mat<S>::Identity(n, n);
  // Horner: I + X(I + X/2(I + X/3(...)))
  Mat<S> P = I;
  for (int k = 16; k >= 1; --k) P = I + (X * P) * S(1.0 / k);
  for (int i = 0; i < s; ++i) P = P * P;
  return P;
}

// ---------------------------------------------------------------- SO(2)
struct SO2 {
  int dof() const { return 1; }
  int mat_dim() const { return 2; }
  template <class S>
  Mat<S> hat(const Vec<S>& xi) const {
    Mat<S> W = Mat<S>::Zero(2, 2);
    W(0, 1) = -xi(0);
    W(1, 0) = xi(0);
    return W;
  }
  template <class S>
  Vec<S> vee(const Mat<S>& W) const {
    Vec<S> xi(1);
    xi(0) = S(0.5) * (W(1, 0) - W(0, 1));
    return xi;
  }
  template <class S>
  Mat<S> exp(const Vec<S>& xi) const {
    using std::cos;
    using std::sin;
    Mat<S> R(2, 2);
    R << cos(xi(0)), -sin(xi(0)), sin(xi(0)), cos(xi(0));
    return R;
  }
  /// Angle in (−π, π].
  template <class S>
  Vec<S> log(const Mat<S>& R) const {
    using std::atan2;
    Vec<S> xi(1);
    xi(0) = atan2(R(1, 0), R(0, 0));
    return xi;
  }
  template <class S>
  Mat<S> inverse(const Mat<S>& R) const {
    return R.transpose();
  }
  template <class S>
  Mat<S> Ad(const Mat<S>& /*g*/) const {
    return Mat<S>::Identity(1, 1);
  }
  template <class S>
  Mat<S> ad(const Vec<S>& /*xi*/) const {
    return Mat<S>::Zero(1, 1);
  }
  template <class S>
  Vec<S> act(const Mat<S>& g, const Vec<S>& p) const {
    return g * p;
  }
};

// ---------------------------------------------------------------- SO(3)
struct SO3 {
  int dof() const { return 3; }
  int mat_dim() const { return 3; }
  template <class S>
  Mat<S> hat(const Vec<S>& w) const {
    Mat<S> W(3, 3);
    W << S(0.0), -w(2), w(1), w(2), S(0.0), -w(0), -w(1), w(0), S(0.0);
    return W;
  }
  template <class S>
  Vec<S> vee(const Mat<S>& W) const {
    Vec<S> w(3);
    w << S(0.5) * (W(2, 1) - W(1, 2)), S(0.5) * (W(0, 2) - W(2, 0)), S(0.5) * (W(1, 0) - W(0, 1));
    return w;
  }
  /// Rodrigues (SO3Element::exp, lie/so3.hpp).
  template <class S>
  Mat<S> exp(const Vec<S>& w) const {
    return Mat<S>(SO3Element<S>::exp(typename SO3Element<S>::Vector3(w(0), w(1), w(2))).matrix());
  }
  /// Rotation vector with angle in [0, π] (SO3Element::log).
  template <class S>
  Vec<S> log(const Mat<S>& R) const {
    return Vec<S>(SO3Element<S>::from_matrix_unchecked(typename SO3Element<S>::Matrix3(R)).log());
  }
  template <class S>
  Mat<S> inverse(const Mat<S>& R) const {
    return R.transpose();
  }
  template <class S>
  Mat<S> Ad(const Mat<S>& R) const {
    return R;
  }
  template <class S>
  Mat<S> ad(const Vec<S>& w) const {
    return hat(w);
  }
  template <class S>
  Vec<S> act(const Mat<S>& g, const Vec<S>& p) const {
    return g * p;
  }
};

/// The hat basis Ê_i = hat(e_i) of so(3): orthonormal for ⟨A, B⟩ = ½ tr(AᵀB),
/// Σ Ê_i² = −2 I.
inline std::array<MatX, 3> so3_basis() {
  SO3 g;
  std::array<MatX, 3> E;
  for (int i = 0; i < 3; ++i) E[i] = g.hat<double>(VecX::Unit(3, i));
  return E;
}

// ---------------------------------------------------------------- SE(2)
struct SE2 {
  int dof() const { return 3; }
  int mat_dim() const { return 3; }
  /// ξ = (v1, v2, ω) ↦ [[ω̂, v], [0, 0]].
  template <class S>
  Mat<S> hat(const Vec<S>& xi) const {
    Mat<S> X = Mat<S>::Zero(3, 3);
    X(0, 1) = -xi(2);
    X(1, 0) = xi(2);
    X(0, 2) = xi(0);
    X(1, 2) = xi(1);
    return X;
  }
  template <class S>
  Vec<S> vee(const Mat<S>& X) const {
    Vec<S> xi(3);
    xi << X(0, 2), X(1, 2), S(0.5) * (X(1, 0) - X(0, 1));
    return xi;
  }
  /// SE2Element::exp (lie/se2.hpp).
  template <class S>
  Mat<S> exp(const Vec<S>& xi) const {
    return Mat<S>(
        SE2Element<S>::exp(typename SE2Element<S>::Vector3(xi(0), xi(1), xi(2))).matrix());
  }
  /// ω in (−π, π] (SE2Element::log).
  template <class S>
  Vec<S> log(const Mat<S>& g) const {
    return Vec<S>(SE2Element<S>::from_matrix_unchecked(g).log());
  }
  template <class S>
  Mat<S> inverse(const Mat<S>& g) const {
    Mat<S> h = Mat<S>::Identity(3, 3);
    Mat<S> Rt = g.topLeftCorner(2, 2).transpose();
    h.topLeftCorner(2, 2) = Rt;
    h.topRightCorner(2, 1) = -(Rt * g.topRightCorner(2, 1));
    return h;
  }
  /// Ad_g = [[R, (t2, −t1)ᵀ], [0, 1]] in the (v1, v2, ω) coordinates.
  template <class S>
  Mat<S> Ad(const Mat<S>& g) const {
    Mat<S> A = Mat<S>::Identity(3, 3);
    A.topLeftCorner(2, 2) = g.topLeftCorner(2, 2);
    A(0, 2) = g(1, 2);
    A(1, 2) = -g(0, 2);
    return A;
  }
  template <class S>
  Mat<S> ad(const Vec<S>& xi) const {
    Mat<S> A = Mat<S>::Zero(3, 3);
    A(0, 1) = -xi(2);
    A(1, 0) = xi(2);
    A(0, 2) = xi(1);
    A(1, 2) = -xi(0);
    return A;
  }
  template <class S>
  Vec<S> act(const Mat<S>& g, const Vec<S>& p) const {
    return Vec<S>(g.topLeftCorner(2, 2) * p + g.topRightCorner(2, 1));
  }
};

// ---------------------------------------------------------------- SE(3)
struct SE3 {
  int dof() const { return 6; }
  int mat_dim() const { return 4; }
  /// ξ = (v, ω) ↦ [[ω̂, v], [0, 0]].
  template <class S>
  Mat<S> hat(const Vec<S>& xi) const {
    Mat<S> X = Mat<S>::Zero(4, 4);
    X.topLeftCorner(3, 3) = SO3().hat(Vec<S>(xi.tail(3)));
    X.topRightCorner(3, 1) = xi.head(3);
    return X;
  }
  template <class S>
  Vec<S> vee(const Mat<S>& X) const {
    Vec<S> xi(6);
    xi.head(3) = X.topRightCorner(3, 1);
    xi.tail(3) = SO3().vee(Mat<S>(X.topLeftCorner(3, 3)));
    return xi;
  }
  template <class S>
  Mat<S> exp(const Vec<S>& xi) const {
    Vec<S> w = xi.tail(3);
    S x = w.dot(w);
    Mat<S> W = SO3().hat(w);
    Mat<S> V = Mat<S>::Identity(3, 3) + detail::cosc_x(x) * W + detail::sinc3_x(x) * (W * W);
    Mat<S> g = Mat<S>::Identity(4, 4);
    g.topLeftCorner(3, 3) = SO3().exp(w);
    g.topRightCorner(3, 1) = V * Vec<S>(xi.head(3));
    return g;
  }
  template <class S>
  Vec<S> log(const Mat<S>& g) const {
    Vec<S> w = SO3().log(Mat<S>(g.topLeftCorner(3, 3)));
    S x = w.dot(w);
    Mat<S> W = SO3().hat(w);
    Mat<S> Vi = Mat<S>::Identity(3, 3) - S(0.5) * W + detail::dcoef_x(x) * (W * W);
    Vec<S> xi(6);
    xi.head(3) = Vi * Vec<S>(g.topRightCorner(3, 1));
    xi.tail(3) = w;
    return xi;
  }
  template <class S>
  Mat<S> inverse(const Mat<S>& g) const {
    Mat<S> h = Mat<S>::Identity(4, 4);
    Mat<S> Rt = g.topLeftCorner(3, 3).transpose();
    h.topLeftCorner(3, 3) = Rt;
    h.topRightCorner(3, 1) = -(Rt * g.topRightCorner(3, 1));
    return h;
  }
  /// Ad_g = [[R, t̂R], [0, R]] in the (v, ω) coordinates.
  template <class S>
  Mat<S> Ad(const Mat<S>& g) const {
    Mat<S> A = Mat<S>::Zero(6, 6);
    Mat<S> R = g.topLeftCorner(3, 3);
    A.topLeftCorner(3, 3) = R;
    A.bottomRightCorner(3, 3) = R;
    A.topRightCorner(3, 3) = SO3().hat(Vec<S>(g.topRightCorner(3, 1))) * R;
    return A;
  }
  template <class S>
  Mat<S> ad(const Vec<S>& xi) const {
    Mat<S> A = Mat<S>::Zero(6, 6);
    Mat<S> W = SO3().hat(Vec<S>(xi.tail(3)));
    A.topLeftCorner(3, 3) = W;
    A.bottomRightCorner(3, 3) = W;
    A.topRightCorner(3, 3) = SO3().hat(Vec<S>(xi.head(3)));
    return A;
  }
  template <class S>
  Vec<S> act(const Mat<S>& g, const Vec<S>& p) const {
    return Vec<S>(g.topLeftCorner(3, 3) * p + g.topRightCorner(3, 1));
  }
};

// ------------------------------------------------------ general matrix group
/// A matrix group given by a basis E_1..E_k of its Lie algebra (k×k... any
/// m×m matrices).  hat ξ = Σ ξ_i E_i; vee is the Frobenius least-squares
/// inverse; exp is matrix_exp; the action on R^m is g·p = g p.
struct MatrixGroup {
  std::vector<MatX> basis;
  int dof() const { return static_cast<int>(basis.size()); }
  int mat_dim() const { return basis.empty() ? 0 : static_cast<int>(basis[0].rows()); }
  template <class S>
  Mat<S> hat(const Vec<S>& xi) const {
    const int m = mat_dim();
    Mat<S> X = Mat<S>::Zero(m, m);
    for (int i = 0; i < dof(); ++i) X += xi(i) * basis[i].template cast<S>();
    return X;
  }
  template <class S>
  Vec<S> vee(const Mat<S>& X) const {
    const int k = dof();
    MatX Gm(k, k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) Gm(i, j) = (basis[i].array() * basis[j].array()).sum();
    MatX Gi = Gm.inverse();
    Vec<S> r(k);
    for (int i = 0; i < k; ++i) {
      S s(0.0);
      for (int a = 0; a < X.rows(); ++a)
        for (int b = 0; b < X.cols(); ++b) s += basis[i](a, b) * X(a, b);
      r(i) = s;
    }
    Vec<S> out = Vec<S>::Zero(k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) out(i) += Gi(i, j) * r(j);
    return out;
  }
  template <class S>
  Mat<S> exp(const Vec<S>& xi) const {
    return matrix_exp<S>(hat(xi));
  }
  template <class S>
  Mat<S> inverse(const Mat<S>& g) const {
    return linalg::inverse(g);
  }
  template <class S>
  Vec<S> act(const Mat<S>& g, const Vec<S>& p) const {
    return g * p;
  }
};

// ------------------------------------------------------ generic operations
/// Ad_g by conjugation: column i = vee(g Ê_i g⁻¹).  (Reference for the
/// closed forms G::Ad.)
template <class G, class S>
Mat<S> Ad_by_conjugation(const G& grp, const Mat<S>& g) {
  const int k = grp.dof();
  Mat<S> out(k, k);
  Mat<S> gi = grp.inverse(g);
  for (int i = 0; i < k; ++i) {
    Vec<S> e = Vec<S>::Zero(k);
    e(i) = S(1.0);
    out.col(i) = grp.vee(Mat<S>(g * grp.hat(e) * gi));
  }
  return out;
}

/// ad_ξ by the commutator: column i = vee([ξ̂, Ê_i]).
template <class G, class S>
Mat<S> ad_by_commutator(const G& grp, const Vec<S>& xi) {
  const int k = grp.dof();
  Mat<S> out(k, k);
  Mat<S> X = grp.hat(xi);
  for (int i = 0; i < k; ++i) {
    Vec<S> e = Vec<S>::Zero(k);
    e(i) = S(1.0);
    Mat<S> E = grp.hat(e);
    out.col(i) = grp.vee(Mat<S>(X * E - E * X));
  }
  return out;
}

/// Left-invariant vector field of ξ at g: g ξ̂ (as a matrix tangent vector).
template <class G, class S>
Mat<S> left_invariant_field(const G& grp, const Mat<S>& g, const Vec<S>& xi) {
  return g * grp.hat(xi);
}
/// Right-invariant vector field of ξ at g: ξ̂ g.
template <class G, class S>
Mat<S> right_invariant_field(const G& grp, const Mat<S>& g, const Vec<S>& xi) {
  return grp.hat(xi) * g;
}
/// Left action on points g·p and the right action p·g := g⁻¹·p.
template <class G, class S>
Vec<S> left_action(const G& grp, const Mat<S>& g, const Vec<S>& p) {
  return grp.act(g, p);
}
template <class G, class S>
Vec<S> right_action(const G& grp, const Vec<S>& p, const Mat<S>& g) {
  return grp.act(grp.inverse(g), p);
}

/// Infinitesimal generator ξ_Q(q) = d/dt|₀ act(exp(tξ), q) of a left action
/// act(g, q) (a generic callable over the scalar), by AD in t.
template <class G, class S, class Act>
Vec<S> infinitesimal_generator(const G& grp, const Act& act, const Vec<S>& xi, const Vec<S>& q) {
  using D = ad::Dual<S>;
  const int k = static_cast<int>(xi.size());
  Vec<D> txi(k);
  for (int i = 0; i < k; ++i) txi(i) = D(S(0.0), xi(i));
  Mat<D> g = grp.exp(txi);
  Vec<D> qd(q.size());
  for (int i = 0; i < q.size(); ++i) qd(i) = D(q(i), S(0.0));
  Vec<D> y = act(g, qd);
  Vec<S> out(y.size());
  for (int i = 0; i < y.size(); ++i) out(i) = y(i).d;
  return out;
}

/// Generator of the standard left action of grp on points.
template <class G, class S>
Vec<S> infinitesimal_generator(const G& grp, const Vec<S>& xi, const Vec<S>& q) {
  return infinitesimal_generator(
      grp, [&](const auto& g, const auto& p) { return grp.act(g, p); }, xi, q);
}

}  // namespace nhdiff::geometry::lie
