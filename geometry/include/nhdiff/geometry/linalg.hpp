#pragma once
// Small dense linear algebra that is exact for every scalar type nhdiff
// differentiates through: double, ceres::Jet, nhdiff::ad::Dual (nested to any
// depth), and later SIMD batch types.
//
// Why not Eigen's decompositions: Eigen 3.4's triangular solves with a
// vector right-hand side skip a row whose entry compares equal to zero
// (`numext::not_equal_strict(rhs[i], 0)` in TriangularSolverVector.h).  An
// autodiff scalar compares by its value only, so an entry whose value is
// exactly 0 but whose derivative is not is skipped, and its derivative is
// lost.  That silently breaks PartialPivLU/LLT/LDLT `.solve(vector)` at
// ordinary points with exact zeros (zero velocity components, constant or
// sparse metrics, unit vectors).  The routines below contain no such
// shortcut: every operation is carried out on the full scalar, so the
// derivative parts are the exact derivatives of the value computation.
//
// Which routine to use (docs/conventions.md, "Linear algebra on autodiff
// scalars"):
//   * symmetric positive definite (metrics, Gram matrices): cholesky(),
//     spd_solve(), spd_inverse(), spd_sqrt_determinant() — unpivoted, hence
//     branch-free, so they also run on SIMD batches of paths;
//   * general square (connection blocks, frames, Ω): lu_factor()/solve(),
//     inverse(), determinant() — partial pivoting chosen on the VALUE.  The
//     pivot order is locally constant in the data, so derivatives are those
//     of the same elimination; exact ties are broken by the lowest row.
// A zero pivot (a singular matrix) is not hidden: the division produces
// ±inf/NaN exactly as the value arithmetic would, and `LuFactor::singular`
// says so for callers that want to raise a named error.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "nhdiff/geometry/autodiff.hpp"

namespace nhdiff::linalg {

namespace detail {
/// |value(x)|, the magnitude pivoting decides on.
template <class S>
double magnitude(const S& x) {
  return std::abs(ad::value(x));
}
template <class DA>
using plain_t = Eigen::Matrix<typename DA::Scalar, DA::RowsAtCompileTime, DA::ColsAtCompileTime>;
/// The result type of solving A X = B: rows of A, columns of B, scalar of A.
template <class DA, class DB>
using solve_t = Eigen::Matrix<typename DA::Scalar, DA::ColsAtCompileTime, DB::ColsAtCompileTime>;
}  // namespace detail

/// P A = L U with unit-lower L and upper U packed in `lu`; row i of P A is
/// row perm[i] of A; sign = det P.
template <class M>
struct LuFactor {
  M lu;
  std::vector<int> perm;
  int sign = 1;
  bool singular = false;  ///< some pivot had value exactly 0
};

/// LU factorisation with partial pivoting on the value, no zero shortcuts.
template <class DA>
LuFactor<detail::plain_t<DA>> lu_factor(const Eigen::MatrixBase<DA>& A) {
  using std::swap;
  LuFactor<detail::plain_t<DA>> f;
  f.lu = A;
  const int n = static_cast<int>(f.lu.rows());
  f.perm.resize(n);
  for (int i = 0; i < n; ++i) f.perm[i] = i;
  for (int k = 0; k < n; ++k) {
    int p = k;
    double best = detail::magnitude(f.lu(k, k));
    for (int i = k + 1; i < n; ++i) {
      const double m = detail::magnitude(f.lu(i, k));
      if (m > best) {
        best = m;
        p = i;
      }
    }
    if (!(best > 0.0)) f.singular = true;
    if (p != k) {
      f.lu.row(k).swap(f.lu.row(p));
      swap(f.perm[k], f.perm[p]);
      f.sign = -f.sign;
    }
    for (int i = k + 1; i < n; ++i) {
      f.lu(i, k) /= f.lu(k, k);
      for (int j = k + 1; j < n; ++j) f.lu(i, j) -= f.lu(i, k) * f.lu(k, j);
    }
  }
  return f;
}

/// Solve A X = B from an LU factorisation of A.
template <class M, class DB>
Eigen::Matrix<typename M::Scalar, M::ColsAtCompileTime, DB::ColsAtCompileTime> lu_solve(
    const LuFactor<M>& f, const Eigen::MatrixBase<DB>& B) {
  using S = typename M::Scalar;
  const int n = static_cast<int>(f.lu.rows());
  Eigen::Matrix<S, M::ColsAtCompileTime, DB::ColsAtCompileTime> X(n, B.cols());
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < B.cols(); ++c) X(i, c) = S(B(f.perm[i], c));
  for (int c = 0; c < B.cols(); ++c) {
    for (int i = 1; i < n; ++i)  // L y = P b, unit diagonal
      for (int j = 0; j < i; ++j) X(i, c) -= f.lu(i, j) * X(j, c);
    for (int i = n - 1; i >= 0; --i) {  // U x = y
      for (int j = i + 1; j < n; ++j) X(i, c) -= f.lu(i, j) * X(j, c);
      X(i, c) /= f.lu(i, i);
    }
  }
  return X;
}

/// Solve A X = B for a general square A (vector or matrix B).
template <class DA, class DB>
detail::solve_t<DA, DB> solve(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B) {
  return lu_solve(lu_factor(A), B);
}

/// A^{-1} for a general square A.
template <class DA>
detail::plain_t<DA> inverse(const Eigen::MatrixBase<DA>& A) {
  const int n = static_cast<int>(A.rows());
  using M = detail::plain_t<DA>;
  return lu_solve(lu_factor(A), M::Identity(n, n).eval());
}

/// det A by LU.
template <class DA>
typename DA::Scalar determinant(const Eigen::MatrixBase<DA>& A) {
  using S = typename DA::Scalar;
  auto f = lu_factor(A);
  S d = S(static_cast<double>(f.sign));
  for (int i = 0; i < f.lu.rows(); ++i) d *= f.lu(i, i);
  return d;
}

/// Lower-triangular Cholesky factor L with A = L Lᵀ of a symmetric positive
/// definite A (only the lower triangle of A is read).  Unpivoted and
/// branch-free.
template <class DA>
detail::plain_t<DA> cholesky(const Eigen::MatrixBase<DA>& A) {
  using S = typename DA::Scalar;
  using std::sqrt;
  const int n = static_cast<int>(A.rows());
  detail::plain_t<DA> L = detail::plain_t<DA>::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    S d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    L(j, j) = sqrt(d);
    for (int i = j + 1; i < n; ++i) {
      S s = A(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / L(j, j);
    }
  }
  return L;
}

/// Solve L X = B for lower-triangular L.
template <class DL, class DB>
detail::solve_t<DL, DB> lower_solve(const Eigen::MatrixBase<DL>& L,
                                    const Eigen::MatrixBase<DB>& B) {
  using S = typename DL::Scalar;
  const int n = static_cast<int>(L.rows());
  detail::solve_t<DL, DB> X(n, B.cols());
  for (int c = 0; c < B.cols(); ++c)
    for (int i = 0; i < n; ++i) {
      S s = S(B(i, c));
      for (int j = 0; j < i; ++j) s -= L(i, j) * X(j, c);
      X(i, c) = s / L(i, i);
    }
  return X;
}

/// Solve U X = B for upper-triangular U.
template <class DU, class DB>
detail::solve_t<DU, DB> upper_solve(const Eigen::MatrixBase<DU>& U,
                                    const Eigen::MatrixBase<DB>& B) {
  using S = typename DU::Scalar;
  const int n = static_cast<int>(U.rows());
  detail::solve_t<DU, DB> X(n, B.cols());
  for (int c = 0; c < B.cols(); ++c)
    for (int i = n - 1; i >= 0; --i) {
      S s = S(B(i, c));
      for (int j = i + 1; j < n; ++j) s -= U(i, j) * X(j, c);
      X(i, c) = s / U(i, i);
    }
  return X;
}

/// Solve A X = B for symmetric positive definite A (Cholesky).
template <class DA, class DB>
detail::solve_t<DA, DB> spd_solve(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B) {
  const auto L = cholesky(A);
  return upper_solve(L.transpose(), lower_solve(L, B));
}

/// A^{-1} for symmetric positive definite A, as L^{-T} L^{-1}; the result is
/// exactly symmetric (entry (i, j) and (j, i) are the same sum).
template <class DA>
detail::plain_t<DA> spd_inverse(const Eigen::MatrixBase<DA>& A) {
  using S = typename DA::Scalar;
  using M = detail::plain_t<DA>;
  const int n = static_cast<int>(A.rows());
  const M L = cholesky(A);
  const M Li = lower_solve(L, M::Identity(n, n).eval());  // lower triangular
  M out(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      S s = S(0.0);
      for (int k = i; k < n; ++k) s += Li(k, i) * Li(k, j);
      out(i, j) = s;
      out(j, i) = s;
    }
  return out;
}

/// sqrt(det A) = Π L_ii for symmetric positive definite A.
template <class DA>
typename DA::Scalar spd_sqrt_determinant(const Eigen::MatrixBase<DA>& A) {
  using S = typename DA::Scalar;
  const auto L = cholesky(A);
  S d = S(1.0);
  for (int i = 0; i < L.rows(); ++i) d *= L(i, i);
  return d;
}

}  // namespace nhdiff::linalg
