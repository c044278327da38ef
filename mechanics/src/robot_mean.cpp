// The mean motion of the robot's constrained Brownian motion (robot.hpp,
// RobotMeanLaw; claim sec5:robot-backward-drift).
#include <cmath>
#include <complex>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"

namespace nhdiff::mechanics {
namespace {

using C = std::complex<double>;

/// ∫_0^t e^{c s} ds = (e^{ct} − 1)/c; near c t = 0 by its Taylor series
/// (|ct| < 1e-3: the fifth term is below (1e-3)⁴/120 ≈ 1e-14 relative).
C integral_exp(C c, double t) {
  const C z = c * t;
  if (std::abs(z) < 1e-3) return t * (1.0 + z / 2.0 + z * z / 6.0 + z * z * z / 24.0);
  return (std::exp(z) - 1.0) / c;
}

VecX law_at(const RobotMeanLaw& m, double t, double damping) {
  if (!std::isfinite(t) || t < 0)
    throw InputError("robot mean law: time t must be finite and >= 0");
  VecX q = m.q0 + t * m.half_bh;  // ψ and θ: linear in both laws
  const C w(m.half_bh(2), m.half_bh(3));
  // exponent rate iω/2 − damping/2, with ω/2 = ½ b^h θ = half_bh(4)
  const C cc(-0.5 * damping, m.half_bh(4));
  const C z = C(m.q0(2), m.q0(3)) + w * integral_exp(cc, t);
  q(2) = z.real();
  q(3) = z.imag();
  return q;
}

}  // namespace

VecX RobotMeanLaw::derived(double t) const { return law_at(*this, t, sigma_theta2); }
VecX RobotMeanLaw::printed(double t) const { return law_at(*this, t, 0.0); }

RobotMeanLaw robot_mean_law(const RobotParams& p, const VecX& q0) {
  validate(p);
  if (q0.size() != 5 || !q0.allFinite())
    throw InputError("robot mean law: q0 must have 5 finite entries (psi1 psi2 x y theta)");
  RobotSystem sys{p};
  auto model = make_robot_model(p);
  RobotMeanLaw m;
  m.q0 = q0;
  const VecX b = model->drift(q0.head(2));
  m.half_bh = 0.5 * horizontal_lift_matrix(sys, q0) * b;
  m.sigma_theta2 = constrained_brownian_noise(sys, q0).row(4).squaredNorm();
  return m;
}

}  // namespace nhdiff::mechanics
