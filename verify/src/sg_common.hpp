#pragma once
// Private helpers of the stochastic-geometry claim checks (claims_sg_*.cpp):
// running statistics, and the rule that folds
// several sub-checks of one claim into one Result.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "eigen_reduce.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::verify::sg {

/// Mean and variance by Welford's update; non-finite samples are counted
/// and reported to the running claim (see nhdiff/verify/aggregate.hpp).
using Running = Welford;

/// One part of a claim check.
struct Sub {
  std::string name;
  double residual = 0, tolerance = 0, stderr_ = std::nan("");
  bool ok = false;
  std::string text;
};

inline Sub identity_sub(std::string name, double residual, double tol, std::string text) {
  Sub s;
  s.name = std::move(name);
  s.residual = residual;
  s.tolerance = tol;
  s.ok = std::isfinite(residual) && std::isfinite(tol) && residual <= tol;
  s.text = std::move(text);
  return s;
}

/// Statistical part: |est − expected| ≤ k·se + bias.
inline Sub stat_sub(std::string name, double est, double expected, double se, double k,
                    double bias, std::string text) {
  Sub s;
  s.name = std::move(name);
  s.residual = std::abs(est - expected);
  s.stderr_ = se;
  s.tolerance = k * se + bias;
  s.ok = std::isfinite(s.residual) && std::isfinite(se) && std::isfinite(s.tolerance) &&
         s.residual <= s.tolerance;
  std::ostringstream os;
  os.precision(6);
  os << text << " [estimate " << est << ", expected " << expected << ", se " << se << ", bias budget "
     << bias << ", k " << k << "]";
  s.text = os.str();
  return s;
}

/// A power test: the wrong alternative must miss by more than `factor`
/// times the tolerance of the correct estimate.
inline Sub power_sub(std::string name, double alt_est, double expected, double tol,
                     double factor, std::string text) {
  Sub s;
  s.name = std::move(name);
  s.residual = std::abs(alt_est - expected);
  s.tolerance = factor * tol;
  s.ok = std::isfinite(s.residual) && s.residual > s.tolerance;
  std::ostringstream os;
  os.precision(6);
  os << text << " [wrong alternative gives " << alt_est << ", misses by " << s.residual
     << " > " << factor << " x tolerance " << tol << ": " << (s.ok ? "rejected" : "NOT rejected")
     << "]";
  s.text = os.str();
  return s;
}

/// Fold sub-checks into one Result: the headline residual/tolerance is the
/// sub-check (among those not named power…/order…) with the largest residual/tolerance;
/// the verdict fails if any sub-check (power tests included) fails.
inline Result combine(const std::vector<Sub>& subs, const std::string& head, bool corrected = false) {
  Result r;
  std::ostringstream os;
  os << head;
  bool all = true;
  double worst = -1;
  for (const auto& s : subs) {
    const bool info = s.name.rfind("info", 0) == 0;  // reported, no influence on the verdict
    if (!info) all = all && s.ok;
    os << " | " << s.name << (info ? "" : (s.ok ? " ok" : " FAILED")) << ": " << s.text;
    // power tests and order criteria decide the verdict but are not the headline
    const bool power = s.name.rfind("power", 0) == 0 || s.name.rfind("order", 0) == 0;
    if (power || info) continue;
    const double ratio = s.tolerance > 0 ? s.residual / s.tolerance : (s.residual > 0 ? 1e300 : 0);
    // A NaN ratio (non-finite residual or tolerance) becomes the headline
    // and stays it; otherwise the largest ratio wins.
    const bool take = std::isnan(ratio) ? !std::isnan(worst) : ratio > worst;
    if (take) {
      worst = ratio;
      r.residual = s.residual;
      r.tolerance = s.tolerance;
      r.stderr_ = s.stderr_;
    }
  }
  r.detail = os.str();
  r.verdict = all ? (corrected ? Verdict::corrected : Verdict::confirmed) : Verdict::failed;
  return r;
}

inline std::string fmt_num(double x, int prec = 4) {
  std::ostringstream os;
  os.precision(prec);
  os << x;
  return os.str();
}

}  // namespace nhdiff::verify::sg
