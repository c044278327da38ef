#pragma once
// Riemannian metrics in coordinates and the objects derived from them by
// automatic differentiation: inverse, derivatives, Christoffel symbols of the
// Levi-Civita connection, Riemann/Ricci/scalar curvature, covariant
// derivative, gradient, divergence, Laplace–Beltrami, volume density.
//
// A metric is any object g with
//     int dim() const;
//     template <class S> Mat<S> operator()(const Vec<S>& q) const;   // μ_ij(q)
// (see the Metric concept).  Index conventions: docs/conventions.md.
//   Γ^i_jk = christoffel(g, q)(i, j, k),   ∇_{∂_j} ∂_k = Γ^i_jk ∂_i
//   R^i_jkl = riemann(g, q)(i, j, k, l),   R(∂_k, ∂_l) ∂_j = R^i_jkl ∂_i
//   R(X, Y) = ∇_X ∇_Y − ∇_Y ∇_X − ∇_[X,Y]
#include <cmath>
#include <concepts>
#include <sstream>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/geometry/tensor.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mutation.hpp"

namespace nhdiff::geometry {

template <class M>
concept Metric = requires(const M& g, const VecX& q) {
  { g.dim() } -> std::convertible_to<int>;
  { g(q) } -> std::convertible_to<MatX>;
};

namespace detail {
template <class S>
VecX values(const Vec<S>& q) {
  VecX out(q.size());
  for (int i = 0; i < q.size(); ++i) out(i) = ad::value(q(i));
  return out;
}
template <class S>
MatX values(const Mat<S>& m) {
  MatX out(m.rows(), m.cols());
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) out(i, j) = ad::value(m(i, j));
  return out;
}
}  // namespace detail

/// μ(q), validated: square of size dim, finite, symmetric and positive
/// definite; otherwise an InputError naming the point and the rule broken.
template <class S, class M>
Mat<S> metric_matrix(const M& g, const Vec<S>& q) {
  const int n = g.dim();
  if (q.size() != n) {
    std::ostringstream os;
    os << "metric: point has " << q.size() << " coordinates, the metric is " << n << "-dimensional";
    throw InputError(os.str());
  }
  Mat<S> mu = g(q);
  const MatX v = detail::values(mu);
  if (v.rows() != n || v.cols() != n) throw InputError("metric: matrix is not dim x dim");
  if (!v.allFinite())
    throw InputError("metric: non-finite entry at q = " + format_point(detail::values(q)));
  // Asymmetry beyond rounding of the entries (16 ulp of the largest entry)
  // means the user's formula is not a metric.
  const double scale = v.cwiseAbs().maxCoeff() + 1e-300;
  if ((v - v.transpose()).cwiseAbs().maxCoeff() > 16 * 2.2e-16 * scale)
    throw InputError("metric: not symmetric at q = " + format_point(detail::values(q)));
  Eigen::SelfAdjointEigenSolver<MatX> es(0.5 * (v + v.transpose()), Eigen::EigenvaluesOnly);
  const double lmin = es.eigenvalues().minCoeff();
  // Smallest eigenvalue at or below rounding of the largest: singular.
  if (!(lmin > 64 * 2.2e-16 * es.eigenvalues().cwiseAbs().maxCoeff())) {
    std::ostringstream os;
    os << "metric: not positive definite (smallest eigenvalue " << lmin
       << ") at q = " << format_point(detail::values(q));
    throw InputError(os.str());
  }
  return mu;
}

/// μ^{-1}(q).
template <class S, class M>
Mat<S> metric_inverse(const M& g, const Vec<S>& q) {
  Mat<S> mu = metric_matrix(g, q);
  return linalg::spd_inverse(mu);
}

/// ∂_k μ_ij(q) = result(k, i, j), by automatic differentiation.
template <class S, class M>
Tensor3<S> metric_derivatives(const M& g, const Vec<S>& q) {
  const int n = g.dim();
  Tensor3<S> d(n);
  for (int k = 0; k < n; ++k) {
    Mat<ad::Dual<S>> m = g(ad::seed(q, k));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) d(k, i, j) = m(i, j).d;
  }
  return d;
}

/// Christoffel symbols of the Levi-Civita connection,
/// Γ^i_jk = ½ μ^il (∂_j μ_lk + ∂_k μ_lj − ∂_l μ_jk).
template <class S, class M>
Tensor3<S> christoffel(const M& g, const Vec<S>& q) {
  const int n = g.dim();
  Mat<S> mi = metric_inverse(g, q);
  Tensor3<S> d = metric_derivatives(g, q);
  Tensor3<S> G(n);
  // mutant: the ½ of the Christoffel symbols dropped
  const double half = NHDIFF_MUTANT("christoffel_half_dropped") ? 1.0 : 0.5;
  for (int l = 0; l < n; ++l)
    for (int j = 0; j < n; ++j)
      for (int k = j; k < n; ++k) {
        S lower = S(half) * (d(j, l, k) + d(k, l, j) - d(l, j, k));
        for (int i = 0; i < n; ++i) {
          G(i, j, k) += mi(i, l) * lower;
        }
      }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < j; ++k) G(i, j, k) = G(i, k, j);
  // mutant: Γ^k_ij read as Γ^i_kj (the upper index exchanged with the first lower one)
  if (NHDIFF_MUTANT("christoffel_index_swap")) {
    Tensor3<S> T(n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) T(i, j, k) = G(j, i, k);
    return T;
  }
  return G;
}

/// Γ(v, w)^i = Γ^i_jk v^j w^k.
template <class S>
Vec<S> contract(const Tensor3<S>& G, const Vec<S>& v, const Vec<S>& w) {
  const int n = G.dim();
  Vec<S> out = Vec<S>::Zero(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) out(i) += G(i, j, k) * v(j) * w(k);
  return out;
}

/// The matrix Γ̃(v) with Γ̃^i_k = Γ^i_jk v^j.
template <class S>
Mat<S> contract_first(const Tensor3<S>& G, const Vec<S>& v) {
  const int n = G.dim();
  Mat<S> out = Mat<S>::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) out(i, k) += G(i, j, k) * v(j);
  return out;
}

/// Riemann tensor R^i_jkl = ∂_k Γ^i_lj − ∂_l Γ^i_kj + Γ^i_km Γ^m_lj − Γ^i_lm Γ^m_kj,
/// so that R(∂_k, ∂_l)∂_j = R^i_jkl ∂_i.  ∂Γ by automatic differentiation.
template <class S, class M>
Tensor4<S> riemann(const M& g, const Vec<S>& q) {
  const int n = g.dim();
  Tensor3<S> G = christoffel(g, q);
  std::vector<Tensor3<S>> dG;  // dG[k](i, j, l) = ∂_k Γ^i_jl
  dG.reserve(n);
  for (int k = 0; k < n; ++k) {
    Tensor3<ad::Dual<S>> Gk = christoffel(g, ad::seed(q, k));
    Tensor3<S> t(n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l) t(i, j, l) = Gk(i, j, l).d;
    dG.push_back(std::move(t));
  }
  Tensor4<S> R(n);
  // mutant: the quadratic ΓΓ terms of the Riemann tensor with the wrong sign
  const double qs = NHDIFF_MUTANT("riemann_quadratic_sign") ? -1.0 : 1.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (int l = 0; l < n; ++l) {
          S r = dG[k](i, l, j) - dG[l](i, k, j);
          for (int m = 0; m < n; ++m) r += qs * (G(i, k, m) * G(m, l, j) - G(i, l, m) * G(m, k, j));
          R(i, j, k, l) = r;
        }
  return R;
}

/// R(X, Y)Z with the convention above: (R(X,Y)Z)^i = R^i_jkl Z^j X^k Y^l.
template <class S>
Vec<S> riemann_apply(const Tensor4<S>& R, const Vec<S>& X, const Vec<S>& Y, const Vec<S>& Z) {
  const int n = R.dim();
  Vec<S> out = Vec<S>::Zero(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (int l = 0; l < n; ++l) out(i) += R(i, j, k, l) * Z(j) * X(k) * Y(l);
  return out;
}

/// Ricci tensor Ric(Y, Z) = tr(X ↦ R(X, Y)Z):  Ric_jl = R^i_l i j.
template <class S, class M>
Mat<S> ricci(const M& g, const Vec<S>& q) {
  const int n = g.dim();
  Tensor4<S> R = riemann(g, q);
  Mat<S> Ric = Mat<S>::Zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int l = 0; l < n; ++l)
      for (int i = 0; i < n; ++i) Ric(j, l) += R(i, l, i, j);
  return Ric;
}

/// Scalar curvature μ^jl Ric_jl (= 2K on a surface of Gaussian curvature K).
template <class S, class M>
S scalar_curvature(const M& g, const Vec<S>& q) {
  Mat<S> mi = metric_inverse(g, q);
  Mat<S> Ric = ricci(g, q);
  S s(0);
  for (int j = 0; j < mi.rows(); ++j)
    for (int l = 0; l < mi.cols(); ++l) s += mi(j, l) * Ric(j, l);
  return s;
}

/// Sectional curvature of the plane spanned by X, Y:
/// ⟨R(X,Y)Y, X⟩ / (|X|²|Y|² − ⟨X,Y⟩²).
template <class S, class M>
S sectional_curvature(const M& g, const Vec<S>& q, const Vec<S>& X, const Vec<S>& Y) {
  Mat<S> mu = metric_matrix(g, q);
  Tensor4<S> R = riemann(g, q);
  Vec<S> RXYY = riemann_apply(R, X, Y, Y);
  S num = X.dot(mu * RXYY);
  S den = X.dot(mu * X) * Y.dot(mu * Y) - X.dot(mu * Y) * X.dot(mu * Y);
  return num / den;
}

/// Riemannian volume density sqrt(det μ(q)).
template <class S, class M>
S volume_density(const M& g, const Vec<S>& q) {
  using std::sqrt;
  Mat<S> mu = metric_matrix(g, q);
  return linalg::spd_sqrt_determinant(mu);
}

/// Covariant derivative (∇_X Y)^i = X^j ∂_j Y^i + Γ^i_jk X^j Y^k of vector
/// fields X, Y (generic callables Vec<S> → Vec<S>).
template <class S, class M, class FX, class FY>
Vec<S> covariant_derivative(const M& g, const FX& X, const FY& Y, const Vec<S>& q) {
  Vec<S> x = X(q);
  Vec<S> y = Y(q);
  Mat<S> DY = ad::jacobian([&](const auto& p) { return Y(p); }, q);
  return DY * x + contract(christoffel(g, q), x, y);
}

/// Riemannian gradient μ^{-1} df of a scalar function f.
template <class S, class M, class F>
Vec<S> gradient(const M& g, const F& f, const Vec<S>& q) {
  Vec<S> df = ad::gradient([&](const auto& p) { return f(p); }, q);
  return metric_inverse(g, q) * df;
}

/// Divergence with respect to the Riemannian volume:
/// div X = ∂_i X^i + Γ^j_ji X^i  (= (det μ)^{-1/2} ∂_i((det μ)^{1/2} X^i)).
template <class S, class M, class FX>
S divergence(const M& g, const FX& X, const Vec<S>& q) {
  Mat<S> DX = ad::jacobian([&](const auto& p) { return X(p); }, q);
  Vec<S> x = X(q);
  Tensor3<S> G = christoffel(g, q);
  S d = DX.trace();
  if (NHDIFF_MUTANT("divergence_gamma_dropped")) return d;  // mutant: the flat divergence
  for (int i = 0; i < x.size(); ++i)
    for (int j = 0; j < x.size(); ++j) d += G(j, j, i) * x(i);
  return d;
}

/// Laplace–Beltrami Δf = div grad f = μ^ij (∂_i∂_j f − Γ^k_ij ∂_k f).
template <class S, class M, class F>
S laplace_beltrami(const M& g, const F& f, const Vec<S>& q) {
  auto grad = [&](const auto& p) { return ad::gradient([&](const auto& r) { return f(r); }, p); };
  Mat<S> H = ad::jacobian(grad, q);
  Vec<S> df = ad::gradient([&](const auto& p) { return f(p); }, q);
  Mat<S> mi = metric_inverse(g, q);
  Tensor3<S> G = christoffel(g, q);
  S out(0);
  const int n = static_cast<int>(q.size());
  // mutant: the connection term of the Laplace–Beltrami operator with the wrong sign
  const double sg = NHDIFF_MUTANT("laplace_gamma_sign") ? -1.0 : 1.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      S h = H(i, j);
      for (int k = 0; k < n; ++k) h -= sg * G(k, i, j) * df(k);
      out += mi(i, j) * h;
    }
  return out;
}

}  // namespace nhdiff::geometry
