#pragma once
// Small dense linear algebra that runs on SIMD lanes: every routine is
// generic in the scalar (double, the SIMD batch, forward duals of either)
// and takes no branch on a value.  Where a pivot must be chosen it is chosen
// lane by lane with selects, so each lane gets the row exchanges its own
// values ask for; a lane whose matrix is singular (a zero pivot, a
// non-positive Cholesky pivot) turns non-finite, and the engine stops it
// with that reason while the other lanes go on.
//
// Why not Eigen's decompositions: they compare values (pivoting), which a
// batch cannot do, and Eigen's triangular solves skip right-hand-side
// entries equal to zero, which drops their dual parts (see
// geometry/linalg.hpp); its product kernels compare scalars for some shapes.
// Every loop here is explicit.
#include <Eigen/Core>
#include <cmath>
#include <type_traits>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/stochastic/simd.hpp"

namespace nhdiff::stochastic::lane {

/// The lane values of a scalar: x for double and batches, the value part
/// (recursively) for duals.
template <class S>
inline auto value_of(const S& x) {
  if constexpr (requires {
                  x.a;
                  x.d;
                })
    return value_of(x.a);
  else
    return x;
}

/// mask ? a : b lane by lane, for any scalar of the family (a dual selects
/// its value and derivative parts alike).
template <class Mask, class S>
inline S choose(const Mask& m, const S& a, const S& b) {
  if constexpr (requires {
                  a.a;
                  a.d;
                })
    return S(choose(m, a.a, b.a), choose(m, a.d, b.d));
  else
    return simd::select(m, a, b);
}

template <class S>
inline auto magnitude(const S& x) {
  using std::abs;
  return abs(value_of(x));
}

/// A matrix of type M with r rows and c columns (entries unset): resized
/// where M is dynamic, default-constructed where it is fixed (Eigen's
/// two-argument constructor would set the entries of a fixed 2-vector).
template <class M>
M sized(Eigen::Index r, Eigen::Index c) {
  M m;
  if constexpr (M::RowsAtCompileTime == Eigen::Dynamic || M::ColsAtCompileTime == Eigen::Dynamic)
    m.resize(r, c);
  return m;
}

/// C = A B by explicit loops.
template <class MA, class MB>
auto mul(const MA& A, const MB& B) {
  using S = typename MA::Scalar;
  auto C =
      sized<Eigen::Matrix<S, MA::RowsAtCompileTime, MB::ColsAtCompileTime>>(A.rows(), B.cols());
  for (Eigen::Index r = 0; r < A.rows(); ++r)
    for (Eigen::Index c = 0; c < B.cols(); ++c) {
      S v = A(r, 0) * B(0, c);
      for (Eigen::Index k = 1; k < A.cols(); ++k) v += A(r, k) * B(k, c);
      C(r, c) = v;
    }
  return C;
}
/// Aᵀ B by explicit loops.
template <class MA, class MB>
auto tmul(const MA& A, const MB& B) {
  using S = typename MA::Scalar;
  auto C =
      sized<Eigen::Matrix<S, MA::ColsAtCompileTime, MB::ColsAtCompileTime>>(A.cols(), B.cols());
  for (Eigen::Index r = 0; r < A.cols(); ++r)
    for (Eigen::Index c = 0; c < B.cols(); ++c) {
      S v = A(0, r) * B(0, c);
      for (Eigen::Index k = 1; k < A.rows(); ++k) v += A(k, r) * B(k, c);
      C(r, c) = v;
    }
  return C;
}

/// X = A⁻¹ B (A square) by Gaussian elimination with partial pivoting
/// chosen lane by lane: for each column the rows below are compared with
/// the pivot row on every lane's values and exchanged where larger, by
/// selects; then elimination and back substitution.  A singular lane gets
/// a zero pivot and non-finite entries.
template <class MA, class MB>
auto solve(MA A, MB B) {
  using S = typename MA::Scalar;
  const Eigen::Index n = A.rows(), r = B.cols();
  for (Eigen::Index p = 0; p < n; ++p) {
    auto best = magnitude(A(p, p));
    for (Eigen::Index q = p + 1; q < n; ++q) {
      const auto mq = magnitude(A(q, p));
      const auto swap = mq > best;
      best = simd::select(swap, mq, best);
      for (Eigen::Index c = p; c < n; ++c) {
        const S ap = A(p, c), aq = A(q, c);
        A(p, c) = choose(swap, aq, ap);
        A(q, c) = choose(swap, ap, aq);
      }
      for (Eigen::Index c = 0; c < r; ++c) {
        const S bp = B(p, c), bq = B(q, c);
        B(p, c) = choose(swap, bq, bp);
        B(q, c) = choose(swap, bp, bq);
      }
    }
    for (Eigen::Index q = p + 1; q < n; ++q) {
      const S l = A(q, p) / A(p, p);
      for (Eigen::Index c = p + 1; c < n; ++c) A(q, c) -= l * A(p, c);
      for (Eigen::Index c = 0; c < r; ++c) B(q, c) -= l * B(p, c);
    }
  }
  for (Eigen::Index q = n - 1; q >= 0; --q)
    for (Eigen::Index c = 0; c < r; ++c) {
      S v = B(q, c);
      for (Eigen::Index k = q + 1; k < n; ++k) v -= A(q, k) * B(k, c);
      B(q, c) = v / A(q, q);
    }
  return B;
}

/// X = G⁻¹ B for a symmetric positive definite G by Cholesky G = L Lᵀ
/// without pivoting (none is needed for SPD matrices); a lane whose G is
/// not positive definite gets the square root of a non-positive pivot:
/// non-finite.
template <class MG, class MB>
auto spd_solve(const MG& G, MB B) {
  using S = typename MG::Scalar;
  using std::sqrt;
  const Eigen::Index n = G.rows(), r = B.cols();
  MG L = G;
  for (Eigen::Index j = 0; j < n; ++j) {
    S d = G(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    // sqrt of a non-positive value is NaN, or 0 (then the divisions give ±inf).
    L(j, j) = sqrt(d);
    for (Eigen::Index i = j + 1; i < n; ++i) {
      S v = G(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v / L(j, j);
    }
  }
  for (Eigen::Index c = 0; c < r; ++c) {
    for (Eigen::Index i = 0; i < n; ++i) {  // L y = b
      S v = B(i, c);
      for (Eigen::Index k = 0; k < i; ++k) v -= L(i, k) * B(k, c);
      B(i, c) = v / L(i, i);
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {  // Lᵀ x = y
      S v = B(i, c);
      for (Eigen::Index k = i + 1; k < n; ++k) v -= L(k, i) * B(k, c);
      B(i, c) = v / L(i, i);
    }
  }
  return B;
}

/// U with Uᵀ G U = I by Gram–Schmidt of the unit vectors in the inner
/// product G (SPD): u_a ∝ e_a − Σ_{b<a} (e_aᵀ G u_b) u_b, upper triangular.
/// A lane where G is not positive definite (rank drop) gets non-finite
/// columns.
template <class MG>
MG gram_schmidt(const MG& G) {
  using S = typename MG::Scalar;
  using std::sqrt;
  const Eigen::Index m = G.rows();
  MG U = sized<MG>(m, m);
  for (Eigen::Index r = 0; r < m; ++r)
    for (Eigen::Index c = 0; c < m; ++c) U(r, c) = S(r == c ? 1.0 : 0.0);
  for (Eigen::Index a = 0; a < m; ++a) {
    for (Eigen::Index b = 0; b < a; ++b) {
      S dot =
          S(0.0);  // e_aᵀ G u_b (as the scalar route: v·(G u_b) with v = e_a minus earlier terms)
      for (Eigen::Index i = 0; i < m; ++i) {
        S gu = S(0.0);
        for (Eigen::Index k = 0; k < m; ++k) gu += G(i, k) * U(k, b);
        dot += U(i, a) * gu;
      }
      for (Eigen::Index i = 0; i < m; ++i) U(i, a) -= dot * U(i, b);
    }
    S nrm = S(0.0);
    for (Eigen::Index i = 0; i < m; ++i) {
      S gv = S(0.0);
      for (Eigen::Index k = 0; k < m; ++k) gv += G(i, k) * U(k, a);
      nrm += U(i, a) * gv;
    }
    const S inv = S(1.0) / sqrt(nrm);
    for (Eigen::Index i = 0; i < m; ++i) U(i, a) *= inv;
  }
  return U;
}

}  // namespace nhdiff::stochastic::lane
