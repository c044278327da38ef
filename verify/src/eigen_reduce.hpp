#pragma once
// NaN-keeping reductions of Eigen expressions for the claim checks.
//
// Eigen's maxCoeff()/minCoeff() (the default NaN handling, and the only one
// before Eigen 3.4, which the build still accepts) return a finite
// coefficient when others are NaN: a NaN entry of a residual vector would
// vanish before the residual reaches an Extremum (aggregate.hpp).  These
// return NaN as soon as any coefficient is not finite, and the same value
// as maxCoeff()/minCoeff() otherwise: the reduction is evaluated exactly as
// before (same expression, same rounding), the finiteness test separately.
#include <Eigen/Core>
#include <limits>

namespace nhdiff::verify {

/// max_i |x_i|, NaN if some x_i is not finite.
template <class Derived>
double max_abs(const Eigen::DenseBase<Derived>& x) {
  const double m = x.derived().cwiseAbs().maxCoeff();
  return x.derived().allFinite() ? m : std::numeric_limits<double>::quiet_NaN();
}

/// max_i x_i, NaN if some x_i is not finite.
template <class Derived>
double max_coeff(const Eigen::DenseBase<Derived>& x) {
  const double m = x.derived().maxCoeff();
  return x.derived().allFinite() ? m : std::numeric_limits<double>::quiet_NaN();
}

/// min_i x_i, NaN if some x_i is not finite.
template <class Derived>
double min_coeff(const Eigen::DenseBase<Derived>& x) {
  const double m = x.derived().minCoeff();
  return x.derived().allFinite() ? m : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace nhdiff::verify
