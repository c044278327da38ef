#pragma once
// The noisy wheels of Section 5.2 (systems/wheels.hpp) as a model
// (stochastic/model.hpp): the one description of the equation.  The batch
// engine compiles it into vector kernels (`nhdiff simulate wheels`), and
// wheels_system is its erased view (to_system) for the Scheme-based tools.
//
// With ξ1, ξ2 the constraint fields of the robot (e:xi_i; they depend on R
// and c only),
//   ξ1 = (1, 0, −(R/2) cos θ, −(R/2) sin θ, −R/(2c)),
//   ξ2 = (0, 1, −(R/2) cos θ, −(R/2) sin θ,  R/(2c)),
//   δq = −λ(t)((ρ+c)/R ξ1 + (ρ−c)/R ξ2) δt + √D1 ξ1 δW¹ + √D2 ξ2 δW²,
// λ(t) = 2t on [0, t1), 2(t − T)/(t1 − T) on [t1, T], 0 after T.
// mechanics/tests/test_wheels_batch.cpp checks drift and noise against this
// equation built from robot_xi1/2 of the robot model at random states and
// times on every piece of λ.
#include <cmath>
#include <vector>

#include "nhdiff/mechanics/systems/wheels.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/static_sde.hpp"

namespace nhdiff::mechanics {

struct WheelsSde {
  static constexpr int dim = 5;
  static constexpr int noise_dim = 2;
  static constexpr stochastic::NoiseClass noise_class = stochastic::NoiseClass::general;
  static constexpr stochastic::Calculus calculus = stochastic::Calculus::stratonovich;

  WheelsParams p;

  std::vector<double> breakpoints() const { return {wheels_t1(), wheels_T()}; }

  /// λ(t); t is a time (double or an AD scalar), never a batch of lanes.
  template <class T>
  static T lambda(const T& t) {
    const double t1 = wheels_t1(), T1 = wheels_T();
    if (t < t1) return T(2.0) * t;
    if (t <= T1) return T(2.0) * (t - T1) / (t1 - T1);
    return T(0.0);
  }

  template <class S, class T>
  Eigen::Matrix<S, 5, 1> drift(const T& t, const Eigen::Matrix<S, 5, 1>& q) const {
    using std::cos, std::sin;
    return coefficients_at<S>(t, sin(q(4)), cos(q(4))).drift;
  }
  template <class S, class T>
  Eigen::Matrix<S, 5, 2> noise(const T& t, const Eigen::Matrix<S, 5, 1>& q) const {
    using std::cos, std::sin;
    return coefficients_at<S>(t, sin(q(4)), cos(q(4))).noise;
  }
  /// Both at once, sin θ and cos θ computed once (batch kernels).
  template <class S, class T>
  stochastic::Coefficients<WheelsSde, S> coefficients(const T& t,
                                                      const Eigen::Matrix<S, 5, 1>& q) const {
    const auto [s, c] = simd::sincos(q(4));
    return coefficients_at<S>(t, s, c);
  }

 private:
  template <class S, class T>
  stochastic::Coefficients<WheelsSde, S> coefficients_at(const T& t, const S& s, const S& c) const {
    const T lam = lambda(t);
    // ξ1 and ξ2 share their (x, y) rows h = −(R/2)(cos θ, sin θ).
    const S hx = (-0.5 * p.R) * c, hy = (-0.5 * p.R) * s;
    const double th = p.R / (2 * p.c);
    const T k1 = -lam * ((p.rho + p.c) / p.R), k2 = -lam * ((p.rho - p.c) / p.R);
    stochastic::Coefficients<WheelsSde, S> out;
    out.drift(0) = S(k1);
    out.drift(1) = S(k2);
    out.drift(2) = hx * S(k1 + k2);
    out.drift(3) = hy * S(k1 + k2);
    out.drift(4) = S(th * (k2 - k1));
    const double a1 = std::sqrt(p.D1), a2 = std::sqrt(p.D2);
    out.noise(0, 0) = S(a1);
    out.noise(1, 0) = S(0.0);
    out.noise(2, 0) = a1 * hx;
    out.noise(3, 0) = a1 * hy;
    out.noise(4, 0) = S(-a1 * th);
    out.noise(0, 1) = S(0.0);
    out.noise(1, 1) = S(a2);
    out.noise(2, 1) = a2 * hx;
    out.noise(3, 1) = a2 * hy;
    out.noise(4, 1) = S(a2 * th);
    return out;
  }
};

/// `nhdiff simulate wheels` on the batch kernels (scheme: a batch scheme
/// name, batch_schemes.hpp), with the type-erased engine's options (threads,
/// checkpoints, parts, cancel, observe); compiled once, in
/// mechanics/src/wheels_batch.cpp.
stochastic::EnsembleResult wheels_batch_run(const WheelsParams& p, const VecX& x0,
                                            const stochastic::EnsembleOptions& o,
                                            const std::string& scheme = "euler-heun");
/// The same at two step sizes on one Brownian path (SimulationSpec::batch_pair).
stochastic::EnsembleResult wheels_batch_pair(const WheelsParams& p, const VecX& x0,
                                             const stochastic::EnsembleOptions& o,
                                             const std::string& scheme, int coarsen,
                                             const stochastic::CoupledObserve& observe,
                                             int observe_dim);

}  // namespace nhdiff::mechanics
