#pragma once
// Finite-difference references for the AD cross-checks.
//
// fd_jacobian uses the 4th-order Richardson-extrapolated central difference
//   D(h) = [8(f(x+h) − f(x−h)) − (f(x+2h) − f(x−2h))] / (12h)
// with h = 1e-3: truncation ≈ h⁴|f⁽⁵⁾|/30 ≈ 3e-14·|f⁽⁵⁾| and rounding
// ≈ 1.5·ε|f|/h ≈ 3e-13·|f|.  For the O(1) smooth test functions used here
// (|f⁽⁵⁾| ≲ 1e2) an agreement tolerance of 1e-9 relative to 1 + |value| is
// therefore conservative by two orders while catching any wrong derivative.
#include <random>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::test {

inline constexpr double kFdTol = 1e-9;

template <class F>
MatX fd_jacobian(const F& f, const VecX& x, double h = 1e-3) {
  VecX f0 = f(x);
  MatX J(f0.size(), x.size());
  for (int k = 0; k < x.size(); ++k) {
    VecX e = VecX::Zero(x.size());
    e(k) = h;
    VecX d1 = f(VecX(x + e)) - f(VecX(x - e));
    VecX d2 = f(VecX(x + 2 * e)) - f(VecX(x - 2 * e));
    J.col(k) = (8.0 * d1 - d2) / (12.0 * h);
  }
  return J;
}

/// Max |A − B| relative to 1 + max |B|.
inline double rel_err(const MatX& A, const MatX& B) {
  return (A - B).cwiseAbs().maxCoeff() / (1.0 + B.cwiseAbs().maxCoeff());
}

}  // namespace nhdiff::test
