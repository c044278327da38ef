#pragma once
// Private helpers of the stochastic-geometry claim checks (claims_sg_*.cpp):
// running statistics, the statistical constants, power tests of simulated
// alternatives (sub-checks are declared with verify::Checks).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "eigen_reduce.hpp"
#include "nhdiff/verify/aggregate.hpp"
#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/tolerance.hpp"

namespace nhdiff::verify::sg {

/// Mean and variance by Welford's update; non-finite samples are counted
/// and reported to the running claim (see nhdiff/verify/aggregate.hpp).
using Running = Welford;

/// Number of standard errors of each statistical comparison of the sg
/// claims (the policy's single-comparison rule, tol::kSigma = 4).
inline constexpr double kK = tol::kSigma;

/// Bias budget of a weak-order-1 scheme from coupled members at h and 2h on
/// one Brownian path: the measured change |Δ| plus 3 of its standard
/// errors (the change is itself an estimate; 3 se cover its noise with
/// probability 0.9973 per comparison).
inline constexpr double kBiasSe = 3.0;
inline double coupled_bias(double delta, double delta_se) {
  return std::abs(delta) + kBiasSe * delta_se;
}

/// A wrong alternative must miss the expected value by more than
/// kPowerFactor times the tolerance of the correct estimate (three
/// tolerances: far outside what noise and bias allow the right answer).
inline constexpr double kPowerFactor = 3.0;

/// Power test of a simulated wrong alternative: ok iff
/// |alt_est − expected| > factor · tol.
inline SubCheck& power_alt(Checks& c, std::string name, double alt_est, double expected, double tol,
                           double factor, const std::string& text) {
  std::ostringstream os;
  os.precision(6);
  os << text << (text.empty() ? "" : " ") << "[wrong alternative gives " << alt_est << ", expected "
     << expected << ", threshold " << factor << " x tolerance " << tol << "]";
  return c.power(std::move(name), std::abs(alt_est - expected), factor * tol, os.str());
}

/// A simulated alternative that is reported only (not expected to be
/// rejected, or not a plausible mistake): its miss in the text.
inline SubCheck& info_alt(Checks& c, std::string name, double alt_est, double expected, double tol,
                          const std::string& text) {
  std::ostringstream os;
  os.precision(6);
  os << text << " [alternative gives " << alt_est << ", misses " << expected << " by "
     << std::abs(alt_est - expected) << " (tolerance of the right estimate " << tol << ")]";
  return c.info(std::move(name), os.str());
}

/// Spectral condition number of an SPD matrix (NaN-keeping reductions).
inline double spd_cond(const MatX& m) {
  Eigen::SelfAdjointEigenSolver<MatX> es(m, Eigen::EigenvaluesOnly);
  return max_coeff(es.eigenvalues()) / min_coeff(es.eigenvalues());
}

inline std::string fmt_num(double x, int prec = 4) {
  std::ostringstream os;
  os.precision(prec);
  os << x;
  return os.str();
}

}  // namespace nhdiff::verify::sg
