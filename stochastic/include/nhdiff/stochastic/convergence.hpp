#pragma once
// Measured strong order of convergence of a scheme, with a confidence
// interval: the estimator behind bench/orders (papers/orders.md), as a
// library function for a user's own System.
//
//   StrongOrderOptions o;  o.paths = 1000;  o.seed = 7;  o.t_end = 1.0;
//   OrderEstimate e = strong_order(sys, *make_scheme("milstein"), x0,
//                                  exact_solution_on_path, o);
//   // or against a finer reference scheme on the same Brownian path:
//   OrderEstimate f = strong_order(sys, *make_scheme("euler-heun"), x0,
//                                  *make_scheme("srk15"), 4, o);
//   bool ok = order_consistent(e, 1.0);   // the pass rule of bench/orders
//
// Method: `paths` Brownian paths (the engine's Philox streams, seed), each
// refined by the Brownian bridge over `levels` dyadic levels starting from
// `base_steps` uniform steps, so every level sees the same path.  At each
// level the RMS over paths of |X_T^scheme − X_T^ref| is formed, X^ref the
// exact solution on that path or the reference scheme `extra` levels finer.
// The order is minus the least-squares slope of log2 RMS error against
// level; the interval is the paired bootstrap (`bootstrap` resamples of
// whole paths, all levels together) at the given confidence.
//
// Pass rule (order_consistent): the interval widened by `allowance`
// (pre-asymptotic spread, default 0.15) contains the declared order, its
// lower end exceeds declared − 0.5, and its width is at most `max_width`
// (default 0.3: a wider interval, once widened, would hold both an order
// and that order ± 0.5, so it separates nothing).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "nhdiff/stochastic/brownian.hpp"
#include "nhdiff/stochastic/schemes.hpp"

namespace nhdiff::stochastic {

struct StrongOrderOptions {
  int paths = 1000;
  int base_steps = 4;  ///< steps of the coarsest level
  int levels = 5;      ///< dyadic levels (≥ 3)
  double t0 = 0.0;
  double t_end = 1.0;
  std::uint64_t seed = 1;
  int bootstrap = 4000;          ///< bootstrap resamples (≥ 100)
  double confidence = 0.999;     ///< two-sided, in (0, 1)
  SchemeOptions scheme_options;  ///< for the scheme under test
};

struct OrderEstimate {
  double order = 0, lo = 0, hi = 0;  ///< point estimate and confidence interval
  std::vector<int> steps;            ///< steps per level
  std::vector<double> rms_error;     ///< RMS error at t_end per level
  int paths = 0;
  double confidence = 0;
  std::string note;  ///< paths, levels, reference, bootstrap (for reports)
};

/// The exact solution at t_end on a given Brownian path (path.total(0) is
/// W(t_end) − W(t0)).
using ExactOnPath = std::function<VecX(const BrownianPath&)>;

OrderEstimate strong_order(const System& sys, const Scheme& scheme, const VecX& x0,
                           const ExactOnPath& exact, const StrongOrderOptions& opt = {});
/// Against `reference` run `extra_levels` (≥ 1) levels finer than the finest level.
OrderEstimate strong_order(const System& sys, const Scheme& scheme, const VecX& x0,
                           const Scheme& reference, int extra_levels,
                           const StrongOrderOptions& opt = {});

/// Gauss–Hermite nodes and weights for E f(ξ), ξ ~ N(0, 1) (probabilists'
/// Hermite polynomials, Golub–Welsch): exact for polynomials of degree
/// ≤ 2n − 1.
void gauss_hermite(int n, std::vector<double>& x, std::vector<double>& w);

/// E[M] and E[M ⊗ M] of the one-step map x ↦ M x of `scheme` on a linear
/// system (dx = A x dt + Σ_j B_j x dW_j: the map of every scheme here is
/// linear in x), by exact enumeration of the three-point ΔŴ and two-point V
/// (RandomKind::three_point) or by Gauss–Hermite quadrature with `nodes`
/// nodes per Gaussian variable (ΔW, and the area variable of gaussian_area
/// schemes).  With them E x_n = (E M)^n x0 and E x_n ⊗ x_n = (E M⊗M)^n x0⊗x0
/// exactly: the weak-order studies need no Monte Carlo.
void linear_step_moments(const System& sys, const Scheme& scheme, const SchemeOptions& opt,
                         double h, int nodes, MatX& EM, MatX& EMM);

/// Minus the least-squares slope of log2 errors against level 0, 1, ...:
/// the measured order when each level halves the step.
double order_from_log2_errors(const std::vector<double>& log2_errors);

struct OrderRule {
  double allowance = 0.15;
  double max_width = 0.3;
};
/// The pass rule above; `why` (optional) receives a one-line reason when it
/// fails.  NaN ends fail.
bool order_consistent(const OrderEstimate& e, double declared, const OrderRule& rule = {},
                      std::string* why = nullptr);

}  // namespace nhdiff::stochastic
