#pragma once
// Stochastic built-in systems run by `nhdiff simulate`:
//
//  * wheels — the noisy two-wheeled robot steered around a circle (paper,
//    Section 5.2, after e:BM-wheels): on Q = T² × SE(2), q = (psi1, psi2, x,
//    y, theta), the Stratonovich equation
//        δq = −λ(t) ((ρ+c)/R ξ1 + (ρ−c)/R ξ2) δt + √D1 ξ1 δW¹ + √D2 ξ2 δW²
//    with ξ1, ξ2 the constraint fields of e:xi_i (taken from the robot,
//    systems/robot.hpp; they depend only on R and c), q0 = (0, 0, ρ, 0, π/2),
//    and the control λ(t) = 2t on [0, t1), 2(t − T)/(t1 − T) on [t1, T],
//    t1 = √(π/2), T = 3π/2 + t1 (λ jumps from 2t1 to 2 at t1; we set λ = 0
//    after T so that a longer run just lets the robot diffuse).  The θ-row of
//    the drift is λ(t) and of the noise (−√D1, √D2) R/(2c): θ is additive,
//    exactly Gaussian with mean θ(t) = π/2 + ∫λ and variance
//    (D1 + D2) R² t /(4c²).  [ξ1, ξ2] ≠ 0: general noise.
//
//  * sphere — Brownian motion on the unit S² through the orthonormal frame
//    bundle (e:SL): δ(u, e) = Σ_i L_i(u, e) δW^i, L_i = (e_i, −Γ̃(e_i) e) in a
//    stereographic chart (Christoffel symbols by AD, geometry::christoffel),
//    state (u1, u2, e11, e21, e12, e22, pole), after every step the frame is
//    μ-polar re-orthonormalised and the chart switched when |u| > 1.5
//    (frame_bm.hpp).  Output coordinates x y z of the embedding.
#include <functional>
#include <string>
#include <vector>

#include "nhdiff/mechanics/simulation.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/stochastic/sde.hpp"

namespace nhdiff::mechanics {

struct WheelsParams {
  double rho = 1.0;
  double D1 = 1.2;
  double D2 = 0.8;
  double R = 0.3;
  double c = 0.1;
};

/// t1 = √(π/2) and T = 3π/2 + t1 of Section 5.2.
double wheels_t1();
double wheels_T();
/// The control λ(t) (left-continuous at nothing: λ(t1) = 2, the right value).
double wheels_lambda(double t);
/// θ(t) = π/2 + ∫_0^t λ (the noise-free orientation, and E θ_t).
double wheels_theta_mean(double t);
/// Var θ_t = (D1 + D2) R² t /(4 c²).
double wheels_theta_variance(const WheelsParams& p, double t);
/// κ = (D2 − D1) R²/(8c): the Stratonovich→Itô correction of the x-row is
/// κ sin θ and of the y-row −κ cos θ (claim e:A^u).
double wheels_kappa(const WheelsParams& p);

/// The mean position (E[x_t], E[y_t]) of the noisy wheels started at
/// q0 = (0, 0, ρ, 0, π/2) (claim e:A^u; derivation in
/// verify/symbolic/wheels_mean.py).  The Itô drift of (x, y) is
/// (ρλ cos θ + κ sin θ, ρλ sin θ − κ cos θ), θ_t is Gaussian with mean θ(t)
/// (wheels_theta_mean) and variance 2a t, a = (D1 + D2) R²/(8c²), so
///   E[x_t] + i E[y_t] = ρ + ∫_0^t (ρ λ(s) − iκ) e^{−a s + i θ(s)} ds.
/// Evaluated by 20-point Gauss–Legendre on panels inside the pieces of λ
/// (λ jumps at t1 and vanishes after T); relative accuracy ≈ 1e-15.
/// InputError for t < 0 or non-finite t, or parameters that are not
/// positive (ρ ≥ 0).
struct WheelsMean {
  double x = 0.0;
  double y = 0.0;
};
WheelsMean wheels_mean(const WheelsParams& p, double t);

stochastic::System wheels_system(const WheelsParams& p);
/// `start` overrides entries of the default start q0 by coordinate name
/// (psi1 psi2 x y theta); for the sphere it names x y z, aliases of the
/// parameters x0 y0 z0 (a name given in both wins in `start`).
SimulationSpec wheels_simulation(const ParamMap& params, const ParamMap& start = {});
SimulationSpec sphere_simulation(const ParamMap& params, const ParamMap& start = {});
/// By registry name, through the entry's `simulate` hook; InputError for a
/// system without one (naming the reason the entry gives).
SimulationSpec simulation_for(const std::string& system, const ParamMap& params,
                              const ParamMap& start = {});

/// Registry entries of wheels and sphere.
void add_wheels_systems(SystemRegistry& reg);

}  // namespace nhdiff::mechanics
