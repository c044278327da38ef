#pragma once
// Reconstruction of an equivariant diffusion (paper, Section 3.3: `e:re`,
// `e:g^w`, `prop:mean-re`) on a trivial principal bundle with a non-flat
// connection, G = SO(3) as a matrix group:
//
//   Q = R² × SO(3),  M = Q/G = R²,  G acts on the left: h·(x, R) = (x, hR);
//   connection A_{(x,R)}(ẋ, Ṙ) = Ṙ R⁻¹ + Ad_R (α(x) ẋ)^   (α(x): R² → so(3)),
//     equivariant: A_{h·q}(h·u) = Ad_h A_q(u); its horizontal lift of Y is
//     (Y, −R (α(x)Y)^);
//   basic fields X_a = hl(Y_a) (a = 0 drift, 1..m noise) and G-invariant
//   vertical fields v_α(x, R) = R ξ_α(x)^  (α = 0 drift, 1..k noise).
//
// Then Γ = (x, R) solves δx = Y_0 dt + Σ Y_a δW^a,
//   δR = R [ (−α Y_0 + ξ_0)^ dt + Σ (−α Y_a)^ δW^a + Σ ξ_α^ δB^α ],
// the horizontal process x^h = (x, K) drops the ξ terms, and `e:g^w` (with its
// differentials δt, δB^α, which the printed display omits) reduces, by
// invariance and equivariance, to δg = g (b dt + Σ a_α δB^α) with
//   a_α(t) = A_{x^h_t} v_α(x^h_t) = K ξ_α(x)^ Kᵀ,  b(t) = K ξ_0(x)^ Kᵀ.
// `e:re`: Γ_t = g_t · x^h_t = (x_t, g_t K_t) path by path.
// `prop:mean-re` (derived: the Itô form is dg = g(b + ½Σa_α²)dt + g a_α dB^α,
// linear in g, so E[g | x^h] solves) c' = c (b + ½ Σ a_α²), c(0) = I, an
// ODE in GL(3) — c leaves SO(3).
//
// Schemes: Heun (Stratonovich) on x with the Lie-algebra increments averaged
// over the start and the predicted end, R ← R exp(·): strong order ½ (the
// noise is not commutative), weak order 1, R stays in SO(3) to rounding.
#include <Eigen/Dense>
#include <array>
#include <vector>

#include "nhdiff/geometry/types.hpp"
#include "nhdiff/stochastic/sde.hpp"

namespace nhdiff::stochastic {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// The model's data (smooth, non-constant, chosen so that every term is
/// present): base fields Y_a, connection α, vertical generators ξ_α.
struct ReconstructionModel {
  static constexpr int m = 2;                      ///< base noises W
  static constexpr int k = 2;                      ///< vertical noises B
  Vec2 Y(int a, const Vec2& x) const;              ///< a = 0 drift, 1..m noise
  Vec3 alpha(const Vec2& x, const Vec2& v) const;  ///< α(x) v ∈ so(3) ≅ R³
  Vec3 xi(int al, const Vec2& x) const;            ///< α = 0 drift, 1..k noise
};

Mat3 so3_hat(const Vec3& w);
Mat3 so3_exp(const Vec3& w);

struct ReconIncrements {
  double h;
  std::array<double, ReconstructionModel::m> dW;
  std::array<double, ReconstructionModel::k> dB;
};

/// One step of the full process Γ = (x, R).
void recon_full_step(const ReconstructionModel& mod, Vec2& x, Mat3& R, const ReconIncrements& d);
/// One step of the horizontal process x^h = (x, K) (same x-update as the
/// full step, so x agrees exactly).
void recon_horizontal_step(const ReconstructionModel& mod, Vec2& x, Mat3& K,
                           const ReconIncrements& d);
/// a_α (α = 1..k) and b (index 0) at the horizontal point (x, K), as so(3)
/// matrices K ξ_α(x)^ Kᵀ.
std::array<Mat3, ReconstructionModel::k + 1> recon_coefficients(const ReconstructionModel& mod,
                                                                const Vec2& x, const Mat3& K);
/// One step of δg = g (b dt + Σ a_α δB^α) with the coefficients averaged over
/// the step's two grid points: g ← g exp(½(b₀+b₁)h + Σ ½(a_α0+a_α1)ΔB^α).
void recon_vertical_step(Mat3& g, const std::array<Mat3, ReconstructionModel::k + 1>& c0,
                         const std::array<Mat3, ReconstructionModel::k + 1>& c1, double h,
                         const std::array<double, ReconstructionModel::k>& dB);
/// One step of the mean ODE c' = c (b + s·½Σ a_α²) on the same grid
/// (coefficients averaged over the step, matrix exponential):
/// s = +1 is prop:mean-re; s = 0 (Itô reading) and s = −1 are negative controls.
void recon_mean_ode_step(Eigen::Matrix3d& c, const std::array<Mat3, ReconstructionModel::k + 1>& c0,
                         const std::array<Mat3, ReconstructionModel::k + 1>& c1, double h,
                         double s = 1.0);

/// The horizontal process x^h = (x, K) as an engine Lie System: the state
/// is vec of the 6×6 matrix diag([[I₂, x], [0, 1]], K) (translations × SO(3)),
/// ξ_a = diag(translation by Y_a(x), −(α(x)Y_a(x))^) (a = 0 drift, 1..m
/// noise), exp blockwise (exact on translations, Rodrigues on SO(3)); the
/// scheme rkmk on it is recon_horizontal_step (Heun on x, the averaged
/// algebra increment on K).
System recon_horizontal_system(const ReconstructionModel& mod);
VecX recon_horizontal_state(const Vec2& x, const Mat3& K);
void recon_horizontal_point(const VecX& state, Vec2& x, Mat3& K);

/// The vertical equation δg = g (b(t) dt + Σ a_α(t) δB^α) along a frozen
/// horizontal path as an engine Lie System on vec g: the coefficients are
/// coef[s] at t0 + s·h and linear in t between (constant beyond the ends),
/// so the scheme rkmk on this System's grid, or on any refinement of it, is
/// recon_vertical_step with the coefficients averaged over the step (an
/// exact match on the grid h, and the linear interpolation on h/2).
System recon_vertical_system(std::vector<std::array<Mat3, ReconstructionModel::k + 1>> coef,
                             double t0, double h);

}  // namespace nhdiff::stochastic
