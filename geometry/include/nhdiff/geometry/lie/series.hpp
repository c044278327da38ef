#pragma once
// Scalar coefficient functions of the SO(3)/SE(2)/SE(3) exponential and its
// differentials, as functions of x = θ².  Below a switch point each one is a
// truncated Taylor polynomial in x (A, B: 5 terms below x = 1e-2; C, D, whose
// closed forms cancel, longer series below x = 1; each first omitted term is
// below 3e-18, under half an ulp of the O(1) values), so every derivative is
// kept and AD through exp at the identity is exact; above it the closed form
// is used.  The switch depends only on the value of x, so
// ad::Dual and ceres::Jet pass through either branch.
#include <cmath>

#include "nhdiff/geometry/autodiff.hpp"

namespace nhdiff::geometry::lie::detail {

inline constexpr double kSeriesTheta2 = 1e-2;

/// A(x) = sin θ / θ.
template <class S>
S sinc_x(const S& x) {
  using std::sin;
  using std::sqrt;
  if (ad::value(x) < kSeriesTheta2)
    return S(1.0) - x / 6.0 + x * x / 120.0 - x * x * x / 5040.0 + x * x * x * x / 362880.0;
  S t = sqrt(x);
  return sin(t) / t;
}
/// B(x) = (1 − cos θ) / θ² = ½ (sin(θ/2)/(θ/2))² (the half-angle form has
/// no cancellation).
template <class S>
S cosc_x(const S& x) {
  using std::sin;
  using std::sqrt;
  if (ad::value(x) < kSeriesTheta2)
    return S(0.5) - x / 24.0 + x * x / 720.0 - x * x * x / 40320.0 + x * x * x * x / 3628800.0;
  const S h = S(0.5) * sqrt(x);
  const S q = sin(h) / h;
  return S(0.5) * q * q;
}
/// Below this x = θ² the coefficients C and D, whose closed forms cancel
/// (θ − sin θ ≈ θ³/6; 1 − (θ/2)cot(θ/2) ≈ θ²/12), use longer series; above
/// it the cancellation costs less than one digit.
inline constexpr double kSeriesTheta2Long = 1.0;
/// C(x) = (θ − sin θ) / θ³ = Σ_k (−x)^k/(2k+3)!, 9 terms below x = 1 (the
/// first omitted term, x⁹/21!, is < 2e-20).
template <class S>
S sinc3_x(const S& x) {
  using std::sin;
  using std::sqrt;
  if (ad::value(x) < kSeriesTheta2Long) {
    // Horner in x with c_k = (−1)^k/(2k+3)!.
    double fact = 1.0;
    for (int j = 2; j <= 19; ++j) fact *= j;  // 19! for k = 8
    S r(0.0);
    for (int k = 8; k >= 0; --k) {
      r = r * x + S((k % 2 ? -1.0 : 1.0) / fact);
      fact /= (2.0 * k + 3.0) * (2.0 * k + 2.0);  // (2k+1)! from (2k+3)!
    }
    return r;
  }
  S t = sqrt(x);
  return (t - sin(t)) / (x * t);
}
/// D(x) = (1 − A/(2B)) / θ² = (1 − (θ/2)cot(θ/2))/θ² = Σ_{n≥1} |B_2n| x^{n−1}/(2n)!
/// (B_2n the Bernoulli numbers; inverse of the SO(3) Jacobian, SE(3) log).
/// 11 terms below x = 1: the first omitted one is ≈ 2/(2π)²⁴ < 2e-19.
template <class S>
S dcoef_x(const S& x) {
  if (ad::value(x) < kSeriesTheta2Long) {
    static constexpr double c[11] = {
        1.0 / 12.0,
        1.0 / 720.0,
        1.0 / 30240.0,
        1.0 / 1209600.0,
        1.0 / 47900160.0,
        691.0 / 2730.0 / 479001600.0,                 // B12 / 12!
        7.0 / 6.0 / 87178291200.0,                    // B14 / 14!
        3617.0 / 510.0 / 20922789888000.0,            // B16 / 16!
        43867.0 / 798.0 / 6402373705728000.0,         // B18 / 18!
        174611.0 / 330.0 / 2432902008176640000.0,     // B20 / 20!
        854513.0 / 138.0 / 1124000727777607680000.0,  // B22 / 22!
    };
    S r(0.0);
    for (int k = 10; k >= 0; --k) r = r * x + S(c[k]);
    return r;
  }
  return (S(1.0) - sinc_x(x) / (S(2.0) * cosc_x(x))) / x;
}

}  // namespace nhdiff::geometry::lie::detail
