#pragma once
// Bias budget for paths dropped by a Monte Carlo run (a chart edge, a
// domain boundary the exact process never reaches, a non-finite state).
//
// An ensemble that stops some paths reports m = E[f(X_t) | τ > t], the mean
// over the survivors, while the claim is about E f(X_t).  With P = P(τ ≤ t):
//   E f − m = E[f 1{τ≤t}] − m P,
//   |E[f 1{τ≤t}]| ≤ √P √(E f²)           (Cauchy–Schwarz),
//   |m| P ≤ P √(E[f² | τ > t]) ≤ P √(E f² / (1 − P)),
// so |E f − m| ≤ √P √(E f²) (1 + √(P / (1 − P))).  Both factors are
// estimated, so both enter as upper confidence values:
//   * P from the stopped count: the Wilson score upper bound at k standard
//     errors (it stays positive when no path stopped: k²/(M + k²) for 0 of
//     M — a run that stopped nothing still only shows P ≲ k²/M);
//   * E f² is an upper value the caller supplies and states (an a-priori
//     bound such as |f| ≤ 1, or the survivors' second moment plus k of its
//     standard errors — the stopped paths' f is not observed, so this is a
//     proxy that the caller must name in the claim's detail text).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

namespace nhdiff::verify {

/// Wilson score upper confidence bound on a probability from `stopped` of
/// `paths` trials at k standard errors.  NaN for paths < 1 or a count
/// outside [0, paths] (so a broken input fails the claim that uses it).
inline double wilson_upper(std::int64_t stopped, std::int64_t paths, double k) {
  if (paths < 1 || stopped < 0 || stopped > paths || !(k >= 0))
    return std::numeric_limits<double>::quiet_NaN();
  const double M = static_cast<double>(paths);
  const double p = static_cast<double>(stopped) / M;
  const double k2 = k * k;
  const double centre = p + k2 / (2 * M);
  const double half = k * std::sqrt(p * (1 - p) / M + k2 / (4 * M * M));
  const double u = (centre + half) / (1 + k2 / M);
  return u < 1.0 ? u : 1.0;
}

struct SurvivalBias {
  double p_upper = 0;        ///< upper confidence value of P(τ ≤ t)
  double second_moment = 0;  ///< the upper value of E f² used
  double bound = 0;          ///< bound on |E f − E[f | τ > t]|
  std::string text() const;  ///< one line for a claim's detail
};

/// The bound above from `stopped` of `paths` paths (upper value at k
/// standard errors) and an upper value of E f².  NaN-propagating: a
/// non-finite or negative second moment gives a NaN bound.
inline SurvivalBias survival_bias(std::int64_t stopped, std::int64_t paths,
                                  double second_moment_upper, double k) {
  SurvivalBias b;
  b.p_upper = wilson_upper(stopped, paths, k);
  b.second_moment = second_moment_upper;
  const double P = b.p_upper;
  if (!(second_moment_upper >= 0) || !std::isfinite(second_moment_upper) || !std::isfinite(P)) {
    b.bound = std::numeric_limits<double>::quiet_NaN();
    return b;
  }
  const double extra = P < 1.0 ? std::sqrt(P / (1.0 - P)) : std::numeric_limits<double>::infinity();
  b.bound = std::sqrt(P) * std::sqrt(second_moment_upper) * (1.0 + extra);
  return b;
}

inline std::string SurvivalBias::text() const {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "dropped-path budget √P(τ≤t)·√E f²·(1+√(P/(1−P))) = %.3g (P ≤ %.3g, E f² ≤ %.4g)",
                bound, p_upper, second_moment);
  return buf;
}

}  // namespace nhdiff::verify
