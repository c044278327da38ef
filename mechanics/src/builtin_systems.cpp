// The mechanics layer's entries of the built-in system list.
#include <cmath>
#include <functional>
#include <random>

#include "nhdiff/mechanics/measure.hpp"
#include "nhdiff/mechanics/nh_model.hpp"
#include "nhdiff/mechanics/simulation.hpp"
#include "nhdiff/mechanics/system_info.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/mechanics/systems/chaplygin_ball.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"
#include "nhdiff/mechanics/systems/snakeboard.hpp"

namespace nhdiff::mechanics {

namespace {

using ModelFactory = std::function<std::unique_ptr<ChaplyginModel>(const ParamMap&)>;

VecX point_from(const SystemInfo& info, const ParamMap& at) {
  VecX x(static_cast<int>(info.at_coords.size()));
  for (size_t i = 0; i < info.at_coords.size(); ++i)
    x(static_cast<int>(i)) = at.at(info.at_coords[i]);
  return x;
}

/// Drift and measure hooks for a Chaplygin system on a torus base.
void attach_torus_hooks(SystemInfo& info, ModelFactory make) {
  auto coords = info.base_coords;
  info.base_topology = BaseTopology::torus(static_cast<int>(coords.size()));
  info.model = [make](const ParamMap& params) {
    return std::shared_ptr<const ChaplyginModel>(make(params));
  };
  info.drift = [info, make](const ParamMap& params, const ParamMap& at) {
    auto model = make(params);
    VecX x = point_from(info, at);
    return drift_result(*model, x, info.base_coords);
  };
  info.measure = [info, make](const ParamMap& params, const std::vector<ParamMap>& at) {
    auto model = make(params);
    std::vector<VecX> pts;
    for (const auto& p : at) pts.push_back(point_from(info, p));
    MeasureResult r = measure_on_torus(*model, pts);
    r.points = at;
    return r;
  };
}

RobotParams robot_params(const ParamMap& p) {
  RobotParams r;
  r.m0 = p.at("m0");
  r.mw = p.at("mw");
  r.Jw = p.at("Jw");
  r.J0 = p.at("J0");
  r.l = p.at("l");
  r.R = p.at("R");
  r.c = p.at("c");
  validate(r);
  return r;
}

SnakeboardParams snakeboard_params(const ParamMap& q) {
  SnakeboardParams p;
  p.m = q.at("m");
  p.J0 = q.at("J0");
  p.Jphi = q.at("Jphi");
  p.Jpsi = q.at("Jpsi");
  p.Jtheta = q.at("Jtheta");
  p.r = q.at("r");
  p.sigma = q.at("sigma");
  p.a_phi = q.at("a_phi");
  p.w_phi = q.at("w_phi");
  p.a_psi = q.at("a_psi");
  p.w_psi = q.at("w_psi");
  p.delta = q.at("delta");
  validate(p);
  return p;
}

ChaplyginBallParams ball_params(const ParamMap& p) {
  ChaplyginBallParams b;
  b.m = p.at("m");
  b.r = p.at("r");
  b.I1 = p.at("I1");
  b.I2 = p.at("I2");
  b.I3 = p.at("I3");
  validate(b);
  return b;
}

Eigen::Quaterniond quaternion_from(const ParamMap& at) {
  Eigen::Quaterniond q(at.at("w"), at.at("x"), at.at("y"), at.at("z"));
  const double n = q.norm();
  if (!(n > 1e-12) || !std::isfinite(n))
    throw InputError("--at: the quaternion (w, x, y, z) must be non-zero");
  if (std::abs(n - 1.0) > 1e-6)
    throw InputError("--at: the quaternion (w, x, y, z) must be a unit quaternion (|q| = " +
                     std::to_string(n) + ")");
  return q.normalized();
}

/// Measure verdict on the base SO(3): H1(SO(3); R) = 0, so closed = exact.
MeasureResult measure_on_so3(const ChaplyginBallParams& p, const std::vector<ParamMap>& at) {
  MeasureResult r;
  auto m = make_chaplygin_ball_model(p, Eigen::Quaterniond::Identity());
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  double dmax = 0.0, scale = 1.0;
  for (int s = 0; s < 12; ++s) {
    VecX x(3);
    for (int i = 0; i < 3; ++i) x(i) = U(rng);
    scale = std::max(scale, m->beta(x).cwiseAbs().maxCoeff());
    dmax = std::max(dmax, m->dbeta(x).cwiseAbs().maxCoeff());
  }
  r.closed_residual = dmax;
  r.beta_closed = dmax <= 1e-9 * scale;
  r.beta_exact = r.beta_closed;  // H1(SO(3); R) = 0: no periods to check
  r.preserved_measure = r.beta_exact;
  if (r.beta_exact) {
    std::vector<double> logN;
    for (const auto& a : at) logN.push_back(ball_potential(p, quaternion_from(a)));
    r.log_density = logN;
    double dres = 0.0;
    for (int s = 0; s < 6; ++s) {
      VecX z(6);
      for (int i = 0; i < 6; ++i) z(i) = U(rng);
      dres = std::max(dres, std::abs(m->density_divergence(z, VecX::Zero(3))));
    }
    r.div_residual = dres;
    r.density =
        "N = exp(F), F = line integral of beta from the identity (density w.r.t. the Liouville "
        "volume of mu0); "
        "ex:chaplygin-ball checks N against Chaplygin's density";
  } else {
    r.density = "none: beta is not closed";
  }
  r.points = at;
  return r;
}

}  // namespace

void add_mechanics_systems(SystemRegistry& reg) {
  {
    RobotParams d;
    SystemInfo s;
    s.name = "robot";
    s.description = "two-wheeled robot (paper Section 5.1): G = SE(2) on the left, M = T^2";
    s.params = {{"m0", d.m0, "mass of the body without wheels"},
                {"mw", d.mw, "mass of one wheel"},
                {"Jw", d.Jw, "moment of inertia of a wheel about its axle"},
                {"J0", d.J0, "moment of inertia of the body about the vertical axis"},
                {"l", d.l, "distance centre of mass - axle midpoint"},
                {"R", d.R, "wheel radius"},
                {"c", d.c, "half the distance between the wheels"}};
    s.coords = robot_coord_names();
    s.base_coords = {"psi1", "psi2"};
    s.at_coords = {"psi1", "psi2"};
    s.base = "T^2";
    s.group = "SE(2)";
    attach_torus_hooks(s, [](const ParamMap& p) { return make_robot_model(robot_params(p)); });
    s.nh_model = [](const ParamMap& p) {
      return std::shared_ptr<const NonholonomicModel>(make_robot_nh_model(robot_params(p)));
    };
    s.simulate = [coords = s.coords](const ParamMap& p, const ParamMap& start) {
      return robot_simulation(robot_params(p), coords, start);
    };
    reg.add(std::move(s));
  }
  {
    RollingDiskParams d;
    SystemInfo s;
    s.name = "rolling_disk";
    s.description = "vertical rolling disk: G = R^2 translations, M = T^2 (theta, phi); beta = 0";
    s.params = {{"m", d.m, "mass"},
                {"R", d.R, "radius"},
                {"I", d.I, "moment of inertia about the axle"},
                {"J", d.J, "moment of inertia about the vertical diameter"}};
    s.coords = {"theta", "phi", "x", "y"};
    s.base_coords = {"theta", "phi"};
    s.at_coords = {"theta", "phi"};
    s.base = "T^2";
    s.group = "R^2";
    attach_torus_hooks(s, [](const ParamMap& p) {
      RollingDiskParams r{p.at("m"), p.at("R"), p.at("I"), p.at("J")};
      return make_rolling_disk_model(r);
    });
    s.nh_model = [](const ParamMap& p) {
      RollingDiskParams r{p.at("m"), p.at("R"), p.at("I"), p.at("J")};
      return std::shared_ptr<const NonholonomicModel>(make_rolling_disk_nh_model(r));
    };
    s.simulate = [coords = s.coords](const ParamMap& p, const ParamMap& start) {
      RollingDiskParams r{p.at("m"), p.at("R"), p.at("I"), p.at("J")};
      return rolling_disk_simulation(r, coords, start);
    };
    reg.add(std::move(s));
  }
  {
    ChaplyginBallParams d;
    SystemInfo s;
    s.name = "chaplygin_ball";
    s.description =
        "Chaplygin's ball (asymmetric inertia, centre of mass at the centre) rolling on a plane: G "
        "= R^2, "
        "M = SO(3) (Gibbs-chart atlas; --at takes a unit quaternion w x y z, b in the "
        "left-invariant frame)";
    s.params = {{"m", d.m, "mass"},
                {"r", d.r, "radius"},
                {"I1", d.I1, "principal moment of inertia 1"},
                {"I2", d.I2, "principal moment of inertia 2"},
                {"I3", d.I3, "principal moment of inertia 3"}};
    s.coords = {"phi1", "phi2", "phi3", "a", "b"};
    s.base_coords = {"e1", "e2", "e3"};
    s.at_coords = {"w", "x", "y", "z"};
    s.base = "SO(3)";
    s.group = "R^2";
    s.drift = [](const ParamMap& params, const ParamMap& at) {
      ChaplyginBallParams p = ball_params(params);
      auto m = make_chaplygin_ball_model(p, quaternion_from(at));
      return drift_result(*m, VecX::Zero(3), {"e1", "e2", "e3"});
    };
    s.measure = [](const ParamMap& params, const std::vector<ParamMap>& at) {
      return measure_on_so3(ball_params(params), at);
    };
    // On the group SO(3) x R^2 through the Lie-group schemes (no charts);
    // --start w x y z a b, output gamma = R^T e3 and the fibre (a, b).
    s.simulate = [](const ParamMap& params, const ParamMap& start) {
      return chaplygin_ball_simulation(ball_params(params), start);
    };
    reg.add(std::move(s));
  }
  {
    SnakeboardParams d;
    SystemInfo s;
    s.name = "snakeboard";
    s.description =
        "snakeboard (paper Section 5.3; not G-Chaplygin; D drops rank on the singular set cos(phi) "
        "= 0)";
    s.params = {{"m", d.m, "mass of the board"},
                {"J0", d.J0, "moment of inertia of the board (not in the Bullo-Lewis metric)"},
                {"Jphi", d.Jphi, "moment of inertia for the axle angle phi"},
                {"Jpsi", d.Jpsi, "moment of inertia of the rotor psi"},
                {"Jtheta", d.Jtheta, "moment of inertia for the heading theta"},
                {"r", d.r, "half the distance between the axles"},
                {"sigma", d.sigma, "noise strength"},
                {"a_phi", d.a_phi, "gait amplitude of phi"},
                {"w_phi", d.w_phi, "gait frequency of phi"},
                {"a_psi", d.a_psi, "gait amplitude of psi"},
                {"w_psi", d.w_psi, "gait frequency of psi"},
                {"delta", d.delta,
                 "paths stop where |cos(phi)| < delta (singular set of D); 0 = never: cross it on "
                 "the smooth frame"}};
    s.coords = snakeboard_coord_names();
    s.base_coords = {"phi", "psi"};
    s.at_coords = {"phi", "psi"};
    s.base = "T^2";
    s.group = "SE(2)";
    s.simulate = [](const ParamMap& q, const ParamMap& start) {
      return snakeboard_simulation(snakeboard_params(q), start);
    };
    reg.add(std::move(s));
  }
  {
    SystemInfo s;
    s.name = "random_chaplygin";
    s.description =
        "seeded random abelian Chaplygin system on T^2 x R^2 (generic data; beta not closed)";
    s.params = {
        {"seed", 1.0, "seed of the random data (integer)"},
        {"eps", 0.4, "amplitude of the x-dependence of metric and connection, in [0, 0.8]"}};
    s.coords = {"x1", "x2", "f1", "f2"};
    s.base_coords = {"x1", "x2"};
    s.at_coords = {"x1", "x2"};
    s.base = "T^2";
    s.group = "R^2";
    attach_torus_hooks(s, [](const ParamMap& p) {
      double sd = p.at("seed");
      if (!(sd >= 0.0) || sd != std::floor(sd))
        throw InputError("random_chaplygin: parameter seed must be a non-negative integer");
      return make_random_chaplygin_model(static_cast<std::uint64_t>(sd), p.at("eps"));
    });
    s.nh_model = [](const ParamMap& p) {  // the same data (seed, eps) as the model
      return std::shared_ptr<const NonholonomicModel>(
          make_random_chaplygin_nh_model(static_cast<std::uint64_t>(p.at("seed")), p.at("eps")));
    };
    s.simulate = [coords = s.coords](const ParamMap& p, const ParamMap& start) {
      double sd = p.at("seed");
      if (!(sd >= 0.0) || sd != std::floor(sd))
        throw InputError("random_chaplygin: parameter seed must be a non-negative integer");
      return random_chaplygin_simulation(static_cast<std::uint64_t>(sd), p.at("eps"), coords,
                                         start);
    };
    reg.add(std::move(s));
  }
  {
    // The non-holonomic particle (issue #21's benchmark system): its entry
    // from the generic description (drift, measure by the general
    // machinery), simulated on the batch engine.
    ChaplyginDescription d;
    d.name = "particle";
    d.description =
        "non-holonomic particle on R^3, constraint dz = f(y) dx, f = a y + eps sin y: G = R (z), M "
        "= R^2";
    d.params = {{"a", 1.0, "linear part of f"},
                {"eps", 0.3, "amplitude of the periodic part of f"}};
    d.coords = {"x", "y", "z"};
    d.base.periods = {0.0, 0.0};
    d.group = "R";
    SystemInfo s = chaplygin_system_info(d, [](const ParamMap& p) {
      return NonholonomicParticleSystem{p.at("a"), p.at("eps")};
    });
    s.simulate = [coords = d.coords](const ParamMap& p, const ParamMap& start) {
      return particle_simulation(p.at("a"), p.at("eps"), coords, start);
    };
    reg.add(std::move(s));
  }
}

}  // namespace nhdiff::mechanics
