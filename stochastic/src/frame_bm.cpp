// Frame-bundle Brownian motion on S² (stereographic atlas) and H² (half-plane).
#include "nhdiff/stochastic/frame_bm.hpp"

#include <sstream>

namespace nhdiff::stochastic {

namespace {

/// Transition between the two stereographic charts of S²: u ↦ u/|u|²
/// (the same map in both directions).
struct SphereTransition {
  template <class S>
  Vec<S> operator()(const Vec<S>& u) const {
    S r2 = u(0) * u(0) + u(1) * u(1);
    Vec<S> v(2);
    v(0) = u(0) / r2;
    v(1) = u(1) / r2;
    return v;
  }
};

FramePoint<2> aligned_frame(const geometry::SphereStereographic& g, const Eigen::Vector2d& q,
                            double angle) {
  FramePoint<2> x;
  x.q = q;
  Vec<double> qq = q;
  MatX mu = g(qq);
  Eigen::Matrix2d R;
  R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  x.e = R / std::sqrt(mu(0, 0));  // μ is conformal: μ = f I
  return x;
}

}  // namespace

SphereFrameState sphere_bm_start(const Eigen::Vector3d& X0, double angle) {
  if (!(std::abs(X0.norm() - 1.0) <= 1e-12)) {
    std::ostringstream os;
    os << "sphere_bm_start: X0 must be a unit vector (|X0| = " << X0.norm() << ")";
    throw InputError(os.str());
  }
  SphereFrameState s;
  // The chart from the north pole covers the southern hemisphere best.
  s.pole = X0(2) <= 0.0 ? +1 : -1;
  geometry::SphereStereographic g{s.pole};
  Vec<double> X = X0;
  Vec<double> u = g.chart(X);
  s.x = aligned_frame(g, Eigen::Vector2d(u(0), u(1)), angle);
  return s;
}

void sphere_switch_chart(SphereFrameState& s) {
  SphereTransition phi;
  Vec<double> u = s.x.q;
  MatX J = ad::jacobian_jet(phi, u);
  Vec<double> v = phi(u);
  s.x.q = Eigen::Vector2d(v(0), v(1));
  s.x.e = J * s.x.e;
  s.pole = -s.pole;
  ++s.switches;
}

void sphere_bm_step(SphereFrameState& s, double dW1, double dW2, const SphereBMOptions& opt) {
  geometry::SphereStereographic g{s.pole};
  frame_step<2>(g, s.x, Eigen::Vector2d(dW1, dW2), opt.scheme);
  if (opt.reorthonormalize) {
    const double d = frame_reorthonormalize<2>(g, s.x);
    if (d > s.max_defect) s.max_defect = d;
  }
  if (s.x.q.norm() > opt.switch_radius) sphere_switch_chart(s);
}

Eigen::Vector3d sphere_bm_embed(const SphereFrameState& s) {
  geometry::SphereStereographic g{s.pole};
  Vec<double> u = s.x.q;
  Vec<double> X = g.embed(u);
  return Eigen::Vector3d(X(0), X(1), X(2));
}

HyperbolicFrameState hyperbolic_bm_start(const Eigen::Vector2d& q0, double angle) {
  if (!(q0(1) > 0.0)) throw InputError("hyperbolic_bm_start: q0 must have y > 0");
  HyperbolicFrameState s;
  s.x.q = q0;
  Eigen::Matrix2d R;
  R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  s.x.e = q0(1) * R;  // μ = I/y²
  return s;
}

void hyperbolic_bm_step(HyperbolicFrameState& s, double dW1, double dW2, FrameScheme scheme,
                        bool reorthonormalize) {
  if (s.stopped) return;
  geometry::HyperbolicHalfPlane g;
  // The Heun predictor can only leave y > 0 with an increment of many
  // standard deviations; such a path is stopped, not continued.
  FramePoint<2> trial = s.x;
  try {
    frame_step<2>(g, trial, Eigen::Vector2d(dW1, dW2), scheme);
  } catch (const InputError&) {
    s.stopped = true;
    return;
  }
  if (!(trial.q(1) > 0.0) || !trial.q.allFinite()) {
    s.stopped = true;
    return;
  }
  s.x = trial;
  if (reorthonormalize) {
    const double d = frame_reorthonormalize<2>(g, s.x);
    if (d > s.max_defect) s.max_defect = d;
  }
}

double hyperbolic_cosh_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& o) {
  return 1.0 + (p - o).squaredNorm() / (2.0 * p(1) * o(1));
}

}  // namespace nhdiff::stochastic
