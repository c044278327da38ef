// snakeboard_study.hpp: long-time mean of the stochastic snakeboard.
#include "nhdiff/mechanics/snakeboard_study.hpp"

#include <cmath>

#include "nhdiff/mechanics/snakeboard_sde.hpp"
#include "nhdiff/stochastic/brownian.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/schemes.hpp"

namespace nhdiff::mechanics {
namespace {

// Γ (x, y, θ) and Z = E[g|X]·(x^h, y^h, 1) from the joint state.
void observe(double, const VecX& x, VecX& y) {
  y.resize(5);
  const double xh = x(7), yh = x(8);
  y << x(2), x(3), x(4), x(10) * xh + x(11) * yh + x(12), x(13) * xh + x(14) * yh + x(15);
}

// One path on the uniform grid with the ensemble's random numbers (path
// index j of seed), recorded at every step until it leaves the domain.
std::vector<SnakeboardPathPoint> record_path(const stochastic::System& sys,
                                             const stochastic::Scheme& scheme, const VecX& x0,
                                             double t_end, int steps, std::uint64_t seed,
                                             std::uint64_t j) {
  const stochastic::Philox rng(seed);
  stochastic::Workspace ws;
  stochastic::Increment inc;
  VecX x = x0;
  const double h = t_end / steps;
  std::vector<SnakeboardPathPoint> out{{0.0, x(2), x(3), x(4)}};
  for (int s = 0; s < steps; ++s) {
    const double t = s * h;
    stochastic::draw_increment(rng, scheme.random_kind(), j, static_cast<std::uint64_t>(s), h,
                               sys.noise_dim, inc);
    scheme.step(sys, {}, t, h, inc, x, ws);
    if (!x.allFinite() || (sys.in_domain && !sys.in_domain(t + h, x))) break;
    out.push_back({t + h, x(2), x(3), x(4)});
  }
  return out;
}

}  // namespace

SnakeboardMeanStudy snakeboard_mean_study(const SnakeboardParams& p, const VecX& q0, double t_end,
                                          int n_times, std::int64_t paths, int steps,
                                          std::uint64_t seed, int n_samples, int threads) {
  if (!(t_end > 0.0) || !std::isfinite(t_end))
    throw InputError("snakeboard study: t_end must be positive");
  if (n_times < 1) throw InputError("snakeboard study: n_times must be >= 1");
  if (paths < 2) throw InputError("snakeboard study: paths must be >= 2");
  if (steps < 2 || steps % 2) throw InputError("snakeboard study: steps must be even and >= 2");
  if (q0.size() != 5)
    throw InputError("snakeboard study: q0 must have 5 coordinates (phi psi x y theta)");
  SnakeboardMeanStudy st;
  st.params = p;
  st.q0 = q0;
  st.paths = paths;
  st.steps = steps;
  st.seed = seed;
  st.scheme = "euler-heun";
  const stochastic::System sys = snakeboard_joint_system(p);
  const auto scheme = stochastic::make_scheme(st.scheme);
  const VecX x0 = snakeboard_joint_start(q0);
  stochastic::EnsembleOptions o;
  o.paths = paths;
  o.t_end = t_end;
  for (int i = 1; i <= n_times; ++i) o.times.push_back(t_end * i / n_times);
  o.observe = observe;
  o.observe_dim = 5;
  o.threads = threads;
  o.steps = steps;
  o.seed = seed;
  const auto fine = stochastic::run_ensemble(sys, *scheme, x0, o);
  o.steps = steps / 2;
  o.seed = seed ^ 0x5851f42d4c957f2dULL;
  const auto coarse = stochastic::run_ensemble(sys, *scheme, x0, o);
  auto budget = [&](std::size_t i, int c) {
    return std::abs(coarse.mean(i, c) - fine.mean(i, c)) +
           2.0 * std::hypot(fine.stderr_(i, c), coarse.stderr_(i, c));
  };
  for (std::size_t i = 0; i < o.times.size(); ++i) {
    SnakeboardMeanRow r;
    r.t = o.times[i];
    r.x = fine.mean(i, 0), r.x_se = fine.stderr_(i, 0), r.x_bias = budget(i, 0);
    r.y = fine.mean(i, 1), r.y_se = fine.stderr_(i, 1), r.y_bias = budget(i, 1);
    r.theta = fine.mean(i, 2), r.theta_se = fine.stderr_(i, 2), r.theta_bias = budget(i, 2);
    r.zx = fine.mean(i, 3), r.zx_se = fine.stderr_(i, 3), r.zx_bias = budget(i, 3);
    r.zy = fine.mean(i, 4), r.zy_se = fine.stderr_(i, 4), r.zy_bias = budget(i, 4);
    r.p_stopped = fine.p_stopped(i), r.p_stopped_se = fine.p_stopped_stderr(i);
    st.rows.push_back(r);
  }
  SnakeboardParams p0 = p;
  p0.sigma = 0.0;
  const stochastic::System det = snakeboard_joint_system(p0);
  st.deterministic = record_path(det, *scheme, x0, t_end, steps, seed, 0);
  {
    const stochastic::System nv = snakeboard_printed_naive_system(p);
    const auto em = stochastic::make_scheme("euler-maruyama");
    VecX n0 = VecX::Zero(8);
    n0.head(5) = q0;
    stochastic::EnsembleOptions on = o;
    on.steps = steps;
    on.seed = seed;
    on.observe_dim = 2;
    on.observe = [](double, const VecX& x, VecX& y) {
      y.resize(2);
      const double g = x(7);
      y << std::cos(g) * x(2) - std::sin(g) * x(3) + x(5),
          std::sin(g) * x(2) + std::cos(g) * x(3) + x(6);
    };
    const auto r = stochastic::run_ensemble(nv, *em, n0, on);
    for (std::size_t i = 0; i < on.times.size(); ++i)
      st.naive.push_back({on.times[i], r.mean(i, 0), r.stderr_(i, 0), r.mean(i, 1), r.stderr_(i, 1),
                          r.p_stopped(i), r.p_stopped_stderr(i)});
  }
  for (int j = 0; j < n_samples; ++j)
    st.samples.push_back(
        record_path(sys, *scheme, x0, t_end, steps, seed, static_cast<std::uint64_t>(j)));
  return st;
}

}  // namespace nhdiff::mechanics
