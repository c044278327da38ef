#pragma once
// Parallel transport of tangent vectors along a curve by its ODE
// (`horiz_cond`):  dv^i/dt + Γ^i_jk(c(t)) ċ^j(t) v^k(t) = 0,
// integrated with Boost.Odeint's error-controlled Runge–Kutta–Fehlberg 7(8)
// stepper.  The curve is a generic callable t ↦ c(t) ∈ R^n (templated on the
// scalar); its velocity comes from AD in t.
//
// Accuracy: each step keeps the local error estimate below
// abs_tol + rel_tol·|x|; the global error after O(1) time on O(1) data is a
// small multiple of the tolerance (the checks state the safety factor they
// use).
#include <boost/numeric/odeint/integrate/integrate_adaptive.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>
#include <vector>

#include "nhdiff/geometry/metric.hpp"

namespace nhdiff::geometry {

struct OdeOptions {
  double abs_tol = 1e-12;  ///< absolute tolerance per step
  double rel_tol = 1e-12;  ///< relative tolerance per step
  double initial_dt = 1e-2;
};

/// Integrate dx/dt = f(t, x) from t0 to t1 (f: (double, VecX) → VecX) with the
/// controlled RKF78 stepper; returns x(t1).
template <class F>
VecX integrate_ode(const F& f, const VecX& x0, double t0, double t1, const OdeOptions& opt = {}) {
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<double>;
  State x(x0.data(), x0.data() + x0.size());
  auto rhs = [&](const State& s, State& ds, double t) {
    VecX xs = Eigen::Map<const VecX>(s.data(), static_cast<Eigen::Index>(s.size()));
    VecX d = f(t, xs);
    ds.assign(d.data(), d.data() + d.size());
  };
  if (t1 != t0) {
    auto stepper =
        odeint::make_controlled(opt.abs_tol, opt.rel_tol, odeint::runge_kutta_fehlberg78<State>());
    const double dt = (t1 > t0 ? 1.0 : -1.0) * std::min(opt.initial_dt, std::abs(t1 - t0));
    odeint::integrate_adaptive(stepper, rhs, x, t0, t1, dt);
  }
  return Eigen::Map<const VecX>(x.data(), static_cast<Eigen::Index>(x.size()));
}

/// Velocity ċ(t) of a generic curve by forward AD in t.
template <class Curve>
VecX curve_velocity(const Curve& c, double t) {
  auto y = c(ad::Dual<double>(t, 1.0));
  VecX v(y.size());
  for (int i = 0; i < y.size(); ++i) v(i) = y(i).d;
  return v;
}

/// Parallel transport of the columns of V0 ∈ T_{c(t0)}Q^k along c from t0
/// to t1 (Levi-Civita connection of g), by the ODE `horiz_cond`.
template <class M, class Curve>
MatX parallel_transport(const M& g, const Curve& c, double t0, double t1, const MatX& V0,
                        const OdeOptions& opt = {}) {
  const int n = g.dim();
  const int k = static_cast<int>(V0.cols());
  if (V0.rows() != n) throw InputError("parallel_transport: V0 must have dim rows");
  VecX x0 = Eigen::Map<const VecX>(V0.data(), n * k);
  auto f = [&](double t, const VecX& x) {
    VecX q = c(t);
    VecX qd = curve_velocity(c, t);
    Tensor3<double> G = christoffel(g, q);
    VecX dx(n * k);
    for (int col = 0; col < k; ++col) {
      VecX v = x.segment(col * n, n);
      dx.segment(col * n, n) = -contract(G, qd, v);  // −Γ^i_jk ċ^j v^k
    }
    return dx;
  };
  VecX x1 = integrate_ode(f, x0, t0, t1, opt);
  return Eigen::Map<const MatX>(x1.data(), n, k);
}

}  // namespace nhdiff::geometry
