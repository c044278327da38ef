// Frame-bundle Brownian motion on S² (stereographic atlas) and H² (half-plane).
#include "nhdiff/stochastic/frame_bm.hpp"

#include <sstream>

#include "nhdiff/geometry/metric.hpp"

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

/// Noise of δΓ = Σ L_i δW^i on S² at (u, vec e, pole), generic in the
/// scalar (for erase's AD): column i = (e_i, −c Γ̃(e_i)e, 0).
struct SphereFrameNoise {
  double sign = 1.0;  // connection_sign
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& x) const {
    geometry::SphereStereographic g{+1};  // the same metric formula in both charts
    Vec<S> u = x.head(2);
    Mat<S> e(2, 2);
    e << x(2), x(4), x(3), x(5);
    auto G = geometry::christoffel(g, u);
    Mat<S> B = Mat<S>::Zero(7, 2);
    for (int i = 0; i < 2; ++i) {
      Vec<S> ei = e.col(i);
      Mat<S> de = -(geometry::contract_first(G, ei) * e);
      B(0, i) = ei(0);
      B(1, i) = ei(1);
      B(2, i) = sign * de(0, 0);
      B(3, i) = sign * de(1, 0);
      B(4, i) = sign * de(0, 1);
      B(5, i) = sign * de(1, 1);
    }
    return B;
  }
};
struct ZeroDrift7 {
  template <class S>
  Vec<S> operator()(const S&, const Vec<S>&) const {
    return Vec<S>::Zero(7);
  }
};

SphereFrameState sphere_state_of(const VecX& x) {
  SphereFrameState s;
  s.pole = x(6) >= 0 ? +1 : -1;
  s.x.q << x(0), x(1);
  s.x.e << x(2), x(4), x(3), x(5);
  return s;
}
void sphere_vec_of(const SphereFrameState& s, VecX& x) {
  x.resize(7);
  x << s.x.q(0), s.x.q(1), s.x.e(0, 0), s.x.e(1, 0), s.x.e(0, 1), s.x.e(1, 1), double(s.pole);
}

}  // namespace

System sphere_frame_system(const FrameSystemOptions& opt) {
  auto sde = make_sde(7, 2, NoiseClass::general, Calculus::stratonovich, ZeroDrift7{},
                      SphereFrameNoise{connection_sign(opt.connection)});
  System sys = erase<false>(sde, "sphere");
  // The noise itself by the fixed-dimension fast path (the same fields; the
  // AD members of erase — correction, Jacobians — stay for other schemes;
  // test_frame_bm cross-checks the two).
  const FrameConnection c = opt.connection;
  sys.noise = [c](double, const VecX& x, MatX& B) {
    frame_noise<2>(geometry::SphereStereographic{+1}, c, x, B);
  };
  const bool reorth = opt.reorthonormalize;
  sys.post_step = [reorth](double, VecX& x) {
    SphereFrameState st = sphere_state_of(x);
    if (reorth) {
      geometry::SphereStereographic g{st.pole};
      frame_reorthonormalize<2>(g, st.x);
    }
    if (st.x.q.norm() > SphereBMOptions{}.switch_radius) sphere_switch_chart(st);
    sphere_vec_of(st, x);
  };
  return sys;
}

VecX sphere_frame_state(const Eigen::Vector3d& X0, double angle) {
  VecX x;
  sphere_vec_of(sphere_bm_start(X0, angle), x);
  return x;
}

Eigen::Vector3d sphere_frame_embed(const VecX& x) { return sphere_bm_embed(sphere_state_of(x)); }

System hyperbolic_frame_system(const FrameSystemOptions& opt) {
  return frame_bundle_system<2>(geometry::HyperbolicHalfPlane{}, opt, "hyperbolic-frame-bm",
                                [](const VecX& q) { return q(1) > 0.0; });
}

VecX hyperbolic_frame_state(const Eigen::Vector2d& q0, double angle) {
  return frame_state<2>(hyperbolic_bm_start(q0, angle).x);
}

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
