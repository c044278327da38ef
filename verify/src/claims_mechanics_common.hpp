#pragma once
// Private helpers of the mechanics claim checks (claims_mechanics*.cpp):
// measured condition numbers for the tolerance policy (tolerance.hpp) and
// the margin of their power tests.
#include <Eigen/SVD>
#include <sstream>
#include <string>

#include "nhdiff/geometry/types.hpp"
#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::verify::mcheck {

/// A wrong alternative must miss by this many tolerances to count as
/// rejected: two decades, so that it is rejected by the formula it gets
/// wrong and not by rounding at the edge of the tolerance.
inline constexpr double kPowerMargin = 100.0;

inline std::string num(double x) {
  std::ostringstream os;
  os.precision(4);
  os << x;
  return os.str();
}

/// s_max / s_min of a matrix of full rank (its condition number).
inline double cond(const MatX& M) {
  const VecX s = Eigen::JacobiSVD<MatX>(M).singularValues();
  return s(0) / s(s.size() - 1);
}

/// s_max / s_{rank−1}: the condition of a matrix of rank `rank` on its row
/// space (what the accuracy of its SVD null space depends on).
inline double cond_rank(const MatX& M, int rank) {
  const VecX s = Eigen::JacobiSVD<MatX>(M).singularValues();
  return s(0) / s(rank - 1);
}

/// Condition of the Gram matrix Φ μ^{-1} Φᵀ that Π = I − μ^{-1}Φᵀ(Φμ^{-1}Φᵀ)^{-1}Φ
/// is solved with, for Φ with its rows scaled to unit length: Π does not
/// change under a row scaling of Φ, and the error of the Cholesky solve is
/// governed by the best-scaled condition (van der Sluis), not by the raw
/// one, which the units of the constraint rows (R, c, ...) inflate.
inline double cond_gram(const MatX& Phi, const MatX& mu) {
  MatX P = Phi;
  for (int i = 0; i < P.rows(); ++i) P.row(i) /= P.row(i).norm();
  return cond(MatX(P * mu.inverse() * P.transpose()));
}

/// Two error sources added: the sum of two policy tolerances.
inline tol::Tol plus(const tol::Tol& a, const tol::Tol& b) {
  return tol::fixed(a.value + b.value, a.why + " + " + b.why);
}

/// Tolerance of a comparison of AD evaluations (~ops flops on O(1) data,
/// relative residuals) through solves/SVDs of size ≤ n with measured
/// condition kappa.
inline tol::Tol ad_tol(double ops, double n, double kappa) {
  return plus(tol::rounding(ops, 1.0), tol::algebraic(n, kappa));
}

}  // namespace nhdiff::verify::mcheck
