#pragma once
// Planning under noise for the wheels of Section 5.2 (`nhdiff plan wheels`):
// open-loop wheel speeds whose MEAN position follows the nominal path.
//
// The controlled model.  With wheel speeds u1(t), u2(t) (dψ_i/dt of the
// noise-free robot; the paper's control is u1 = (ρ+c)λ/R, u2 = (ρ−c)λ/R) the
// noisy robot on Q = T² × SE(2) is the Stratonovich equation
//     δq = −(u1(t) ξ1 + u2(t) ξ2) δt + √D1 ξ1 δW¹ + √D2 ξ2 δW²,
// ξ_i the constraint fields of e:xi_i (systems/robot.hpp).  Equivalently the
// forward speed v = R(u1 + u2)/2 and the turning rate ω = R(u1 − u2)/(2c);
// the paper's control is v = ρλ, ω = λ, and we write a general one as the
// speed profile λ = v/ρ and the steering term σ = ω − λ.
//
// Its mean equations close, for every open-loop control:
//   * the θ-row of the drift is ω(t) and the θ-row of the noise is the
//     constant (−√D1, √D2) R/(2c), so θ_t = π/2 + ∫_0^t ω + (additive
//     Brownian term) is Gaussian with mean Θ(t) = π/2 + ∫_0^t ω and variance
//     2a t, a = (D1 + D2) R²/(8c²), whatever the control;
//   * the Stratonovich→Itô correction ½ Σ_k D_k (Dξ_k) ξ_k involves only the
//     noise fields, so it is the control-free (κ sin θ, −κ cos θ) on the
//     (x, y)-rows, κ = (D2 − D1) R²/(8c) (as for the paper's control, claim
//     e:A^u); the tests check it on the controlled System by AD;
//   * the Itô drift of z = x + iy is therefore (v(t) − iκ) e^{iθ}, and with
//     E e^{iθ_s} = e^{iΘ(s) − a s} (Gaussian θ) and bounded martingale
//     integrands
//         E z_t = ρ + ∫_0^t (v(s) − iκ) e^{−a s + iΘ(s)} ds.
// For the paper's control this is mechanics::wheels_mean.  The heading
// diffuses whatever the control, |E e^{iθ_t}| = e^{−a t}, so following the
// nominal velocity ρλ(t) e^{iθ(t)} exactly needs |v − iκ| = ρλ e^{a t}: wheel
// speeds growing like e^{a t} (≈ 10⁵ rad/s at the paper's data).  The wheel
// speeds are therefore bounded, |u_i(t)| ≤ max_speed, and the plan is the
// best bounded control in the least-squares sense.
//
// The plan.  u1, u2 are continuous and piecewise linear on `segments`
// uniform pieces of [0, T] (T = 3π/2 + √(π/2), the paper's end time; u = 0
// after T), coefficients = values at the knots; by the convex-hull property
// the bound on the knot values (Ceres parameter bounds) is the bound on
// u_i(t) for every t.  The cost is the squared RMS over [0, T] of
// |E z_t − c(t)|, c(t) = ρ e^{i(θ(t) − π/2)} the noise-free path of the
// paper's control at the same t, by composite Simpson on `cost_intervals`
// uniform intervals; its residuals √(w_j/T) (E z_{t_j} − c(t_j)) are
// differentiated by ceres::Jet (DynamicAutoDiffCostFunction) and minimised
// by Levenberg–Marquardt from the paper's control clamped to the bound.
#include <cstdint>
#include <string>
#include <vector>

#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/mechanics/systems/wheels.hpp"
#include "nhdiff/stochastic/sde.hpp"

namespace nhdiff::mechanics {

/// Open-loop wheel speeds, piecewise linear on increasing knots (knots[0] =
/// 0), possibly discontinuous at a knot: on segment k = [knots[k],
/// knots[k+1]] u_i goes linearly from u_i_left[k] to u_i_right[k]; u = 0
/// after the last knot.  At a knot the right-hand segment's value holds.
struct WheelControl {
  std::vector<double> knots;
  std::vector<double> u1_left, u1_right, u2_left, u2_right;  ///< one per segment
  /// Wheel speeds at t.
  double u1(double t) const;
  double u2(double t) const;
  /// max_t max(|u1|, |u2|).
  double max_abs() const;
  /// InputError unless the sizes agree, knots increase from 0, values finite.
  void validate() const;
};

/// The paper's control (Section 5.2) as a WheelControl: knots 0, t1, T.
WheelControl wheels_paper_control(const WheelsParams& p);
/// Continuous piecewise-linear control with the given knot values.
WheelControl wheels_continuous_control(const std::vector<double>& knots,
                                       const std::vector<double>& u1,
                                       const std::vector<double>& u2);

/// The noise-free path of the paper's control, c(t) = (ρ sin θ(t), −ρ cos θ(t)).
WheelsMean wheels_nominal(const WheelsParams& p, double t);

/// Mean heading Θ(t) = π/2 + ∫_0^t ω of the controlled robot.
double wheels_controlled_theta_mean(const WheelsParams& p, const WheelControl& u, double t);

/// E[x_t], E[y_t] of the controlled robot at `times` (any order, ≥ 0), from
/// the closed mean equation above: Θ exactly (piecewise quadratic), the
/// integral by 8-point Gauss–Legendre on panels inside the control's
/// segments of width ≤ min(0.25, 2/(a + max|ω| + 1)) (the integrand turns
/// at rate ≤ max|ω| and decays at rate a; the rule's error bound is then
/// ≈ 1e-18 per unit time, far below rounding).  InputError for bad parameters,
/// control or times.
std::vector<WheelsMean> wheels_controlled_mean(const WheelsParams& p, const WheelControl& u,
                                               const std::vector<double>& times);

/// The Stratonovich SDE of the controlled robot (state psi1 psi2 x y theta,
/// the model of wheels_system with the wheel speeds of `u`; the knots are
/// breakpoints).  Started at (0, 0, ρ, 0, π/2) like wheels_simulation.
stochastic::System wheels_controlled_system(const WheelsParams& p, const WheelControl& u);

struct WheelsPlanOptions {
  /// Bound on both wheel speeds |u_i(t)| (rad per unit time).  Default 20:
  /// about twice the paper control's peak (ρ+c)·2t1/R ≈ 9.19 at its data.
  double max_speed = 20.0;
  int segments = 30;         ///< pieces of the piecewise-linear controls on [0, T]
  int cost_intervals = 240;  ///< Simpson intervals of [0, T] (a multiple of 2·segments)
  int max_iterations = 200;  ///< Levenberg–Marquardt iterations
};

struct WheelsPlan {
  WheelsParams params;
  WheelsPlanOptions options;
  WheelControl control;                  ///< the planned wheel speeds
  std::vector<double> knots;             ///< = control.knots
  std::vector<double> u1, u2;            ///< planned wheel speeds at the knots
  std::vector<double> lambda, steering;  ///< λ = v/ρ and σ = ω − λ at the knots
  std::vector<double> times;             ///< the Simpson nodes of [0, T]
  std::vector<double> weights;           ///< their weights / T (sum 1)
  std::vector<WheelsMean> nominal, mean_before, mean_after;  ///< at `times`
  double rms_before = 0.0;                                   ///< the paper's control
  double rms_initial = 0.0;    ///< the paper's control clamped to the bound, on the knots
  double rms_after = 0.0;      ///< the planned control
  double max_abs_speed = 0.0;  ///< max_t max |u_i(t)| of the planned control
  int iterations = 0;
  std::string termination;  ///< Ceres' termination type and message
  /// The planned mean at other times (for plots): wheels_controlled_mean.
  std::vector<WheelsMean> planned_mean(const std::vector<double>& t) const;
};

/// RMS over [0, T] of |mean − nominal| with the plan's Simpson weights
/// (mean given at plan.times).
double wheels_plan_rms(const WheelsPlan& plan, const std::vector<WheelsMean>& mean);

/// Solve the planning problem (InputError naming a bad parameter/option).
WheelsPlan wheels_plan(const WheelsParams& p, const WheelsPlanOptions& o = {});

/// Lower bound on the peak wheel speed of any control whose mean follows
/// c(t) exactly on [0, T]: max_t √(ρ²λ(t)² e^{2at} − κ²)/R (from |v − iκ| =
/// ρλ e^{at} and |v| ≤ R max|u_i|).
double wheels_exact_tracking_speed(const WheelsParams& p);

/// Independent Monte Carlo of a control: the controlled System run by
/// stochastic::run_ensemble (Euler–Heun, Stratonovich) at the plan's times,
/// in `batches` independent batches of paths/batches paths (seeds derived
/// from `seed`), so that the RMS of the estimated mean path has a jackknife
/// standard error (the times are strongly correlated).
struct WheelsMonteCarlo {
  std::int64_t paths = 0;
  int steps = 0;
  std::uint64_t seed = 0;
  int batches = 0;
  std::vector<WheelsMean> mean, stderr_;  ///< at the plan's times
  double rms = 0.0;                       ///< RMS of |MC mean − c(t)|
  double stderr = 0.0;                    ///< its jackknife standard error
  /// Σ_j w_j (se_x² + se_y²): the expected excess of rms² caused by the
  /// sampling noise of the mean (rms is biased up by ≈ noise_bias/(2 rms)).
  double noise_bias = 0.0;
  /// √(rms² − noise_bias): the RMS with the sampling-noise excess removed.
  double rms_debiased = 0.0;
  /// max_j over x, y of |MC mean − closed-form mean of `u`| / se.
  double max_z = 0.0;
};
WheelsMonteCarlo wheels_plan_monte_carlo(const WheelsPlan& plan, const WheelControl& u,
                                         std::int64_t paths, int steps, std::uint64_t seed,
                                         int threads = 1, int batches = 10);

/// The `plan` hook of the wheels entry: params rho D1 D2 R c max_speed
/// (InputError naming a bad one), the plan at max_speed and, for the cost of
/// the bound, at 2·max_speed, and the Monte Carlo of the planned control.
PlanResult wheels_plan_result(const ParamMap& params, const PlanOptions& opt);

}  // namespace nhdiff::mechanics
