#pragma once
// Eells–Elworthy–Malliavin Brownian motion (paper, Section 3, `e:SL`):
// the Stratonovich equation δΓ = Σ_i L_i(Γ) δW^i on the orthonormal frame
// bundle F of (Q, μ), L_i the canonical horizontal fields (`e:L`,
// `e:hor-om-coord`); ρ∘Γ is Brownian motion on Q (generator ½Δ).
//
// FOR THE `simulate sphere` SYSTEM (stochastic-core engineer):
//   #include "nhdiff/stochastic/frame_bm.hpp"
//   nhdiff::stochastic::SphereFrameState s = nhdiff::stochastic::sphere_bm_start(X0);
//       // X0: a unit vector of R³ (throws InputError otherwise)
//   nhdiff::stochastic::sphere_bm_step(s, dW1, dW2);   // dW ~ N(0, h) each
//   Eigen::Vector3d X = nhdiff::stochastic::sphere_bm_embed(s);  // x y z
// One step is a Stratonovich Euler–Heun step of δΓ = Σ L_i δW^i in the
// current stereographic chart, followed by the μ-polar re-orthonormalisation
// and, when the chart radius exceeds 1.5, a switch to the other pole's chart
// (frame pushed forward by the AD Jacobian of the transition map).  Weak
// order 1 (measured in claim e:SL), state stays on S² to rounding.
//
// Implementation: a fixed-dimension fast path (Christoffel symbols from one
// evaluation of the metric at ceres::Jet<double, N>, no hand-coded
// derivative), cross-checked in tests against geometry::christoffel and
// geometry::canonical_horizontal_field.
#include <ceres/jet.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mutation.hpp"
#include "nhdiff/stochastic/sde.hpp"

namespace nhdiff::stochastic {

template <int N>
using VecN = Eigen::Matrix<double, N, 1>;
template <int N>
using MatN = Eigen::Matrix<double, N, N>;

/// A point of the frame bundle of an N-dimensional chart: base point q and
/// frame e (column j = e_j).
template <int N>
struct FramePoint {
  VecN<N> q = VecN<N>::Zero();
  MatN<N> e = MatN<N>::Identity();
};

/// μ(q) and the Christoffel symbols G[i](j, k) = Γ^i_jk of a metric object
/// (geometry's Metric concept) at q, with ∂μ from one Jet evaluation.
template <int N, class M>
void fixed_christoffel(const M& g, const VecN<N>& q, MatN<N>& mu, std::array<MatN<N>, N>& G) {
  using J = ceres::Jet<double, N>;
  Vec<J> qj(N);
  for (int i = 0; i < N; ++i) qj(i) = J(q(i), i);
  Mat<J> m = g(qj);
  std::array<MatN<N>, N> d;  // d[k](i, j) = ∂_k μ_ij
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      mu(i, j) = m(i, j).a;
      for (int k = 0; k < N; ++k) d[k](i, j) = m(i, j).v(k);
    }
  const MatN<N> mi = mu.inverse();
  for (int i = 0; i < N; ++i) G[i].setZero();
  for (int l = 0; l < N; ++l)
    for (int j = 0; j < N; ++j)
      for (int k = 0; k < N; ++k) {
        const double lower = 0.5 * (d[j](l, k) + d[k](l, j) - d[l](j, k));
        for (int i = 0; i < N; ++i) G[i](j, k) += mi(i, l) * lower;
      }
}

/// The canonical horizontal fields at x: L[i] = (e_i, −Γ̃(e_i) e) with
/// Γ̃(w)^a_l = Γ^a_kl w^k  (`e:L`, `e:hor-om-coord`).
template <int N, class M>
void frame_fields(const M& g, const FramePoint<N>& x, std::array<FramePoint<N>, N>& L) {
  MatN<N> mu;
  std::array<MatN<N>, N> G;
  fixed_christoffel<N>(g, x.q, mu, G);
  for (int i = 0; i < N; ++i) {
    const VecN<N> w = x.e.col(i);
    MatN<N> Gt;
    for (int a = 0; a < N; ++a) Gt.row(a) = (w.transpose() * G[a]);
    if (NHDIFF_MUTANT("christoffel_transposed"))  // Γ^a_kl read as Γ^l_ka
      for (int a = 0; a < N; ++a)
        for (int l = 0; l < N; ++l) Gt(a, l) = w.dot(G[l].col(a));
    L[i].q = w;
    L[i].e = -(Gt * x.e);
    if (NHDIFF_MUTANT("frame_connection_sign")) L[i].e = Gt * x.e;
  }
}

/// ‖eᵀ μ(q) e − I‖_F.
template <int N, class M>
double frame_defect_fixed(const M& g, const FramePoint<N>& x) {
  Vec<double> q = x.q;
  MatN<N> mu = g(q);
  return (x.e.transpose() * mu * x.e - MatN<N>::Identity()).norm();
}

/// μ-polar re-orthonormalisation e ← e (eᵀμe)^{-1/2}; returns the defect
/// ‖eᵀμe − I‖_F found before the projection.
template <int N, class M>
double frame_reorthonormalize(const M& g, FramePoint<N>& x) {
  Vec<double> q = x.q;
  MatN<N> mu = g(q);
  MatN<N> Gm = x.e.transpose() * mu * x.e;
  const double defect = (Gm - MatN<N>::Identity()).norm();
  Eigen::SelfAdjointEigenSolver<MatN<N>> es(Gm);
  MatN<N> isq = es.eigenvectors() * es.eigenvalues().cwiseInverse().cwiseSqrt().asDiagonal() *
                es.eigenvectors().transpose();
  x.e = x.e * isq;
  return defect;
}

/// Which reading of δΓ = Σ L_i δW^i one step uses.
enum class FrameScheme {
  heun,               ///< Stratonovich Euler–Heun (the correct reading, weak order 1)
  ito_euler,          ///< Euler–Maruyama, i.e. the Itô reading (negative control)
  no_connection,      ///< Heun with the connection term −Γ̃(e_i)e dropped (negative control)
  flipped_connection  ///< Heun with the connection term's sign flipped (negative control)
};

/// One step of δΓ = Σ L_i δW^i (no drift), increments dW ~ N(0, h I).
template <int N, class M>
void frame_step(const M& g, FramePoint<N>& x, const VecN<N>& dW,
                FrameScheme scheme = FrameScheme::heun) {
  std::array<FramePoint<N>, N> L0;
  frame_fields<N>(g, x, L0);
  if (scheme == FrameScheme::no_connection)
    for (auto& l : L0) l.e.setZero();
  if (scheme == FrameScheme::flipped_connection)
    for (auto& l : L0) l.e = -l.e;
  FramePoint<N> pred = x;
  for (int i = 0; i < N; ++i) {
    pred.q += L0[i].q * dW(i);
    pred.e += L0[i].e * dW(i);
  }
  if (scheme == FrameScheme::ito_euler) {
    x = pred;
    return;
  }
  std::array<FramePoint<N>, N> L1;
  frame_fields<N>(g, pred, L1);
  if (scheme == FrameScheme::no_connection)
    for (auto& l : L1) l.e.setZero();
  if (scheme == FrameScheme::flipped_connection)
    for (auto& l : L1) l.e = -l.e;
  for (int i = 0; i < N; ++i) {
    x.q += 0.5 * (L0[i].q + L1[i].q) * dW(i);
    x.e += 0.5 * (L0[i].e + L1[i].e) * dW(i);
  }
}

// ------------------------------------------ frame-bundle Systems (engine)
//
// The same equation δΓ = Σ L_i δW^i as engine Systems, so that claims and
// the command line run it through run_ensemble / run_coupled_ensemble:
//   System sys = frame_bundle_system<2>(metric);          // state (q, vec e)
//   CoupledMember m{sys, *make_scheme("euler-heun"), frame_state<2>(x0)};
// Negative controls are variants of the same System (FrameSystemOptions):
// the connection term dropped or sign-flipped, no re-orthonormalisation;
// the Itô reading is the scheme euler-maruyama with SchemeOptions::raw_drift
// (the drift is zero, so Σ L_i dW^i is then read as an Itô equation).

/// Which horizontal fields a frame-bundle System integrates.
enum class FrameConnection {
  levi_civita,  ///< L_i = (e_i, −Γ̃(e_i)e): the canonical horizontal fields
  none,         ///< (e_i, 0): connection term dropped (negative control)
  flipped       ///< (e_i, +Γ̃(e_i)e): sign flipped (negative control)
};

struct FrameSystemOptions {
  FrameConnection connection = FrameConnection::levi_civita;
  /// μ-polar re-orthonormalisation after every step (System::post_step).
  bool reorthonormalize = true;
};

inline double connection_sign(FrameConnection c) {
  return c == FrameConnection::levi_civita ? 1.0 : (c == FrameConnection::none ? 0.0 : -1.0);
}

/// State vector (q, vec e) (e column major) of a frame point.
template <int N>
VecX frame_state(const FramePoint<N>& x) {
  VecX s(N + N * N);
  s.head(N) = x.q;
  for (int j = 0; j < N; ++j) s.segment(N + N * j, N) = x.e.col(j);
  return s;
}
template <int N>
FramePoint<N> frame_point(const VecX& s) {
  FramePoint<N> x;
  x.q = s.head(N);
  for (int j = 0; j < N; ++j) x.e.col(j) = s.segment(N + N * j, N);
  return x;
}

/// Noise matrix of δΓ = Σ L_i δW^i at the state s (rows N + N² onwards,
/// if any, are zero): column i = (e_i, −c Γ̃(e_i)e), c = connection_sign.
template <int N, class M>
void frame_noise(const M& g, FrameConnection c, const VecX& s, MatX& B) {
  const FramePoint<N> x = frame_point<N>(s);
  std::array<FramePoint<N>, N> L;
  frame_fields<N>(g, x, L);
  const double sign = connection_sign(c);
  B.setZero(s.size(), N);
  for (int i = 0; i < N; ++i) {
    B.col(i).head(N) = L[i].q;
    for (int j = 0; j < N; ++j) B.col(i).segment(N + N * j, N) = sign * L[i].e.col(j);
  }
}

/// Frame-bundle Brownian motion of the metric g on an N-dimensional chart
/// as a System on (q, vec e) ∈ R^{N+N²}: zero drift, noise frame_noise
/// (Christoffel symbols by one Jet evaluation of g), general noise class,
/// Stratonovich; post_step re-orthonormalises when opt says so; a path is
/// stopped where g throws (outside the chart) or q_domain(q) is false.
/// System::correction is not provided (schemes of the Itô calculus need
/// raw_drift, i.e. run the Itô reading).
template <int N, class M>
System frame_bundle_system(M g, const FrameSystemOptions& opt = {}, std::string name = "frame-bm",
                           std::function<bool(const VecX& q)> q_domain = {}) {
  System sys;
  sys.name = std::move(name);
  sys.dim = N + N * N;
  sys.noise_dim = N;
  sys.noise_class = NoiseClass::general;
  sys.calculus = Calculus::stratonovich;
  sys.drift = [](double, const VecX& x, VecX& out) { out.setZero(x.size()); };
  const FrameConnection c = opt.connection;
  sys.noise = [g, c](double, const VecX& x, MatX& B) {
    try {
      frame_noise<N>(g, c, x, B);
    } catch (const InputError&) {  // outside the chart: a NaN column stops the path
      B.setConstant(x.size(), N, std::numeric_limits<double>::quiet_NaN());
    }
  };
  if (opt.reorthonormalize)
    sys.post_step = [g](double, VecX& x) {
      if (!x.allFinite()) return;
      FramePoint<N> p = frame_point<N>(x);
      try {
        frame_reorthonormalize<N>(g, p);
      } catch (const InputError&) {
        x.setConstant(std::numeric_limits<double>::quiet_NaN());
        return;
      }
      x = frame_state<N>(p);
    };
  if (q_domain)
    sys.in_domain = [q_domain](double, const VecX& x) { return q_domain(VecX(x.head(N))); };
  return sys;
}

// ------------------------------------------------------------ the sphere

/// Frame-bundle state on the unit S² in the stereographic atlas:
/// pole = +1: chart projecting from the north pole, pole = −1: from the
/// south pole (geometry::SphereStereographic).
struct SphereFrameState {
  int pole = +1;
  FramePoint<2> x;
  long switches = 0;      ///< chart switches so far
  double max_defect = 0;  ///< largest frame defect seen before re-orthonormalisation
};

/// Options of the sphere integrator.
struct SphereBMOptions {
  double switch_radius = 1.5;  ///< switch chart when |u| exceeds this
  FrameScheme scheme = FrameScheme::heun;
  bool reorthonormalize = true;
};

/// Start at the unit vector X0 (|X0| = 1 to 1e-12, else InputError), frame
/// rotated by `angle` from the coordinate-aligned orthonormal frame.
SphereFrameState sphere_bm_start(const Eigen::Vector3d& X0, double angle = 0.0);
/// One step (see the header comment).
void sphere_bm_step(SphereFrameState& s, double dW1, double dW2,
                    const SphereBMOptions& opt = SphereBMOptions());
/// The point of S² ⊂ R³.
Eigen::Vector3d sphere_bm_embed(const SphereFrameState& s);
/// Move the state to the other chart (u ↦ u/|u|², frame by the Jacobian).
void sphere_switch_chart(SphereFrameState& s);

/// Frame-bundle Brownian motion on the unit S² as a System: state
/// (u, vec e, pole) ∈ R⁷ in the stereographic chart of `pole` (±1, the same
/// metric formula in both charts); post_step re-orthonormalises (when
/// opt says so) and switches charts when |u| > 1.5, exactly as
/// sphere_bm_step.  This is the System that `nhdiff simulate sphere` runs
/// (mechanics::sphere_simulation) and claim e:SL checks.  Built by erase of
/// an Sde (AD correction and Jacobians included, so every scheme runs it).
System sphere_frame_system(const FrameSystemOptions& opt = {});
/// Start state at the unit vector X0 (InputError otherwise), frame rotated
/// by `angle` from the coordinate-aligned orthonormal frame.
VecX sphere_frame_state(const Eigen::Vector3d& X0, double angle = 0.0);
/// The point of S² ⊂ R³ of a sphere_frame_system state.
Eigen::Vector3d sphere_frame_embed(const VecX& x);

// ------------------------------------------------ the hyperbolic plane

/// Frame-bundle state on the upper half-plane model of H² (K = −1).
struct HyperbolicFrameState {
  FramePoint<2> x;
  bool stopped = false;  ///< a step left y > 0 (never expected; counted)
  double max_defect = 0;
};
HyperbolicFrameState hyperbolic_bm_start(const Eigen::Vector2d& q0, double angle = 0.0);
void hyperbolic_bm_step(HyperbolicFrameState& s, double dW1, double dW2,
                        FrameScheme scheme = FrameScheme::heun, bool reorthonormalize = true);
/// Frame-bundle Brownian motion on the half-plane H² as a System on
/// (q, vec e) ∈ R⁶ (frame_bundle_system of HyperbolicHalfPlane, stopped
/// when y ≤ 0).
System hyperbolic_frame_system(const FrameSystemOptions& opt = {});
/// Start state at q0 (y > 0, InputError otherwise), frame rotated by angle.
VecX hyperbolic_frame_state(const Eigen::Vector2d& q0, double angle = 0.0);
/// cosh of the hyperbolic distance between p and o in the half-plane.
double hyperbolic_cosh_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& o);

}  // namespace nhdiff::stochastic
