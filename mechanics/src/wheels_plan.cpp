// Planning under noise for the wheels (wheels_plan.hpp): the closed mean
// equations of the controlled robot, the Ceres least-squares plan, and the
// independent Monte Carlo of a control through the ensemble engine.
// The derivation of the mean equations is in the header.
#include "nhdiff/mechanics/wheels_plan.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/stochastic/ensemble.hpp"

namespace nhdiff::mechanics {
namespace {

void require_positive(double v, const char* k) {
  if (!(v > 0) || !std::isfinite(v)) {
    std::ostringstream os;
    os << "--param " << k << " = " << v << " must be positive and finite";
    throw InputError(os.str());
  }
}

void validate_params(const WheelsParams& p) {
  if (!(p.rho >= 0) || !std::isfinite(p.rho))
    throw InputError("--param rho must be finite and >= 0");
  require_positive(p.D1, "D1");
  require_positive(p.D2, "D2");
  require_positive(p.R, "R");
  require_positive(p.c, "c");
}

double damping(const WheelsParams& p) { return (p.D1 + p.D2) * p.R * p.R / (8 * p.c * p.c); }

/// Index k of the segment [knots[k], knots[k+1]) holding t (clamped to the
/// first segment for t < 0); −1 after the last knot.
int segment_of(const std::vector<double>& knots, double t) {
  if (!(t < knots.back())) return -1;
  auto it = std::upper_bound(knots.begin(), knots.end(), t);
  const int k = static_cast<int>(it - knots.begin()) - 1;
  return k < 0 ? 0 : k;
}

template <class S>
S linear_on(const std::vector<double>& knots, const std::vector<double>& left,
            const std::vector<double>& right, const S& t) {
  const int k = segment_of(knots, ad::value(t));
  if (k < 0) return S(0.0);
  const double lo = knots[k], hi = knots[k + 1];
  return S(left[k]) + (right[k] - left[k]) * (t - lo) / (hi - lo);
}

// The controlled robot: drift −(u1(t) ξ1 + u2(t) ξ2), noise √D_k ξ_k.
struct ControlledDrift {
  std::shared_ptr<const WheelControl> u;
  RobotParams rp;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& q) const {
    const S u1 = linear_on(u->knots, u->u1_left, u->u1_right, t);
    const S u2 = linear_on(u->knots, u->u2_left, u->u2_right, t);
    return -(u1 * robot_xi1(rp, q) + u2 * robot_xi2(rp, q));
  }
};
struct ControlledNoise {
  double sD1 = 0.0, sD2 = 0.0;
  RobotParams rp;
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& q) const {
    Mat<S> B(5, 2);
    B.col(0) = sD1 * robot_xi1(rp, q);
    B.col(1) = sD2 * robot_xi2(rp, q);
    return B;
  }
};

/// E z at the increasing `times` (≥ 0) for a piecewise-linear control given
/// by its knots and per-segment end values (scalar S: double or ceres::Jet).
/// Panels of width ≤ hmax inside the segments, split at the output times;
/// 8-point Gauss–Legendre on each.  Θ is exact: on segment k, ω is linear,
/// Θ(s) = Θ_k + ω_L (s − t_k) + ½ ω' (s − t_k)².
template <class S>
void mean_path(const WheelsParams& p, const std::vector<double>& knots, const std::vector<S>& u1L,
               const std::vector<S>& u1R, const std::vector<S>& u2L, const std::vector<S>& u2R,
               const std::vector<double>& times, double hmax, std::vector<S>& X,
               std::vector<S>& Y) {
  using std::cos;
  using std::sin;
  using GL = boost::math::quadrature::gauss<double, 8>;
  const auto& xs = GL::abscissa();
  const auto& ws = GL::weights();
  const double a = damping(p), kappa = wheels_kappa(p);
  X.assign(times.size(), S(0.0));
  Y.assign(times.size(), S(0.0));
  S zx(p.rho), zy(0.0), Th(M_PI / 2);
  std::size_t next = 0;
  const int nseg = static_cast<int>(knots.size()) - 1;
  for (int k = 0; k <= nseg && next < times.size(); ++k) {
    const bool tail = k == nseg;  // [last knot, ∞): no control
    const double lo = knots[k];
    const double hi = tail ? std::numeric_limits<double>::infinity() : knots[k + 1];
    const double dt = tail ? 1.0 : hi - lo;
    const S vL = tail ? S(0.0) : S(0.5 * p.R) * (u1L[k] + u2L[k]);
    const S vR = tail ? S(0.0) : S(0.5 * p.R) * (u1R[k] + u2R[k]);
    const S wL = tail ? S(0.0) : S(0.5 * p.R / p.c) * (u1L[k] - u2L[k]);
    const S wR = tail ? S(0.0) : S(0.5 * p.R / p.c) * (u1R[k] - u2R[k]);
    const S dv = (vR - vL) / dt, dw = (wR - wL) / dt;
    auto integrate = [&](double l, double r) {
      if (!(r > l)) return;
      const int n = std::max(1, static_cast<int>(std::ceil((r - l) / hmax)));
      const double h = (r - l) / n;
      for (int i = 0; i < n; ++i) {
        const double mid = l + (i + 0.5) * h, half = 0.5 * h;
        for (std::size_t g = 0; g < xs.size(); ++g) {
          for (int sgn = -1; sgn <= 1; sgn += 2) {
            if (xs[g] == 0.0 && sgn > 0) continue;
            const double s = mid + sgn * half * xs[g], ds = s - lo;
            const double e = std::exp(-a * s) * ws[g] * half;
            const S th = Th + wL * ds + 0.5 * dw * ds * ds;
            const S v = vL + dv * ds;
            const S c = cos(th), sn = sin(th);
            zx += e * (v * c + kappa * sn);
            zy += e * (v * sn - kappa * c);
          }
        }
      }
    };
    double cur = lo;
    while (next < times.size() && (tail || times[next] <= hi)) {
      integrate(cur, times[next]);
      cur = std::max(cur, times[next]);
      X[next] = zx;
      Y[next] = zy;
      ++next;
    }
    if (!tail) {
      integrate(cur, hi);
      Th = Th + wL * dt + 0.5 * dw * dt * dt;
    }
  }
}

double omega_max(const WheelsParams& p, const WheelControl& u) {
  double w = 0.0;
  for (std::size_t k = 0; k < u.u1_left.size(); ++k)
    w = std::max(
        {w, std::abs(u.u1_left[k] - u.u2_left[k]), std::abs(u.u1_right[k] - u.u2_right[k])});
  return 0.5 * p.R / p.c * w;
}

// The integrand e^{−a s + iΘ(s)} (v − iκ) has 16th derivative ≤ (a + |ω| +
// |ω'/ω|...)^16 |f| ≈ (a + ω_max + 1)^16 |f| on a panel, so with h(a + ω_max
// + 1) ≤ 2 the 8-point Gauss–Legendre error h^17 (8!)^4/(17 (16!)^3) f^(16)
// is ≤ 2^16 · 1.7e-23 · h |f| ≈ 1e-18 h |f|: far below rounding.
double panel_width(const WheelsParams& p, double wmax) {
  return std::min(0.25, 2.0 / (damping(p) + wmax + 1.0));
}

// Simpson nodes of [0, T] with weights / T.
void simpson(double T, int n, std::vector<double>& t, std::vector<double>& w) {
  t.resize(n + 1);
  w.resize(n + 1);
  const double h = T / n;
  for (int j = 0; j <= n; ++j) {
    t[j] = j == n ? T : j * h;
    w[j] = (j == 0 || j == n ? 1.0 : (j % 2 ? 4.0 : 2.0)) * h / (3.0 * T);
  }
}

// Residuals √(w_j) (E z_{t_j} − c(t_j)) of the planning problem; parameter
// blocks: u1 and u2 at the knots.
struct PlanResidual {
  WheelsParams p;
  std::vector<double> knots, times, sqrt_w;
  std::vector<WheelsMean> nominal;
  double hmax = 0.1;
  template <class T>
  bool operator()(T const* const* u, T* res) const {
    const std::size_t K = knots.size() - 1;
    std::vector<T> u1L(K), u1R(K), u2L(K), u2R(K);
    for (std::size_t k = 0; k < K; ++k) {
      u1L[k] = u[0][k], u1R[k] = u[0][k + 1];
      u2L[k] = u[1][k], u2R[k] = u[1][k + 1];
    }
    std::vector<T> X, Y;
    mean_path(p, knots, u1L, u1R, u2L, u2R, times, hmax, X, Y);
    for (std::size_t j = 0; j < times.size(); ++j) {
      res[2 * j] = sqrt_w[j] * (X[j] - nominal[j].x);
      res[2 * j + 1] = sqrt_w[j] * (Y[j] - nominal[j].y);
    }
    return true;
  }
};

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

// ---------------------------------------------------------------- controls

double WheelControl::u1(double t) const { return linear_on(knots, u1_left, u1_right, t); }
double WheelControl::u2(double t) const { return linear_on(knots, u2_left, u2_right, t); }

double WheelControl::max_abs() const {
  double m = 0.0;
  for (const auto* v : {&u1_left, &u1_right, &u2_left, &u2_right})
    for (double x : *v) m = std::max(m, std::abs(x));
  return m;
}

void WheelControl::validate() const {
  if (knots.size() < 2 || knots.front() != 0.0)
    throw InputError("wheel control: need at least two knots, the first at t = 0");
  const std::size_t K = knots.size() - 1;
  if (u1_left.size() != K || u1_right.size() != K || u2_left.size() != K || u2_right.size() != K)
    throw InputError("wheel control: one left and one right value per segment and wheel");
  for (std::size_t k = 0; k < K; ++k)
    if (!(knots[k + 1] > knots[k]) || !std::isfinite(knots[k + 1]))
      throw InputError("wheel control: knots must increase and be finite");
  for (const auto* v : {&u1_left, &u1_right, &u2_left, &u2_right})
    for (double x : *v)
      if (!std::isfinite(x)) throw InputError("wheel control: wheel speeds must be finite");
}

WheelControl wheels_paper_control(const WheelsParams& p) {
  validate_params(p);
  const double t1 = wheels_t1(), T = wheels_T();
  const double f1 = (p.rho + p.c) / p.R, f2 = (p.rho - p.c) / p.R;
  // λ: 0 → 2t1 on [0, t1), 2 → 0 on [t1, T].
  WheelControl u;
  u.knots = {0.0, t1, T};
  u.u1_left = {0.0, 2.0 * f1};
  u.u1_right = {2.0 * t1 * f1, 0.0};
  u.u2_left = {0.0, 2.0 * f2};
  u.u2_right = {2.0 * t1 * f2, 0.0};
  return u;
}

WheelControl wheels_continuous_control(const std::vector<double>& knots,
                                       const std::vector<double>& u1,
                                       const std::vector<double>& u2) {
  if (u1.size() != knots.size() || u2.size() != knots.size())
    throw InputError("wheel control: one value per knot and wheel");
  WheelControl u;
  u.knots = knots;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    u.u1_left.push_back(u1[k]);
    u.u1_right.push_back(u1[k + 1]);
    u.u2_left.push_back(u2[k]);
    u.u2_right.push_back(u2[k + 1]);
  }
  u.validate();
  return u;
}

WheelsMean wheels_nominal(const WheelsParams& p, double t) {
  const double th = wheels_theta_mean(t);
  return {p.rho * std::sin(th), -p.rho * std::cos(th)};
}

double wheels_controlled_theta_mean(const WheelsParams& p, const WheelControl& u, double t) {
  validate_params(p);
  u.validate();
  double th = M_PI / 2;
  for (std::size_t k = 0; k + 1 < u.knots.size(); ++k) {
    const double lo = u.knots[k], hi = std::min(t, u.knots[k + 1]);
    if (!(hi > lo)) break;
    const double wl = 0.5 * p.R / p.c * (u.u1_left[k] - u.u2_left[k]);
    const double wr = 0.5 * p.R / p.c * (u.u1_right[k] - u.u2_right[k]);
    const double d = hi - lo, dw = (wr - wl) / (u.knots[k + 1] - lo);
    th += wl * d + 0.5 * dw * d * d;
  }
  return th;
}

std::vector<WheelsMean> wheels_controlled_mean(const WheelsParams& p, const WheelControl& u,
                                               const std::vector<double>& times) {
  validate_params(p);
  u.validate();
  std::vector<std::size_t> order(times.size());
  std::iota(order.begin(), order.end(), 0);
  for (double t : times)
    if (!std::isfinite(t) || t < 0) {
      std::ostringstream os;
      os << "wheels_controlled_mean: time t = " << t << " must be finite and >= 0";
      throw InputError(os.str());
    }
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return times[i] < times[j]; });
  std::vector<double> sorted(times.size());
  for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = times[order[i]];
  std::vector<double> X, Y;
  mean_path(p, u.knots, u.u1_left, u.u1_right, u.u2_left, u.u2_right, sorted,
            panel_width(p, omega_max(p, u)), X, Y);
  std::vector<WheelsMean> out(times.size());
  for (std::size_t i = 0; i < order.size(); ++i) out[order[i]] = {X[i], Y[i]};
  return out;
}

stochastic::System wheels_controlled_system(const WheelsParams& p, const WheelControl& u) {
  using namespace stochastic;
  validate_params(p);
  u.validate();
  RobotParams rp;
  rp.R = p.R;
  rp.c = p.c;
  auto shared = std::make_shared<const WheelControl>(u);
  auto sde =
      make_sde(5, 2, NoiseClass::general, Calculus::stratonovich, ControlledDrift{shared, rp},
               ControlledNoise{std::sqrt(p.D1), std::sqrt(p.D2), rp});
  sde.breakpoints.assign(u.knots.begin() + 1, u.knots.end());
  return erase<false>(sde, "wheels-controlled");
}

// ---------------------------------------------------------------- the plan

std::vector<WheelsMean> WheelsPlan::planned_mean(const std::vector<double>& t) const {
  return wheels_controlled_mean(params, control, t);
}

double wheels_plan_rms(const WheelsPlan& plan, const std::vector<WheelsMean>& mean) {
  if (mean.size() != plan.times.size()) throw InputError("wheels_plan_rms: one mean per plan time");
  double s = 0.0;
  for (std::size_t j = 0; j < mean.size(); ++j) {
    const double dx = mean[j].x - plan.nominal[j].x, dy = mean[j].y - plan.nominal[j].y;
    s += plan.weights[j] * (dx * dx + dy * dy);
  }
  return std::sqrt(s);
}

double wheels_exact_tracking_speed(const WheelsParams& p) {
  validate_params(p);
  const double a = damping(p), kappa = wheels_kappa(p), T = wheels_T();
  double best = 0.0;
  // λ(t) e^{at} is maximal inside [t1, T] at t = T − 1/a (or at t1); a
  // fine scan is enough for a reported lower bound.
  for (int i = 0; i <= 20000; ++i) {
    const double t = T * i / 20000.0, l = p.rho * wheels_lambda(t) * std::exp(a * t);
    best = std::max(best, std::sqrt(std::max(0.0, l * l - kappa * kappa)) / p.R);
  }
  return best;
}

WheelsPlan wheels_plan(const WheelsParams& p, const WheelsPlanOptions& o) {
  validate_params(p);
  if (!(p.rho > 0))
    throw InputError("plan: --param rho must be positive (the nominal circle has radius rho)");
  require_positive(o.max_speed, "max_speed");
  if (o.segments < 1 || o.segments > 200) throw InputError("plan: segments must be in [1, 200]");
  if (o.cost_intervals < 2 || o.cost_intervals % 2 || o.cost_intervals % o.segments)
    throw InputError("plan: cost_intervals must be even and a multiple of segments");
  if (o.max_iterations < 0) throw InputError("plan: max_iterations must be >= 0");
  WheelsPlan plan;
  plan.params = p;
  plan.options = o;
  const double T = wheels_T();
  simpson(T, o.cost_intervals, plan.times, plan.weights);
  for (double t : plan.times) plan.nominal.push_back(wheels_nominal(p, t));
  plan.mean_before.reserve(plan.times.size());
  for (double t : plan.times) plan.mean_before.push_back(wheels_mean(p, t));
  plan.rms_before = wheels_plan_rms(plan, plan.mean_before);

  const int K = o.segments;
  plan.knots.resize(K + 1);
  for (int k = 0; k <= K; ++k) plan.knots[k] = k == K ? T : T * k / K;
  // Start: the paper's control at the knots, clamped to the bound.
  const WheelControl paper = wheels_paper_control(p);
  std::vector<double> u1(K + 1), u2(K + 1);
  for (int k = 0; k <= K; ++k) {
    const double t = std::min(plan.knots[k], std::nextafter(T, 0.0));
    u1[k] = std::clamp(paper.u1(t), -o.max_speed, o.max_speed);
    u2[k] = std::clamp(paper.u2(t), -o.max_speed, o.max_speed);
  }
  plan.rms_initial = wheels_plan_rms(
      plan, wheels_controlled_mean(p, wheels_continuous_control(plan.knots, u1, u2), plan.times));

  auto* functor = new PlanResidual;
  functor->p = p;
  functor->knots = plan.knots;
  functor->times = plan.times;
  for (double w : plan.weights) functor->sqrt_w.push_back(std::sqrt(w));
  functor->nominal = plan.nominal;
  // |ω| ≤ R·max_speed/c on every admissible control: fixed panels, so the
  // cost is the same smooth function in every iteration.
  functor->hmax = panel_width(p, p.R * o.max_speed / p.c);
  auto* cost = new ceres::DynamicAutoDiffCostFunction<PlanResidual, 16>(functor);
  cost->AddParameterBlock(K + 1);
  cost->AddParameterBlock(K + 1);
  cost->SetNumResiduals(2 * static_cast<int>(plan.times.size()));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, u1.data(), u2.data());
  for (double* b : {u1.data(), u2.data()})
    for (int k = 0; k <= K; ++k) {
      problem.SetParameterLowerBound(b, k, -o.max_speed);
      problem.SetParameterUpperBound(b, k, o.max_speed);
    }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.minimizer_type = ceres::TRUST_REGION;  // the minimiser that honours bounds
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  plan.iterations = static_cast<int>(summary.iterations.size()) - 1;
  plan.termination = std::string(ceres::TerminationTypeToString(summary.termination_type)) + ": " +
                     summary.message;
  if (!summary.IsSolutionUsable())
    throw std::runtime_error("plan: Ceres failed: " + summary.message);

  plan.u1 = u1;
  plan.u2 = u2;
  plan.control = wheels_continuous_control(plan.knots, u1, u2);
  plan.max_abs_speed = plan.control.max_abs();
  for (int k = 0; k <= K; ++k) {
    const double v = 0.5 * p.R * (u1[k] + u2[k]), w = 0.5 * p.R / p.c * (u1[k] - u2[k]);
    plan.lambda.push_back(v / p.rho);
    plan.steering.push_back(w - v / p.rho);
  }
  plan.mean_after = wheels_controlled_mean(p, plan.control, plan.times);
  plan.rms_after = wheels_plan_rms(plan, plan.mean_after);
  return plan;
}

// ---------------------------------------------------------- Monte Carlo

WheelsMonteCarlo wheels_plan_monte_carlo(const WheelsPlan& plan, const WheelControl& u,
                                         std::int64_t paths, int steps, std::uint64_t seed,
                                         int threads, int batches) {
  using namespace stochastic;
  if (batches < 2) throw InputError("plan: the Monte Carlo needs at least 2 batches");
  if (paths < 2 * batches)
    throw InputError("plan: --paths must be at least twice the number of batches");
  if (steps < 1) throw InputError("plan: --steps must be >= 1");
  if (threads < 0) throw InputError("plan: --threads must be >= 0");
  const WheelsParams& p = plan.params;
  const System sys = wheels_controlled_system(p, u);
  VecX x0(5);
  x0 << 0.0, 0.0, p.rho, 0.0, M_PI / 2;
  // Output times: the plan's nodes after t = 0 (at t = 0 the mean is x0).
  const std::vector<double> times(plan.times.begin() + 1, plan.times.end());
  const std::size_t n = plan.times.size();
  const std::int64_t per = paths / batches;
  WheelsMonteCarlo mc;
  mc.paths = per * batches;
  mc.steps = steps;
  mc.seed = seed;
  mc.batches = batches;
  std::vector<std::vector<WheelsMean>> bm(batches, std::vector<WheelsMean>(n, {p.rho, 0.0}));
  std::vector<double> var_x(n, 0.0), var_y(n, 0.0);
  auto scheme = make_scheme("euler-heun");
  for (int b = 0; b < batches; ++b) {
    EnsembleOptions o;
    o.paths = per;
    o.steps = steps;
    o.t_end = plan.times.back();
    o.times = times;
    o.seed = splitmix64(seed + static_cast<std::uint64_t>(b));  // independent Philox keys
    o.threads = threads;
    o.observe_dim = 2;
    o.observe = [](double, const VecX& x, VecX& y) {
      y.resize(2);
      y << x(2), x(3);
    };
    EnsembleResult r = run_ensemble(sys, *scheme, x0, o);
    for (std::size_t j = 1; j < n; ++j) {
      if (r.survivors[j - 1] != per) throw std::runtime_error("plan: Monte Carlo paths stopped");
      bm[b][j] = {r.mean(j - 1, 0), r.mean(j - 1, 1)};
      var_x[j] += r.stderr_(j - 1, 0) * r.stderr_(j - 1, 0);
      var_y[j] += r.stderr_(j - 1, 1) * r.stderr_(j - 1, 1);
    }
  }
  // Pooled mean of equal batches, its standard error sqrt(Σ se_b²)/B.
  const double B = batches;
  mc.mean.assign(n, {0.0, 0.0});
  mc.stderr_.assign(n, {0.0, 0.0});
  for (std::size_t j = 0; j < n; ++j) {
    for (int b = 0; b < batches; ++b) {
      mc.mean[j].x += bm[b][j].x / B;
      mc.mean[j].y += bm[b][j].y / B;
    }
    mc.stderr_[j] = {std::sqrt(var_x[j]) / B, std::sqrt(var_y[j]) / B};
    mc.noise_bias += plan.weights[j] * (var_x[j] + var_y[j]) / (B * B);
  }
  mc.rms = wheels_plan_rms(plan, mc.mean);
  mc.rms_debiased = std::sqrt(std::max(0.0, mc.rms * mc.rms - mc.noise_bias));
  // Jackknife over batches: leave-one-out RMS.
  std::vector<double> loo(batches);
  for (int b = 0; b < batches; ++b) {
    std::vector<WheelsMean> m(n);
    for (std::size_t j = 0; j < n; ++j)
      m[j] = {(B * mc.mean[j].x - bm[b][j].x) / (B - 1), (B * mc.mean[j].y - bm[b][j].y) / (B - 1)};
    loo[b] = wheels_plan_rms(plan, m);
  }
  const double lbar = std::accumulate(loo.begin(), loo.end(), 0.0) / B;
  double ss = 0.0;
  for (double l : loo) ss += (l - lbar) * (l - lbar);
  mc.stderr = std::sqrt((B - 1) / B * ss);
  // Agreement with the closed-form mean of u (NaN-propagating maximum).
  const std::vector<WheelsMean> want = wheels_controlled_mean(p, u, plan.times);
  for (std::size_t j = 1; j < n; ++j) {
    const double zx = std::abs(mc.mean[j].x - want[j].x) / mc.stderr_[j].x;
    const double zy = std::abs(mc.mean[j].y - want[j].y) / mc.stderr_[j].y;
    for (double z : {zx, zy})
      if (!std::isnan(mc.max_z) && !(z <= mc.max_z)) mc.max_z = z;  // NaN sticks
  }
  return mc;
}

// ------------------------------------------------------------ the hook

PlanResult wheels_plan_result(const ParamMap& params, const PlanOptions& opt) {
  auto get = [&](const char* k) {
    auto it = params.find(k);
    if (it == params.end()) throw InputError(std::string("plan: missing parameter ") + k);
    return it->second;
  };
  WheelsParams p;
  p.rho = get("rho");
  p.D1 = get("D1");
  p.D2 = get("D2");
  p.R = get("R");
  p.c = get("c");
  WheelsPlanOptions o;
  o.max_speed = get("max_speed");
  const WheelsPlan plan = wheels_plan(p, o);
  WheelsPlanOptions loose = o;
  loose.max_speed = 2.0 * o.max_speed;
  const WheelsPlan plan2 = wheels_plan(p, loose);
  const WheelsMonteCarlo mc =
      wheels_plan_monte_carlo(plan, plan.control, opt.paths, opt.steps, opt.seed, opt.threads);

  PlanResult r;
  r.nominal =
      "noise-free path of the paper's control (Section 5.2), c(t) = rho (sin theta(t), -cos "
      "theta(t)), "
      "compared at the same t on [0, T]";
  r.control_kind = "wheel speeds u1, u2 continuous piecewise linear on " +
                   std::to_string(o.segments) +
                   " uniform pieces of [0, T], |u_i| <= max_speed; lambda = v/rho and steering = "
                   "omega - lambda with "
                   "v = R (u1 + u2)/2, omega = R (u1 - u2)/(2c)";
  r.control_times = plan.knots;
  r.controls = {
      {"u1", plan.u1}, {"u2", plan.u2}, {"lambda", plan.lambda}, {"steering", plan.steering}};
  r.control_numbers = {{"max_speed", o.max_speed}, {"max_abs_speed", plan.max_abs_speed}};
  r.rms_before = plan.rms_before;
  r.rms_after = plan.rms_after;
  r.monte_carlo.paths = mc.paths;
  r.monte_carlo.steps = mc.steps;
  r.monte_carlo.seed = mc.seed;
  r.monte_carlo.batches = mc.batches;
  r.monte_carlo.scheme = "euler-heun";
  r.monte_carlo.rms = mc.rms;
  r.monte_carlo.stderr = mc.stderr;
  r.monte_carlo.noise_bias = mc.noise_bias;
  r.monte_carlo.rms_debiased = mc.rms_debiased;
  r.monte_carlo.max_z = mc.max_z;
  r.numbers = {{"T", wheels_T()},
               {"rms_initial", plan.rms_initial},
               {"max_speed_loose", loose.max_speed},
               {"rms_after_loose", plan2.rms_after},
               {"paper_peak_speed", wheels_paper_control(p).max_abs()},
               {"exact_tracking_speed_lower_bound", wheels_exact_tracking_speed(p)},
               {"heading_damping_a", damping(p)},
               {"iterations", static_cast<double>(plan.iterations)}};
  r.solver = "Ceres Levenberg-Marquardt, " + plan.termination;
  r.times = plan.times;
  for (std::size_t j = 0; j < plan.times.size(); ++j) {
    r.nominal_path.emplace_back(plan.nominal[j].x, plan.nominal[j].y);
    r.mean_before.emplace_back(plan.mean_before[j].x, plan.mean_before[j].y);
    r.mean_after.emplace_back(plan.mean_after[j].x, plan.mean_after[j].y);
  }
  return r;
}

}  // namespace nhdiff::mechanics
