#pragma once
// The orthonormal frame bundle ρ: F → Q of (Q, μ) in coordinates (paper,
// Section 3, `e:hor-om`, `e:hor-om-coord`, `e:om-coord`, `e:L`).
//
// State layout: x = (q, vec(e)) ∈ R^{n + n²}; e is the n×n matrix whose
// column j is the frame vector e_j (components e^i_j), stored column-major,
// and eᵀ μ(q) e = I on F.  A tangent vector of F at x is a vector
// dx = (δq, vec(δe)) of the same size.
//
//   horizontal lift (e:hor-om-coord):  hl_x(w) = (w, δe),  δe^i_j = −Γ^i_kl w^k e^l_j
//   canonical fields (e:L):           L_i(x) = hl_x(e_i)   (e_i = column i of e)
//   connection form (e:om-coord):     ω_x(δq, δe) = e^{-1}(δe + Γ̃(δq) e) ∈ so(d)
//                                      (Γ̃(δq)^i_l = Γ^i_kl δq^k)
//   right action:                      (q, e)·G = (q, eG),  G ∈ O(d)
// Everything is templated on the scalar so that AD types pass through.
#include <random>

#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/geometry/metric.hpp"

namespace nhdiff::geometry {

template <class S>
struct Frame {
  Vec<S> q;
  Mat<S> e;
};

/// Split x = (q, vec(e)) of size n + n² into (q, e).
template <class S>
Frame<S> frame_split(const Vec<S>& x) {
  const int n = static_cast<int>(std::lround(std::sqrt(double(x.size()) + 0.25) - 0.5));
  if (n + n * n != x.size()) throw InputError("frame_split: state size must be n + n^2");
  Frame<S> f;
  f.q = x.head(n);
  f.e = Eigen::Map<const Mat<S>>(x.data() + n, n, n);
  return f;
}

/// Join (q, e) into x = (q, vec(e)), e column-major.
template <class S>
Vec<S> frame_join(const Vec<S>& q, const Mat<S>& e) {
  const int n = static_cast<int>(q.size());
  if (e.rows() != n || e.cols() != n) throw InputError("frame_join: e must be n x n");
  Vec<S> x(n + n * n);
  x.head(n) = q;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) x(n + j * n + i) = e(i, j);
  return x;
}

/// Horizontal lift of w ∈ T_qQ to the frame (q, e), `e:hor-om-coord`:
/// (δq, δe) = (w, −Γ̃(w) e).
template <class S, class M>
Vec<S> frame_horizontal_lift(const M& g, const Vec<S>& q, const Mat<S>& e, const Vec<S>& w) {
  Tensor3<S> G = christoffel(g, q);
  Mat<S> de = -(contract_first(G, w) * e);
  return frame_join<S>(w, de);
}

/// Canonical horizontal field L_i(x) = hl_x(e_i), `e:L` (i in [0, n)).
template <class S, class M>
Vec<S> canonical_horizontal_field(const M& g, const Vec<S>& x, int i) {
  Frame<S> f = frame_split(x);
  if (i < 0 || i >= f.e.cols())
    throw InputError("canonical_horizontal_field: index i out of range");
  return frame_horizontal_lift<S>(g, f.q, f.e, Vec<S>(f.e.col(i)));
}

/// All canonical fields as the columns of an (n + n²)×n matrix.
template <class S, class M>
Mat<S> canonical_horizontal_fields(const M& g, const Vec<S>& x) {
  Frame<S> f = frame_split(x);
  const int n = static_cast<int>(f.q.size());
  Tensor3<S> G = christoffel(g, f.q);
  Mat<S> L(n + n * n, n);
  for (int i = 0; i < n; ++i) {
    Vec<S> w = f.e.col(i);
    Mat<S> de = -(contract_first(G, w) * f.e);
    L.col(i) = frame_join<S>(w, de);
  }
  return L;
}

/// Levi-Civita connection form ω_x(dx) = e^{-1}(δe + Γ̃(δq) e), `e:om-coord`.
/// It lies in so(d) for dx tangent to F, vanishes on horizontal vectors and
/// is the identity on fundamental fields: ω(d/dt (q, e exp(tA))) = A.
template <class S, class M>
Mat<S> frame_connection_form(const M& g, const Vec<S>& x, const Vec<S>& dx) {
  Frame<S> f = frame_split(x);
  Frame<S> d = frame_split(dx);
  Tensor3<S> G = christoffel(g, f.q);
  Mat<S> inner = d.e + contract_first(G, d.q) * f.e;
  Mat<S> einv = linalg::inverse(f.e);
  return Mat<S>(einv * inner);
}

/// Inverse square root of a symmetric positive definite matrix by the
/// Denman–Beavers iteration (matrix products and inverses only, so any
/// scalar type passes through; converges quadratically for SPD input).
template <class S>
Mat<S> spd_inverse_sqrt(const Mat<S>& A) {
  const int n = static_cast<int>(A.rows());
  Mat<S> Y = A, Z = Mat<S>::Identity(n, n);
  for (int it = 0; it < 60; ++it) {
    Mat<S> Yi = linalg::inverse(Y), Zi = linalg::inverse(Z);
    Mat<S> Yn = S(0.5) * (Y + Zi);
    Mat<S> Zn = S(0.5) * (Z + Yi);
    double change = detail::values(Mat<S>(Zn - Z)).cwiseAbs().maxCoeff();
    Y = Yn;
    Z = Zn;
    if (change < 1e-15 * (1.0 + detail::values(Z).cwiseAbs().maxCoeff())) {
      // one more step to converge the derivative parts too
      Mat<S> Yi2 = linalg::inverse(Y), Zi2 = linalg::inverse(Z);
      Y = S(0.5) * (Y + Zi2);
      Z = S(0.5) * (Z + Yi2);
      break;
    }
  }
  return Z;
}

/// Re-orthonormalise a state that drifted off F by the μ-polar projection
/// e ← e (eᵀ μ e)^{-1/2} (the closest μ-orthonormal frame, same orientation).
template <class S, class M>
Vec<S> reorthonormalize(const M& g, const Vec<S>& x) {
  Frame<S> f = frame_split(x);
  Mat<S> mu = metric_matrix(g, f.q);
  Mat<S> Gm = f.e.transpose() * mu * f.e;
  Mat<S> e = f.e * spd_inverse_sqrt<S>(Gm);
  return frame_join<S>(f.q, e);
}

/// Frame defect ‖eᵀ μ(q) e − I‖_F (0 on F).
template <class S, class M>
S frame_defect(const M& g, const Vec<S>& x) {
  using std::sqrt;
  Frame<S> f = frame_split(x);
  Mat<S> mu = metric_matrix(g, f.q);
  const int n = static_cast<int>(f.q.size());
  Mat<S> D = f.e.transpose() * mu * f.e - Mat<S>::Identity(n, n);
  S s(0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) s += D(i, j) * D(i, j);
  return sqrt(s);
}

/// Right action of G ∈ O(d): (q, e) ↦ (q, e G).
template <class S, class TG>
Vec<S> frame_right_action(const Vec<S>& x, const TG& G) {
  Frame<S> f = frame_split(x);
  Mat<S> Gs = G.template cast<S>();
  return frame_join<S>(f.q, Mat<S>(f.e * Gs));
}

/// A random orthogonal matrix (Haar on O(d) via QR with sign fix).
inline MatX random_orthogonal(int d, std::mt19937_64& rng);

/// A random orthonormal frame at q: e = L^{-T} O with μ(q) = L Lᵀ (Cholesky)
/// and O Haar-random in O(d), so eᵀμe = I to rounding and both orientations
/// occur.
template <class M>
MatX random_frame(const M& g, const VecX& q, std::mt19937_64& rng) {
  const int n = g.dim();
  MatX mu = metric_matrix(g, q);
  Eigen::LLT<MatX> llt(mu);
  MatX O = random_orthogonal(n, rng);
  MatX LT = llt.matrixU();  // Lᵀ
  return LT.triangularView<Eigen::Upper>().solve(O);
}

/// A random orthogonal matrix (Haar on O(d) via QR with sign fix).
inline MatX random_orthogonal(int d, std::mt19937_64& rng) {
  std::normal_distribution<double> N01(0.0, 1.0);
  MatX A(d, d);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) A(i, j) = N01(rng);
  Eigen::HouseholderQR<MatX> qr(A);
  MatX Q = qr.householderQ();
  MatX R = qr.matrixQR().triangularView<Eigen::Upper>();
  for (int j = 0; j < d; ++j)
    if (R(j, j) < 0) Q.col(j) *= -1.0;
  return Q;
}

}  // namespace nhdiff::geometry
