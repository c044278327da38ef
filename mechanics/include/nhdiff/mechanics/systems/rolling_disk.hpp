#pragma once
// The vertical rolling disk as a G-Chaplygin system.
//
// Q = T² × R², coordinates q = (theta, phi, x, y): theta the rolling angle,
// phi the heading, (x, y) the contact point.  G = R² translating (x, y);
// base M = T² with coordinates (theta, phi).  Rolling without slipping:
// ẋ = R cos φ θ̇, ẏ = R sin φ θ̇, i.e. D = ker A with the R²-valued
// connection A = (dx − R cos φ dθ, dy − R sin φ dθ).
// μ = I dθ² + J dφ² + m (dx² + dy²).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::mechanics {

class ChaplyginModel;

/// m mass, R radius, I moment of inertia about the axle, J about the
/// vertical diameter (defaults: a uniform disk of mass 1, radius 0.5).
struct RollingDiskParams {
  double m = 1.0;
  double R = 0.5;
  double I = 0.125;
  double J = 0.0625;
};

struct RollingDiskSystem {
  RollingDiskParams p;
  /// metric and connection take SIMD batches (the batch engine runs it on lanes)
  static constexpr bool simd_lanes = true;
  int dim_q() const { return 4; }
  int dim_base() const { return 2; }
  int dim_group() const { return 2; }
  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    Mat<S> mu = Mat<S>::Zero(4, 4);
    mu(0, 0) = S(p.I);
    mu(1, 1) = S(p.J);
    mu(2, 2) = S(p.m);
    mu(3, 3) = S(p.m);
    (void)q;
    return mu;
  }
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    using std::cos;
    using std::sin;
    Mat<S> A = Mat<S>::Zero(2, 4);
    A(0, 0) = -p.R * cos(q(1));
    A(0, 2) = S(1.0);
    A(1, 0) = -p.R * sin(q(1));
    A(1, 3) = S(1.0);
    return A;
  }
  template <class S>
  Mat<S> generators(const Vec<S>&) const {
    Mat<S> Z = Mat<S>::Zero(4, 2);
    Z(2, 0) = S(1.0);
    Z(3, 1) = S(1.0);
    return Z;
  }
};

void validate(const RollingDiskParams& p);
std::unique_ptr<ChaplyginModel> make_rolling_disk_model(const RollingDiskParams& p);

}  // namespace nhdiff::mechanics
