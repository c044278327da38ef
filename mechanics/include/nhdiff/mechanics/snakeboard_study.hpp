#pragma once
// The stochastic snakeboard's mean motion over long times (past the paper,
// whose own scheme "blew up" after t ≈ 1): E[x_t], E[y_t] both from the
// direct simulation of Γ^u and from the mean reconstruction
// Z_t = E[g_t|X]·X^h_t (homogeneous coordinates), E[θ_t] (unwrapped) from
// the direct simulation, the stopping probability P(τ ≤ t) at the singular
// set |cos φ| < delta, and a bias budget from step halving — all from one
// ensemble of the joint state of snakeboard_sde.hpp (common random numbers).
#include <cstdint>
#include <string>
#include <vector>

#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mechanics/systems/snakeboard.hpp"

namespace nhdiff::mechanics {

struct SnakeboardMeanRow {
  double t = 0.0;
  // direct simulation of Γ^u: mean, standard error, bias budget
  double x = 0, x_se = 0, x_bias = 0, y = 0, y_se = 0, y_bias = 0, theta = 0, theta_se = 0,
         theta_bias = 0;
  // reconstruction Z = E[g|X]·X^h
  double zx = 0, zx_se = 0, zx_bias = 0, zy = 0, zy_se = 0, zy_bias = 0;
  // P(τ ≤ t) and its standard error (fine run)
  double p_stopped = 0, p_stopped_se = 0;
};

/// The paper's naive approach (Euler–Maruyama for the printed e:XIto, Euler
/// for the printed e:E[g], Z = (a, b, γ)·X^h), not stopped anywhere.
struct SnakeboardNaiveRow {
  double t = 0, zx = 0, zx_se = 0, zy = 0, zy_se = 0;
  double p_nonfinite = 0, p_nonfinite_se = 0;  ///< paths whose state became non-finite
};

struct SnakeboardPathPoint {
  double t, x, y, theta;
};

struct SnakeboardMeanStudy {
  SnakeboardParams params;
  VecX q0;
  std::int64_t paths = 0;
  int steps = 0;  ///< fine run; the coarse run (bias budget) has steps/2
  std::uint64_t seed = 0;
  std::string scheme;
  std::vector<SnakeboardMeanRow> rows;
  /// The noise-free snakeboard (σ = 0) under the same gait, on the fine grid.
  std::vector<SnakeboardPathPoint> deterministic;
  /// A few sample paths of Γ^u (paths 0, 1, ... of the fine run's stream),
  /// each until it stops or t_end.
  std::vector<std::vector<SnakeboardPathPoint>> samples;
  /// The naive approach on the fine grid, same paths count.
  std::vector<SnakeboardNaiveRow> naive;
};

/// Ensembles of `paths` paths with `steps` (fine) and `steps/2` (coarse,
/// independent stream) Euler–Heun steps on [0, t_end], output at n_times
/// equally spaced times.  InputError for non-positive counts or t_end.
SnakeboardMeanStudy snakeboard_mean_study(const SnakeboardParams& p, const VecX& q0, double t_end,
                                          int n_times, std::int64_t paths, int steps,
                                          std::uint64_t seed, int n_samples, int threads = 0);

}  // namespace nhdiff::mechanics
