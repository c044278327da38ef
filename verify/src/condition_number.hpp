#pragma once
// The condition number that the tolerance policy's tol::algebraic(n, κ)
// wants MEASURED (issue #8 item 6): σ_max/σ_min of a square matrix by
// JacobiSVD.  A singular matrix gives +inf and a non-finite one NaN; both
// make tol::algebraic throw, so the claim fails with the reason.
#include <Eigen/SVD>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::verify {

inline double condition_number(const MatX& m) {
  Eigen::JacobiSVD<MatX> svd(m);
  const VecX& sv = svd.singularValues();
  return sv(0) / sv(sv.size() - 1);
}

}  // namespace nhdiff::verify
