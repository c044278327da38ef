#pragma once
// Structured sample points for the Section-2 identities: exact zeros in the
// base point, the velocity and the fibre point, and a system whose metric is
// constant with zero off-diagonal entries (the non-holonomic particle).
// Random points almost never make an intermediate value exactly zero, and
// that is where autodiff through Eigen's triangular solves used to drop
// derivatives (geometry/linalg.hpp).  The claims e:beta2, lem:div, e:N1 and
// prop:pm evaluate their identities here in addition to their random points.
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/systems/nh_particle.hpp"

namespace nhdiff::verify::structured {

/// Base points of a 2-dimensional base with exact zeros.
inline std::vector<VecX> base_points() {
  std::vector<VecX> out;
  for (const auto& [a, b] : {std::pair{0.0, 0.0}, std::pair{0.7, 0.0}, std::pair{0.0, -1.1},
                             std::pair{M_PI / 2, 0.0}, std::pair{0.0, M_PI}})
    out.push_back((VecX(2) << a, b).finished());
  return out;
}
/// Base points with exact zeros in any dimension m: the list above for
/// m = 2; otherwise the origin, each axis at 1, and 0.7 e_1, −1.1 e_m,
/// (π/2) e_1 (every entry but one exactly zero).
inline std::vector<VecX> base_points(int m) {
  if (m == 2) return base_points();
  std::vector<VecX> out{VecX::Zero(m)};
  for (int i = 0; i < m; ++i) out.push_back(VecX::Unit(m, i));
  out.push_back(0.7 * VecX::Unit(m, 0));
  out.push_back(-1.1 * VecX::Unit(m, m - 1));
  out.push_back(M_PI / 2 * VecX::Unit(m, 0));
  return out;
}
/// Velocities with exact zeros: unit vectors, their negatives and 0.
inline std::vector<VecX> velocities() {
  std::vector<VecX> out;
  for (const auto& [a, b] :
       {std::pair{0.0, 1.0}, std::pair{1.0, 0.0}, std::pair{-1.0, 0.0}, std::pair{0.0, 0.0}})
    out.push_back((VecX(2) << a, b).finished());
  return out;
}
/// Velocities with exact zeros in any dimension m: the list above for
/// m = 2; otherwise ±e_i for each axis and 0.
inline std::vector<VecX> velocities(int m) {
  if (m == 2) return velocities();
  std::vector<VecX> out;
  for (int i = 0; i < m; ++i) {
    out.push_back(VecX::Unit(m, i));
    out.push_back(-VecX::Unit(m, i));
  }
  out.push_back(VecX::Zero(m));
  return out;
}

/// Calls fn(model, label) for each given model with its fibre point set to
/// zero (restored afterwards), then for two non-holonomic particles, f(y) = y
/// and f(y) = 0.8 sin y.  Returns the number of models visited.
inline int for_each_model(const std::vector<std::unique_ptr<mechanics::ChaplyginModel>>& models,
                          const std::function<void(const mechanics::ChaplyginModel&)>& fn) {
  int n = 0;
  for (const auto& m : models) {
    const VecX keep = m->fibre_point();
    m->set_fibre_point(VecX::Zero(keep.size()));
    fn(*m);
    m->set_fibre_point(keep);
    ++n;
  }
  auto p1 = mechanics::make_nh_particle_model(1.0, 0.0);
  auto p2 = mechanics::make_nh_particle_model(0.0, 0.8);
  fn(*p1);
  fn(*p2);
  return n + 2;
}

/// verify --system: the system under test alone (its model is shared with
/// its registry entry, so its fibre point is left as it is); otherwise
/// for_each_model over the claim's own models and the two particles.
inline int for_each_model_or_system(
    const mechanics::ChaplyginModel* system,
    const std::vector<std::unique_ptr<mechanics::ChaplyginModel>>& models,
    const std::function<void(const mechanics::ChaplyginModel&)>& fn) {
  if (system) {
    fn(*system);
    return 1;
  }
  return for_each_model(models, fn);
}

}  // namespace nhdiff::verify::structured
