#pragma once
// Constrained Brownian motion of a G-Chaplygin system on Q as a Stratonovich
// SDE in the trivialising chart q = (x, f) (paper, Section 4, `sec:CBM`,
// generator `prop:Gamma-nh`; Chaplygin data as in chaplygin.hpp).
//
// Frame-free form.  Let (u_a), a = 1..m, be the Gram–Schmidt orthonormal
// frame of the reduced metric μ0 on the base and X_a = hl^A(u_a) its
// horizontal lift.  Since μ0 = Hᵀ μ H (sec2:mu0-isometry), (X_a) is a
// μ-orthonormal frame of D = ker A.  We take
//     δq = X_0(q) δt + Σ_a X_a(q) ∘ δW^a,
//     X_0 = −½ Σ_a Π ∇_{X_a} X_a          (∇ the Levi-Civita connection of μ).
//
// Why this drift.  For a vector field X, X(X f) = ∇²f(X, X) + df(∇_X X), so
// the Stratonovich generator is
//     L f = df(X_0) + ½ Σ_a ∇²f(X_a, X_a) + ½ Σ_a df(∇_{X_a} X_a).
// The constrained generator in its frame-free form
// (constrained_generator_hessian) is, for any μ-orthonormal basis (e_i) of
// T_qQ,  A f = ½ Σ_i [∇²f(Πe_i, Πe_i) + df((∇_{Πe_i}Π) e_i)].  Choose the
// basis (X_a) ∪ (an orthonormal basis of D^⊥): the D^⊥ vectors have Πe = 0
// and contribute nothing, and for the X_a, (∇_{X_a}Π) X_a =
// ∇_{X_a}(Π X_a) − Π ∇_{X_a} X_a = (I − Π) ∇_{X_a} X_a because Π X_a = X_a
// identically.  Hence A f = ½ Σ ∇²f(X_a, X_a) + ½ Σ df((I − Π)∇_{X_a}X_a),
// and L = A exactly when X_0 = −½ Σ Π ∇_{X_a} X_a.  (Its base part,
// Tπ X_0 = −½ Σ ∇^M_{u_a} u_a, is what turns ½Δ_{μ0} into ½Δ_{μ0} + ½ b of
// e:AM.)
//
// Everything is generic in the scalar, so erase() may differentiate the
// functors; μ0 and its frame are evaluated at q itself (not on a section),
// so no independence of f is assumed.
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/mechanics/chaplygin.hpp"
#include "nhdiff/mechanics/concepts.hpp"
#include "nhdiff/mechanics/simulation.hpp"
#include "nhdiff/mutation.hpp"
#include "nhdiff/stochastic/sde.hpp"

namespace nhdiff::mechanics {

/// Noise matrix of constrained Brownian motion: n×m, column a is
/// X_a(q) = hl^A_q(u_a), (u_a) the Gram–Schmidt frame of μ0(π(q)).
template <class S, class Sys>
Mat<S> constrained_brownian_noise(const Sys& sys, const Vec<S>& q) {
  using std::sqrt;
  Mat<S> H = horizontal_lift_matrix(sys, q);
  Mat<S> mu0 = H.transpose() * sys.template metric<S>(q) * H;
  const int m = static_cast<int>(mu0.rows());
  Mat<S> U = Mat<S>::Identity(m, m);
  for (int a = 0; a < m; ++a) {
    Vec<S> v = U.col(a);
    if (!NHDIFF_MUTANT("cbm_gram_schmidt_skipped"))  // only normalised, not orthogonalised
      for (int b = 0; b < a; ++b) {
        Vec<S> ub = U.col(b);
        v -= (v.dot(mu0 * ub)) * ub;
      }
    U.col(a) = v / sqrt(v.dot(mu0 * v));
  }
  return Mat<S>(H * U);
}

/// Stratonovich drift X_0(q) = −½ Σ_a Π ∇_{X_a} X_a (derivation above).
/// ∇_{X_a}X_a = (DX_a) X_a + Γ(X_a, X_a); the n partial derivatives of the
/// whole noise matrix are taken once (one dual evaluation each).
template <class S, class Sys>
Vec<S> constrained_brownian_drift(const Sys& sys, const Vec<S>& q) {
  const int n = sys.dim_q(), m = sys.dim_base();
  const Mat<S> X = constrained_brownian_noise(sys, q);
  const Tensor3<S> G = geometry::christoffel(SystemMetric<Sys>{sys}, q);
  Vec<S> nab = Vec<S>::Zero(n);
  for (int l = 0; l < n; ++l) {
    const Mat<S> dX =
        ad::partial_matrix([&](const auto& p) { return constrained_brownian_noise(sys, p); }, q, l);
    for (int a = 0; a < m; ++a) nab += dX.col(a) * X(l, a);
  }
  for (int a = 0; a < m; ++a) {
    const Vec<S> xa = X.col(a);
    nab += geometry::contract(G, xa, xa);
  }
  const S half(NHDIFF_MUTANT("cbm_drift_half") ? -1.0 : -0.5);
  return Vec<S>(half * (orthogonal_projection_D(sys, q) * nab));
}

template <class Sys>
struct ConstrainedBrownianDrift {
  Sys sys;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& q) const {
    (void)t;
    return constrained_brownian_drift(sys, q);
  }
};

template <class Sys>
struct ConstrainedBrownianNoise {
  Sys sys;
  template <class S>
  Mat<S> operator()(const S& t, const Vec<S>& q) const {
    (void)t;
    return constrained_brownian_noise(sys, q);
  }
};

/// Constrained Brownian motion of the Chaplygin system `sys` on Q as a
/// Stratonovich Sde (dim n, m noise fields, general noise: the X_a do not
/// commute when the curvature is non-zero).
template <class Sys>
stochastic::Sde<ConstrainedBrownianDrift<Sys>, ConstrainedBrownianNoise<Sys>>
constrained_brownian_sde(const Sys& sys) {
  static_assert(
      ChaplyginSystem<Sys>,
      "constrained_brownian_sde: Sys must model mechanics::ChaplyginSystem (concepts.hpp)");
  return stochastic::make_sde(sys.dim_q(), sys.dim_base(), stochastic::NoiseClass::general,
                              stochastic::Calculus::stratonovich,
                              ConstrainedBrownianDrift<Sys>{sys},
                              ConstrainedBrownianNoise<Sys>{sys});
}

/// Constrained Brownian motion of the Chaplygin system `sys` on Q as what
/// `simulate` runs: Stratonovich, default scheme euler-heun, start q0 = 0
/// with the entries named in `start` replaced (names = `coords`, the Q
/// coordinates), t_end = 1.  No weak2 terms (they would need third-order
/// nested duals through the horizontal lift); the weak2 scheme refuses it.
template <class Sys>
SimulationSpec constrained_brownian_simulation(const Sys& sys, const std::string& name,
                                               const std::vector<std::string>& coords,
                                               const ParamMap& start = {}) {
  SimulationSpec s;
  s.system = stochastic::erase<false>(constrained_brownian_sde(sys), name);
  s.x0 = apply_start(name, coords, VecX::Zero(sys.dim_q()), start);
  s.t_end = 1.0;
  s.coords = coords;
  s.start_coords = coords;
  s.start = s.x0;
  return s;
}

}  // namespace nhdiff::mechanics
