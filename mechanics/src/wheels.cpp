// The stochastic built-in systems: wheels (Section 5.2) and sphere (e:SL).
#include "nhdiff/mechanics/systems/wheels.hpp"
#include "nhdiff/mechanics/systems/wheels_sde.hpp"

#include <algorithm>
#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <complex>
#include <sstream>

#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/mechanics/wheels_plan.hpp"
#include "nhdiff/stochastic/frame_bm.hpp"

namespace nhdiff::mechanics {

double wheels_t1() { return std::sqrt(M_PI / 2); }
double wheels_T() { return 1.5 * M_PI + wheels_t1(); }

namespace {

double param(const ParamMap& m, const char* k) {
  auto it = m.find(k);
  if (it == m.end()) throw InputError(std::string("missing parameter ") + k);
  return it->second;
}
void positive(double v, const char* k) {
  if (!(v > 0) || !std::isfinite(v)) {
    std::ostringstream os;
    os << "--param " << k << " = " << v << " must be positive";
    throw InputError(os.str());
  }
}
}  // namespace

double wheels_lambda(double t) { return WheelsSde::lambda(t); }

double wheels_theta_mean(double t) {
  const double t1 = wheels_t1(), T = wheels_T();
  if (t < t1) return t * t + M_PI / 2;
  if (t <= T) return (t - T) * (t - T) / (t1 - T) + 2.5 * M_PI;
  return 2.5 * M_PI;
}

double wheels_theta_variance(const WheelsParams& p, double t) {
  return (p.D1 + p.D2) * p.R * p.R * t / (4 * p.c * p.c);
}

double wheels_kappa(const WheelsParams& p) { return (p.D2 - p.D1) * p.R * p.R / (8 * p.c); }

WheelsMean wheels_mean(const WheelsParams& p, double t) {
  if (!std::isfinite(t) || t < 0) {
    std::ostringstream os;
    os << "wheels_mean: time t = " << t << " must be finite and >= 0";
    throw InputError(os.str());
  }
  positive(p.D1, "D1");
  positive(p.D2, "D2");
  positive(p.R, "R");
  positive(p.c, "c");
  if (!(p.rho >= 0) || !std::isfinite(p.rho)) throw InputError("wheels_mean: rho must be >= 0");
  const double a = 0.5 * wheels_theta_variance(p, 1.0), kappa = wheels_kappa(p);
  using C = std::complex<double>;
  // integrand (ρλ(s) − iκ) e^{−a s + iθ(s)}, smooth on each piece of λ
  auto f = [&](double s) {
    return (p.rho * wheels_lambda(s) - C(0.0, kappa)) * std::exp(C(-a * s, wheels_theta_mean(s)));
  };
  // Panels: width ≤ 0.25 and ≤ 2/(a + 3) (the integrand varies on the scales
  // 1/a of the damping and 1/|θ'| ≤ 1/2.6 of the rotation); 20-point
  // Gauss–Legendre is exact for degree 39, so on such panels its error is far
  // below rounding.
  const double hmax = std::min(0.25, 2.0 / (a + 3.0));
  C sum(0.0, 0.0);
  auto piece = [&](double lo, double hi) {
    if (!(hi > lo)) return;
    const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / hmax)));
    const double h = (hi - lo) / n;
    for (int i = 0; i < n; ++i) {
      const double l = lo + i * h, r = (i + 1 == n) ? hi : l + h;
      auto re = [&](double s) { return f(s).real(); };
      auto im = [&](double s) { return f(s).imag(); };
      sum += C(boost::math::quadrature::gauss<double, 20>::integrate(re, l, r),
               boost::math::quadrature::gauss<double, 20>::integrate(im, l, r));
    }
  };
  const double t1 = wheels_t1(), T = wheels_T();
  piece(0.0, std::min(t, t1));
  piece(t1, std::min(t, T));
  piece(T, t);
  return {p.rho + sum.real(), sum.imag()};
}

// The one model of the noisy wheels (systems/wheels_sde.hpp), erased for the
// Scheme-based tools; the batch engine runs the same type.
stochastic::System wheels_system(const WheelsParams& p) {
  return stochastic::to_system(WheelsSde{p}, "wheels");
}

SimulationSpec wheels_simulation(const ParamMap& params, const ParamMap& start) {
  WheelsParams p;
  p.rho = param(params, "rho");
  p.D1 = param(params, "D1");
  p.D2 = param(params, "D2");
  p.R = param(params, "R");
  p.c = param(params, "c");
  if (!(p.rho >= 0) || !std::isfinite(p.rho)) throw InputError("--param rho must be ≥ 0");
  positive(p.D1, "D1");
  positive(p.D2, "D2");
  positive(p.R, "R");
  positive(p.c, "c");
  SimulationSpec s;
  s.system = wheels_system(p);
  s.x0 = VecX(5);
  s.x0 << 0.0, 0.0, p.rho, 0.0, M_PI / 2;
  s.t_end = wheels_T();
  s.coords = {"psi1", "psi2", "x", "y", "theta"};
  s.x0 = apply_start("wheels", s.coords, s.x0, start);
  s.start_coords = s.coords;
  s.start = s.x0;
  s.batch_schemes = {"euler-heun", "euler-maruyama", "weak2"};  // srk15 refuses general noise
  s.batch = [p, x0 = s.x0](const stochastic::EnsembleOptions& o, const std::string& scheme) {
    return wheels_batch_run(p, x0, o, scheme);
  };
  s.batch_pair = [p, x0 = s.x0](const stochastic::EnsembleOptions& o, const std::string& scheme,
                                int coarsen, const stochastic::CoupledObserve& observe,
                                int observe_dim) {
    return wheels_batch_pair(p, x0, o, scheme, coarsen, observe, observe_dim);
  };
  return s;
}

SimulationSpec sphere_simulation(const ParamMap& params, const ParamMap& start) {
  using namespace stochastic;
  // --start x y z are aliases of the parameters x0 y0 z0.
  VecX p0(3);
  p0 << param(params, "x0"), param(params, "y0"), param(params, "z0");
  p0 = apply_start("sphere", {"x", "y", "z"}, p0, start);
  Eigen::Vector3d X0(p0(0), p0(1), p0(2));
  if (!(std::abs(X0.norm() - 1.0) <= 1e-12))
    throw InputError("--param x0 y0 z0 (--start x y z) must be a unit vector (|X0| = 1)");
  SimulationSpec s;
  // The library's frame-bundle System (claim e:SL checks this one).
  s.system = sphere_frame_system();
  s.x0 = sphere_frame_state(X0);
  s.t_end = 1.0;
  s.coords = {"x", "y", "z"};
  s.observe_dim = 3;
  s.observe = [](double, const VecX& x, VecX& y) { y = sphere_frame_embed(x); };
  s.start_coords = {"x", "y", "z"};
  s.start = p0;
  return s;
}

SimulationSpec simulation_for(const std::string& system, const ParamMap& params,
                              const ParamMap& start) {
  return simulation_for(system_registry().at(system), params, start);
}

void add_wheels_systems(SystemRegistry& reg) {
  SystemInfo w;
  w.name = "wheels";
  w.description =
      "noisy two-wheeled robot steered around a circle (Section 5.2), Stratonovich noise on the "
      "wheels lifted by xi1, xi2";
  const WheelsParams d;
  w.params = {{"rho", d.rho, "radius of the nominal circle"},
              {"D1", d.D1, "noise intensity of wheel 1"},
              {"D2", d.D2, "noise intensity of wheel 2"},
              {"R", d.R, "wheel radius"},
              {"c", d.c, "half the distance between the wheels"}};
  w.coords = {"psi1", "psi2", "x", "y", "theta"};
  w.base_coords = {"psi1", "psi2"};
  w.base = "T^2";
  w.group = "SE(2)";
  w.simulate = [](const ParamMap& p, const ParamMap& st) { return wheels_simulation(p, st); };
  // The mean equations close for every open-loop wheel-speed control
  // (wheels_plan.hpp): plan.
  w.plan = [](const ParamMap& p, const PlanOptions& o) { return wheels_plan_result(p, o); };
  w.plan_params = {
      {"max_speed", WheelsPlanOptions{}.max_speed,
       "bound on both wheel speeds |u_i(t)| (plan only; about twice the paper control's peak)"}};
  reg.add(std::move(w));
  SystemInfo s;
  s.name = "sphere";
  s.description =
      "Brownian motion on the unit sphere S^2 through the orthonormal frame bundle "
      "(e:SL), stereographic atlas with chart switching";
  s.params = {
      {"x0", 0.0, "start point x"}, {"y0", 0.0, "start point y"}, {"z0", 1.0, "start point z"}};
  s.coords = {"x", "y", "z"};
  s.base = "S^2";
  s.group = "";
  s.simulate = [](const ParamMap& p, const ParamMap& st) { return sphere_simulation(p, st); };
  reg.add(std::move(s));
}

}  // namespace nhdiff::mechanics
