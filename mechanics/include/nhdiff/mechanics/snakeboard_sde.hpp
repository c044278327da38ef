#pragma once
// The stochastic snakeboard of Section 5.3 as SDEs for the engine.
//
//  * Γ^u (e:sb_gamma_u): δΓ = hl_Γ(U(t)) δt + σ Σ_a u_a(Γ) δW^a, with the
//    printed orthonormal frame of D in its smooth form (u1, u2, ũ3 =
//    sign(cos φ) u3; snakeboard_frame_smooth; claim e:sb_cbm checks that the
//    printed frame is orthonormal, spans D and has Π∇_{u_a}u_a = 0, so that
//    constrained Brownian motion needs no drift in it) and the lift in the
//    matching smooth closed form.  Claims e:XIto and e:E[g] check these
//    closed forms against the generic connection of nh_symmetry.hpp.
//  * The joint state used for e:Z and the report (dimension 19):
//      x[0..4]   Γ^u,
//      x[5..9]   X^h: δX^h = hl_{X^h}(U) δt + σ (u1 δW¹ + u2 δW²)(X^h),
//      x[10..15] the top two rows of Ĝ = E[g^X_t | X], the mean
//                reconstruction of prop:mean-re along this path of X^h:
//                Ĝ' = Ĝ M(t, X^h), M = A(hl U) + ½ Σ_a (σ A(u_a))^ ²
//                (A the connection form, ^ the hat map of SE(2); Ĝ is an
//                affine 3×3 matrix, not necessarily in SE(2)),
//      x[16..18] (a, b, γ) of the printed ODE e:E[g] (for the power of the
//                check against the print).
//    Γ^u and X^h share W¹ and W², so φ and ψ agree (to rounding) and
//    Γ^u_t = g_t · X^h_t holds pathwise in the limit h → 0 (common random
//    numbers: Γ − Z has only the W³ fluctuations).
//  The singular set cos φ = 0 (D drops rank, the printed u3 jumps): paths
//  are stopped at |cos φ| < delta (in_domain) and ensembles report
//  P(τ ≤ t); with delta = 0 they cross it on the smooth frame.
#include <cmath>

#include "nhdiff/geometry/lie_group.hpp"
#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/mechanics/nh_symmetry.hpp"
#include "nhdiff/mechanics/systems/snakeboard.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/stochastic/sde.hpp"
#include "nhdiff/stochastic/static_sde.hpp"

namespace nhdiff::mechanics {

/// M(t, h) = A_h(hl_h U(t)) + ½ Σ_a (σ A_h(u_a(h)))^ ² (3×3, last row 0):
/// the generator of the mean reconstruction ODE c' = c M (prop:mean-re) for
/// the snakeboard, at the horizontal point h.
template <class S>
Mat<S> snakeboard_mean_generator(const SnakeboardParams& p, const S& t, const Vec<S>& h) {
  SnakeboardSystem sys{p};
  geometry::lie::SE2 G;
  Mat<S> A = nh_connection_matrix<S>(sys, h);
  Mat<S> U = snakeboard_frame_printed(p, h);
  Vec<S> v0 = nh_horizontal_lift<S>(sys, h, snakeboard_gait_velocity(p, t));
  Mat<S> M = G.template hat<S>(Vec<S>(A * v0));
  for (int a = 0; a < 3; ++a) {
    Mat<S> X = G.template hat<S>(Vec<S>(p.sigma * (A * Vec<S>(U.col(a)))));
    M += 0.5 * X * X;
  }
  return M;
}

/// The same generator in the smooth closed form used by the SDEs: with ũ3 of
/// snakeboard_frame_smooth and ξ = A(ũ3) = (ũ3^x + ũ3^θ y, ũ3^y − ũ3^θ x,
/// ũ3^θ) (the vertical vector ũ3 as (E_i)_Q-combination), A(hl U) = A(u1) =
/// A(u2) = 0, so M = ½σ² ξ^². Equal to snakeboard_mean_generator off the
/// singular set (tests), defined on it.
template <class S>
Mat<S> snakeboard_mean_generator_smooth(const SnakeboardParams& p, const Vec<S>& h) {
  Mat<S> U = snakeboard_frame_smooth(p, h);
  Vec<S> xi(3);
  xi(0) = U(2, 2) + U(4, 2) * h(3);
  xi(1) = U(3, 2) - U(4, 2) * h(2);
  xi(2) = U(4, 2);
  geometry::lie::SE2 G;
  Mat<S> X = G.template hat<S>(xi);
  // lazyProduct: coefficient-wise, valid for every scalar (Eigen's GEMV path
  // compares scalars, which a SIMD batch cannot do).
  return Mat<S>((0.5 * p.sigma * p.sigma) * X.lazyProduct(X));
}

/// The printed right-hand side of e:E[g] for (a_t, b_t, γ_t) at the
/// horizontal point h.  `literal` evaluates the second row's b(φ_t, ψ_t) as
/// printed (b at θ := ψ); otherwise b(φ_t, θ_t) as in the first row.
template <class S>
Vec<S> snakeboard_mean_printed_rhs(const SnakeboardParams& p, const Vec<S>& h, const Vec<S>& abg,
                                   bool literal = false) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  Vec<S> s = snakeboard_s(p, h);
  Vec<S> hl = h;
  hl(4) = h(1);
  const S b2 = literal ? S(snakeboard_s(p, hl)(3)) : s(3);
  const S a = s(2), b = s(3), c = s(4);
  const S eps = p.m * (a * a + b * b) + p.K() * c * c;
  const S k = p.sigma * p.sigma * c / (2.0 * sqrt(eps));
  const S x = h(2), y = h(3), g = abg(2);
  Vec<S> out(3);
  out(0) = k * (-(a + y * c) * sin(g) - (b - x * c) * cos(g));
  out(1) = k * ((a + y * c) * cos(g) - (b2 - x * c) * sin(g));
  out(2) = S(0.0);
  return out;
}

/// Drift and noise of Γ^u (dimension 5, three noises, Stratonovich).
struct SnakeboardGammaDrift {
  SnakeboardParams p;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& q) const {
    return snakeboard_lift_smooth<S>(p, q, snakeboard_gait_velocity(p, t));
  }
};
struct SnakeboardGammaNoise {
  SnakeboardParams p;
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& q) const {
    return Mat<S>(p.sigma * snakeboard_frame_smooth(p, q));
  }
};

inline constexpr int kSnakeboardJointDim = 19;

struct SnakeboardJointDrift {
  SnakeboardParams p;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& x) const {
    Vec<S> U = snakeboard_gait_velocity(p, t);
    Vec<S> q = x.head(5), h = x.segment(5, 5);
    Vec<S> out = Vec<S>::Zero(kSnakeboardJointDim);
    out.head(5) = snakeboard_lift_smooth<S>(p, q, U);
    out.segment(5, 5) = snakeboard_lift_smooth<S>(p, h, U);
    Mat<S> G = Mat<S>::Identity(3, 3);
    for (int j = 0; j < 3; ++j) {
      G(0, j) = x(10 + j);
      G(1, j) = x(13 + j);
    }
    Mat<S> dG = G.lazyProduct(snakeboard_mean_generator_smooth(p, h));
    for (int j = 0; j < 3; ++j) {
      out(10 + j) = dG(0, j);
      out(13 + j) = dG(1, j);
    }
    out.tail(3) = snakeboard_mean_printed_rhs(p, h, Vec<S>(x.tail(3)));
    return out;
  }
};
struct SnakeboardJointNoise {
  SnakeboardParams p;
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& x) const {
    Mat<S> B = Mat<S>::Zero(kSnakeboardJointDim, 3);
    B.topRows(5) = p.sigma * snakeboard_frame_smooth(p, Vec<S>(x.head(5)));
    Mat<S> Uh = snakeboard_frame_smooth(p, Vec<S>(x.segment(5, 5)));
    B.block(5, 0, 5, 2) = p.sigma * Uh.leftCols(2);
    return B;
  }
};

/// The paper's naive scheme's equations (for the blow-up study): state
/// (X^h (5), a, b, γ), the PRINTED Itô equation e:XIto (σ² c³/(2ηε²) ∂θa
/// without Jψ²) and the PRINTED ODE e:E[g], to be run by Euler–Maruyama;
/// Z = (a, b, γ)·X^h by the SE(2) action.
struct SnakeboardPrintedDrift {
  SnakeboardParams p;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& x) const {
    Vec<S> h = x.head(5);
    Vec<S> s = snakeboard_s(p, h);
    const S a = s(2), b = s(3), c = s(4);
    const S eps = p.m * (a * a + b * b) + p.K() * c * c;
    const S eta = p.Jpsi * (1.0 - p.Jpsi * c * c / eps);
    // a = −2r cos²φ cos θ, b = −2r cos²φ sin θ, so ∂θa = 2r cos²φ sin θ, ∂θb = −2r cos²φ cos θ.
    using std::cos;
    using std::sin;
    const S dth_a = 2.0 * p.r * cos(h(0)) * cos(h(0)) * sin(h(4));
    const S dth_b = -2.0 * p.r * cos(h(0)) * cos(h(0)) * cos(h(4));
    Vec<S> U = snakeboard_gait_velocity(p, t);
    const S coef = p.sigma * p.sigma * c * c * c / (2.0 * eta * eps * eps);
    Vec<S> d(8);
    d(0) = U(0);
    d(1) = U(1);
    d(2) = -p.Jpsi * a * c / eps * U(1) + coef * dth_a;
    d(3) = -p.Jpsi * b * c / eps * U(1) + coef * dth_b;
    d(4) = -p.Jpsi * c * c / eps * U(1);
    d.tail(3) = snakeboard_mean_printed_rhs(p, h, Vec<S>(x.tail(3)));
    return d;
  }
};
struct SnakeboardPrintedNoise {
  SnakeboardParams p;
  template <class S>
  Mat<S> operator()(const S&, const Vec<S>& x) const {
    Mat<S> B = Mat<S>::Zero(8, 2);
    B.topRows(5) = p.sigma * snakeboard_frame_printed(p, Vec<S>(x.head(5))).leftCols(2);
    return B;
  }
};
/// The erased Itô system of the printed equations, with no stopping (the
/// paper's scheme does not stop at the singular set).
stochastic::System snakeboard_printed_naive_system(const SnakeboardParams& p);

/// The start of the joint state for Γ^u_0 = X^h_0 = q0, Ĝ_0 = e, (a, b, γ) = 0.
inline VecX snakeboard_joint_start(const VecX& q0) {
  VecX x = VecX::Zero(kSnakeboardJointDim);
  x.head(5) = q0;
  x.segment(5, 5) = q0;
  x(10) = 1.0;
  x(14) = 1.0;
  return x;
}

/// The joint state as a StaticSde (stochastic/static_sde.hpp) for the batch
/// engine: the same functors SnakeboardJointDrift / SnakeboardJointNoise,
/// evaluated on a dynamic-size copy of the state in the lane scalar S (so
/// the batch kernels and the erased system compute one formula), stopped
/// at |cos φ| < p.delta like snakeboard_joint_system.
struct SnakeboardJointSde {
  static constexpr bool batch_flatten = false;  // dynamic-size functors: see batch_engine.hpp
  static constexpr int dim = kSnakeboardJointDim;
  static constexpr int noise_dim = 3;
  static constexpr stochastic::NoiseClass noise_class = stochastic::NoiseClass::general;
  static constexpr stochastic::Calculus calculus = stochastic::Calculus::stratonovich;
  SnakeboardParams p;
  template <class S, class T>
  Eigen::Matrix<S, dim, 1> drift(const T& t, const Eigen::Matrix<S, dim, 1>& x) const {
    const Vec<S> xv = x;
    return SnakeboardJointDrift{p}(S(t), xv);
  }
  template <class S, class T>
  Eigen::Matrix<S, dim, noise_dim> noise(const T& t, const Eigen::Matrix<S, dim, 1>& x) const {
    const Vec<S> xv = x;
    return SnakeboardJointNoise{p}(S(t), xv);
  }
  template <class S>
  auto in_domain(const Eigen::Matrix<S, dim, 1>& x) const {
    using std::abs;
    using std::cos;
    return abs(cos(x(0))) >= S(p.delta);
  }
};

/// Γ^u as a StaticSde (the functors of snakeboard_gamma_system on a
/// dynamic-size copy of the state, stopped at |cos φ| < p.delta), for
/// `nhdiff simulate snakeboard` on the batch engine.
struct SnakeboardGammaSde {
  static constexpr bool batch_flatten = false;  // dynamic-size functors: see batch_engine.hpp
  static constexpr int dim = 5;
  static constexpr int noise_dim = 3;
  static constexpr stochastic::NoiseClass noise_class = stochastic::NoiseClass::general;
  static constexpr stochastic::Calculus calculus = stochastic::Calculus::stratonovich;
  SnakeboardParams p;
  template <class S, class T>
  Eigen::Matrix<S, 5, 1> drift(const T& t, const Eigen::Matrix<S, 5, 1>& q) const {
    const Vec<S> qv = q;
    return SnakeboardGammaDrift{p}(S(t), qv);
  }
  template <class S, class T>
  Eigen::Matrix<S, 5, 3> noise(const T& t, const Eigen::Matrix<S, 5, 1>& q) const {
    const Vec<S> qv = q;
    return SnakeboardGammaNoise{p}(S(t), qv);
  }
  template <class S>
  auto in_domain(const Eigen::Matrix<S, 5, 1>& q) const {
    using std::abs;
    using std::cos;
    return abs(cos(q(0))) >= S(p.delta);
  }
};

/// Ensemble of Γ^u on the batch engine with the named batch scheme
/// (mechanics/src/snakeboard_batch.cpp).
stochastic::EnsembleResult snakeboard_gamma_batch_run(const SnakeboardParams& p, const VecX& q0,
                                                      const stochastic::EnsembleOptions& o,
                                                      const std::string& scheme);

/// The same at two step sizes on one Brownian path (SimulationSpec::batch_pair).
stochastic::EnsembleResult snakeboard_gamma_batch_pair(const SnakeboardParams& p, const VecX& q0,
                                                       const stochastic::EnsembleOptions& o,
                                                       const std::string& scheme, int coarsen,
                                                       const stochastic::CoupledObserve& observe,
                                                       int observe_dim);

/// Ensemble of the joint state on the batch engine (Euler–Heun;
/// mechanics/src/snakeboard_batch.cpp), from x0 (snakeboard_joint_start).
stochastic::EnsembleResult snakeboard_joint_batch_run(const SnakeboardParams& p, const VecX& x0,
                                                      const stochastic::EnsembleOptions& o);

/// The joint state at two step sizes on one Brownian path (batch engine,
/// run_batch_coupled): a fine Euler–Heun member on the grid of o.steps and a
/// coarsen-2 member, both from x0; `observe(t, {fine, coarse}, {}, y)` is
/// called per path and output time (o.observe must be unset).  Output times
/// must fall on the coarse grid (InputError otherwise).
stochastic::EnsembleResult snakeboard_joint_batch_pair(const SnakeboardParams& p, const VecX& x0,
                                                       const stochastic::EnsembleOptions& o,
                                                       const stochastic::CoupledObserve& observe,
                                                       int observe_dim);

/// Type-erased systems (mechanics/src/snakeboard_sde.cpp; one TU so the AD
/// instantiations compile once).  Both stop a path at |cos φ| < p.delta.
stochastic::System snakeboard_gamma_system(const SnakeboardParams& p);
stochastic::System snakeboard_joint_system(const SnakeboardParams& p);
/// The paper's start q0 = (0, 0, 0, 0, 0.5).
VecX snakeboard_default_start();

}  // namespace nhdiff::mechanics
