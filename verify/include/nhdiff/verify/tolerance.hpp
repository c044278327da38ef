#pragma once
// The tolerance policy of nhdiff's checks (issue #8 item 6): every
// tolerance a claim compares a residual with comes from one of the rules
// below, and carries its own justification (Tol::why), so the detail of a
// claim says where each bound came from.
//
//   rounding(ops, scale)          an identity exact in real arithmetic,
//                                 evaluated with about `ops` floating-point
//                                 operations on numbers of size `scale`
//                                 (forward-mode AD included: it is exact up
//                                 to rounding):  c · ops · scale · ε;
//   algebraic(n, κ, scale)        a result of a linear solve, QR, SVD or
//                                 eigen-decomposition of size n whose
//                                 condition number κ was MEASURED:
//                                 c · n³ · κ · scale · ε  (the textbook
//                                 backward-error bound of Gaussian
//                                 elimination/Householder, times κ);
//   ode(step_tol, steps)          an adaptive ODE solve with per-step error
//                                 control step_tol over `steps` accepted
//                                 steps: c · steps · step_tol (errors add up
//                                 at most linearly for a stable problem on a
//                                 bounded interval);
//   finite_difference(p, h, D, s) a difference quotient of order p with step
//                                 h of a function whose (p+1)-st derivative
//                                 is bounded by D and whose values are of
//                                 size s:  c · (D h^p + s ε / h);
//   discretisation(C, h, p)       a scheme's bias C h^p with its constant C
//                                 measured (e.g. by a coarser member);
//   quadrature(err)               a quadrature rule whose error estimate
//                                 (difference of two orders) is err: c · err;
//   k_sigma(m, α)                 the number of standard errors for m
//                                 simultaneous two-sided comparisons at
//                                 family-wise false-alarm rate α
//                                 (Bonferroni: Φ⁻¹(1 − α/(2m))).
//
// The safety factor c is kSafety = 10 unless a rule is given another one
// with its reason: rounding bounds are worst-case sums of |terms|·ε, and
// random test points occasionally land where the terms cancel, so one
// decade absorbs the constant of the bound, not a discrepancy.  A residual
// that fails a policy tolerance is a finding, never a reason to raise c.
#include <cmath>
#include <limits>
#include <string>

namespace nhdiff::verify::tol {

inline constexpr double kEps = std::numeric_limits<double>::epsilon();
inline constexpr double kSafety = 10.0;
/// Default number of standard errors of a single statistical comparison:
/// a two-sided 4σ rule has false-alarm probability 6.3e-5 per comparison.
inline constexpr double kSigma = 4.0;

/// A tolerance and the one-line reason for its value.
struct Tol {
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string why;
  operator double() const { return value; }
  /// "why = value" for claim details.
  std::string text() const;
};

Tol rounding(double ops, double scale = 1.0, double safety = kSafety);
Tol algebraic(double n, double kappa, double scale = 1.0, double safety = kSafety);
Tol ode(double step_tol, double steps, double safety = kSafety);
Tol finite_difference(int order, double h, double deriv_bound, double scale,
                      double safety = kSafety);
Tol discretisation(double constant, double h, double order, double safety = 1.0);
Tol quadrature(double error_estimate, double safety = kSafety);
/// A tolerance given as a number with a reason that is not one of the
/// rules above (the reason must be arithmetic; say it).
Tol fixed(double value, std::string why);

/// Φ⁻¹(1 − α/(2m)): standard errors for m simultaneous two-sided
/// comparisons at family-wise false-alarm rate α (α in (0, 1), m ≥ 1).
double k_sigma(int comparisons, double alpha = 1e-4);

}  // namespace nhdiff::verify::tol
