#pragma once
// The tangent bundle TQ in standard coordinates (q, q̇) ∈ R^{2n}, and the
// structures the Levi-Civita connection puts on it (paper, Section 2):
// horizontal and vertical lifts, the connector K, the horizontal/vertical
// projections (`hv_dec`), the Sasaki metric σ (`sasaki_metric`), the
// canonical symplectic form Ω = −dθ through TQ ≅ T*Q (`riemannian_omega`,
// `Omega_expression`) and the Liouville volume Ω^n/n!.
//
// A tangent vector X ∈ T_{(q,q̇)}TQ is stored as a 2n-vector (A, B) meaning
// A^i ∂/∂q^i + B^i ∂/∂q̇^i.
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/mutation.hpp"

namespace nhdiff::geometry {

/// A point (q, v) of TQ split from a 2n-vector.
template <class S>
struct TangentPoint {
  Vec<S> q;
  Vec<S> v;
};

template <class S>
Vec<S> join(const Vec<S>& a, const Vec<S>& b) {
  Vec<S> out(a.size() + b.size());
  out << a, b;
  return out;
}

/// Tτ(X) = A: the tangent map of the bundle projection τ: TQ → Q.
template <class S>
Vec<S> tangent_projection(const Vec<S>& X) {
  const int n = static_cast<int>(X.size() / 2);
  return X.head(n);
}

/// Horizontal lift of w ∈ T_qQ at (q, v): (w, −Γ^i_jk v^j w^k)  (`hv_dec`).
template <class S, class M>
Vec<S> horizontal_lift(const M& g, const Vec<S>& q, const Vec<S>& v, const Vec<S>& w) {
  Tensor3<S> G = christoffel(g, q);
  return join<S>(w, -contract(G, v, w));
}

/// Vertical lift vl(v, w) = d/dt (v + t w) = (0, w).
template <class S>
Vec<S> vertical_lift(const Vec<S>& w) {
  return join<S>(Vec<S>::Zero(w.size()), w);
}

/// Connector K (applied as K∘P_ver): K(A, B) = B^i + Γ^i_jk q̇^j A^k.
template <class S, class M>
Vec<S> connector(const M& g, const Vec<S>& q, const Vec<S>& v, const Vec<S>& X) {
  const int n = g.dim();
  Tensor3<S> G = christoffel(g, q);
  return Vec<S>(X.tail(n) + contract(G, v, Vec<S>(X.head(n))));
}

/// Horizontal and vertical parts of X, `hv_dec`.
template <class S>
struct HVSplit {
  Vec<S> hor;
  Vec<S> ver;
};

template <class S, class M>
HVSplit<S> hv_dec(const M& g, const Vec<S>& q, const Vec<S>& v, const Vec<S>& X) {
  const int n = g.dim();
  Tensor3<S> G = christoffel(g, q);
  Vec<S> A = X.head(n);
  Vec<S> gva = contract(G, v, A);
  HVSplit<S> out;
  out.hor = join<S>(A, -gva);
  out.ver = join<S>(Vec<S>::Zero(n), Vec<S>(gva + X.tail(n)));
  return out;
}

/// The 2n×2n matrices of P_hor and P_ver at (q, v).
template <class S, class M>
Mat<S> horizontal_projector(const M& g, const Vec<S>& q, const Vec<S>& v) {
  const int n = g.dim();
  Mat<S> Gt = contract_first(christoffel(g, q), v);
  Mat<S> P = Mat<S>::Zero(2 * n, 2 * n);
  P.topLeftCorner(n, n).setIdentity();
  P.bottomLeftCorner(n, n) = -Gt;
  return P;
}

template <class S, class M>
Mat<S> vertical_projector(const M& g, const Vec<S>& q, const Vec<S>& v) {
  const int n = g.dim();
  Mat<S> Gt = contract_first(christoffel(g, q), v);
  Mat<S> P = Mat<S>::Zero(2 * n, 2 * n);
  P.bottomLeftCorner(n, n) = Gt;
  P.bottomRightCorner(n, n).setIdentity();
  return P;
}

/// The n×2n matrix of the connector K∘P_ver: [Γ̃(v) | I].
template <class S, class M>
Mat<S> connector_matrix(const M& g, const Vec<S>& q, const Vec<S>& v) {
  const int n = g.dim();
  Mat<S> K(n, 2 * n);
  K.leftCols(n) = contract_first(christoffel(g, q), v);
  K.rightCols(n).setIdentity();
  return K;
}

/// Sasaki metric σ(X, Y) = μ(TτX, TτY) + μ(KX, KY) as a 2n×2n matrix in the
/// coordinates (q, q̇).  With Γ̃ = Γ̃(v): σ = [[μ + Γ̃ᵀμΓ̃, Γ̃ᵀμ], [μΓ̃, μ]] —
/// not block-diagonal (`sasaki_metric`).
template <class S, class M>
Mat<S> sasaki_metric(const M& g, const Vec<S>& q, const Vec<S>& v) {
  const int n = g.dim();
  Mat<S> mu = metric_matrix(g, q);
  Mat<S> T = Mat<S>::Zero(n, 2 * n);
  T.leftCols(n).setIdentity();
  Mat<S> K = connector_matrix(g, q, v);
  // mutant: the cometric μ⁻¹ in the vertical part (μ(KX, KY) read with μ⁻¹)
  const Mat<S> mu_v = NHDIFF_MUTANT("sasaki_vertical_cometric") ? metric_inverse(g, q) : mu;
  Mat<S> sigma = T.transpose() * mu * T + K.transpose() * mu_v * K;
  if (NHDIFF_MUTANT("sasaki_offdiag_dropped")) {  // σ read as block-diagonal
    sigma.topRightCorner(n, n).setZero();
    sigma.bottomLeftCorner(n, n).setZero();
  }
  return sigma;
}

/// The Sasaki metric as a metric object on TQ (dimension 2n), so that the
/// whole machinery (Christoffel symbols, curvature, divergence) applies to it.
template <class M>
struct SasakiMetric {
  const M& base;
  int dim() const { return 2 * base.dim(); }
  template <class S>
  Mat<S> operator()(const Vec<S>& x) const {
    const int n = base.dim();
    return sasaki_metric(base, Vec<S>(x.head(n)), Vec<S>(x.tail(n)));
  }
};

/// Liouville one-form θ = μ_ij q̇^j dq^i on TQ ≅ T*Q, components in (q, q̇).
template <class S, class M>
Vec<S> liouville_form(const M& g, const Vec<S>& x) {
  const int n = g.dim();
  Vec<S> q = x.head(n), v = x.tail(n);
  Vec<S> th = Vec<S>::Zero(2 * n);
  th.head(n) = metric_matrix(g, q) * v;
  return th;
}

/// Ω = −dθ as a 2n×2n matrix Ω_ab = Ω(e_a, e_b), by automatic
/// differentiation of θ: (dθ)_ab = ∂_a θ_b − ∂_b θ_a.
template <class S, class M>
Mat<S> omega_by_exterior_derivative(const M& g, const Vec<S>& q, const Vec<S>& v) {
  Vec<S> x = join<S>(q, v);
  Mat<S> J =
      ad::jacobian([&](const auto& p) { return liouville_form(g, p); }, x);  // J(b,a)=∂_a θ_b
  return Mat<S>(-(J.transpose() - J));
}

/// Ω in coordinates by `riemannian_omega`:
/// Ω = ∂_j μ_ik q̇^k dq^i∧dq^j + μ_ij dq^i∧dq̇^j, wedge without ½ (`formula`).
template <class S, class M>
Mat<S> riemannian_omega(const M& g, const Vec<S>& q, const Vec<S>& v) {
  const int n = g.dim();
  Mat<S> mu = metric_matrix(g, q);
  Tensor3<S> d = metric_derivatives(g, q);
  Mat<S> W = Mat<S>::Zero(2 * n, 2 * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      S c(0);
      for (int k = 0; k < n; ++k) c += d(j, i, k) * v(k);
      W(i, j) += c;
      W(j, i) -= c;
      W(i, n + j) += mu(i, j);
      W(n + j, i) -= mu(i, j);
    }
  return W;
}

/// Ω(X, Y) by the global formula `Omega_expression`:
/// μ(TτX, KY) − μ(TτY, KX).
template <class S, class M>
S omega_expression(const M& g, const Vec<S>& q, const Vec<S>& v, const Vec<S>& X, const Vec<S>& Y) {
  const int n = g.dim();
  Mat<S> mu = metric_matrix(g, q);
  Vec<S> KX = connector(g, q, v, X), KY = connector(g, q, v, Y);
  return Vec<S>(X.head(n)).dot(mu * KY) - Vec<S>(Y.head(n)).dot(mu * KX);
}

/// Pfaffian of a skew-symmetric matrix (even size) by skew Gaussian
/// elimination with pivoting; Pf(A)² = det A.
template <class S>
S pfaffian(Mat<S> A) {
  using std::abs;
  const int n = static_cast<int>(A.rows());
  if (n % 2) return S(0);
  S pf(1);
  for (int k = 0; k < n - 1; k += 2) {
    int p = k + 1;
    for (int i = k + 2; i < n; ++i)
      if (abs(ad::value(A(i, k))) > abs(ad::value(A(p, k)))) p = i;
    if (p != k + 1) {
      A.row(k + 1).swap(A.row(p));
      A.col(k + 1).swap(A.col(p));
      pf = -pf;
    }
    if (ad::value(A(k + 1, k)) == 0.0) return S(0);
    pf *= A(k, k + 1);
    if (k + 2 < n) {
      Vec<S> tau = A.col(k).segment(k + 2, n - k - 2) / A(k + 1, k);
      // Eliminate rows/cols k, k+1 (Parlett–Reid skew update):
      // A[k+2:, k+2:] += tau a_{k+1}ᵀ − a_{k+1} tauᵀ with a_{k+1} = A[k+2:, k+1].
      Mat<S> upd = tau * Vec<S>(A.col(k + 1).segment(k + 2, n - k - 2)).transpose();
      A.block(k + 2, k + 2, n - k - 2, n - k - 2) += upd - upd.transpose();
    }
  }
  return pf;
}

/// Coefficient of the Liouville volume Ω^n/n! on dq^1∧dq̇^1∧…∧dq^n∧dq̇^n
/// (the symplectic ordering): the Pfaffian of Ω in that ordering.
template <class S, class M>
S liouville_volume_density(const M& g, const Vec<S>& q, const Vec<S>& v) {
  const int n = g.dim();
  Mat<S> W = riemannian_omega(g, q, v);
  Eigen::VectorXi perm(2 * n);  // symplectic ordering (q1, q̇1, q2, q̇2, ...)
  for (int i = 0; i < n; ++i) {
    perm(2 * i) = i;
    perm(2 * i + 1) = n + i;
  }
  Mat<S> Wp(2 * n, 2 * n);
  for (int a = 0; a < 2 * n; ++a)
    for (int b = 0; b < 2 * n; ++b) Wp(a, b) = W(perm(a), perm(b));
  return pfaffian(Wp);
}

}  // namespace nhdiff::geometry
