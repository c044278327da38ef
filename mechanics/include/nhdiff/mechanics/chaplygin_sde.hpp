#pragma once
// The diffusions of a G-Chaplygin system (Sections 3–5) as templated
// stochastic::Sde values, beside constrained Brownian motion on Q
// (constrained_brownian.hpp):
//
//   chaplygin_diffusion_sde(sys)       the Chaplygin diffusion on M = Q/G of
//       thm:chap-diff, generator ½Δ^{μ0} + ½b.  Stratonovich form with the
//       μ0-Gram–Schmidt frame (u_a) as noise: Σ_a u_a u_a f = Δ^{μ0} f +
//       (Σ_a ∇^{μ0}_{u_a} u_a) f, so the drift is ½b − ½Σ_a ∇^{μ0}_{u_a}u_a.
//       b is μ0⁻¹β with β of e:beta2 (lem:b; ReducedDrift::from_beta, the
//       default) or the convention-free drift of e:AM
//       (ReducedDrift::convention_free).
//   horizontal_lift_sde(sys, base)     the horizontal lift to Q of a
//       Stratonovich SDE on M: δq = hl(X_0) δt + Σ_a hl(X_a) ∘ δW^a.  Its
//       solution projects to the base process and is tangent to H = D
//       (Chaplygin), so the split of Section 3 — base process, then the
//       fibre reconstructed along the horizontal lift — is this Sde.  The
//       lift of the Chaplygin diffusion is constrained Brownian motion on Q
//       (thm:chap-diff read on Q; the tests compare the drifts at random
//       points, b from β against −½ΣΠ∇_{X_a}X_a).
//   controlled_constrained_brownian_sde(sys, u)   constrained Brownian
//       motion with a deterministic base control u(t) ∈ R^m added as its
//       horizontal lift hl(u(t)) (the controls of Section 5).
//
// All functors are templated on the state scalar (AD, Milstein's Jacobians)
// and use only the library's scalar-generic linear algebra.
#include <utility>
#include <vector>

#include "nhdiff/geometry/linalg.hpp"
#include "nhdiff/geometry/metric.hpp"
#include "nhdiff/mechanics/chaplygin.hpp"
#include "nhdiff/mechanics/concepts.hpp"
#include "nhdiff/mechanics/constrained_brownian.hpp"
#include "nhdiff/stochastic/sde.hpp"

namespace nhdiff::mechanics {

enum class ReducedDrift { from_beta, convention_free };

/// b on M at x: μ0⁻¹β (lem:b) or the convention-free drift (e:AM).
template <class S, class Sys>
Vec<S> reduced_drift(const Sys& sys, const VecX& f0, const Vec<S>& x, ReducedDrift form) {
  if (form == ReducedDrift::convention_free) return drift_convention_free(sys, f0, x);
  ReducedMetric<Sys> g0{sys, f0};
  return Vec<S>(linalg::spd_solve(g0(x), beta_form(sys, f0, x)));
}

template <class Sys>
struct ChaplyginDiffusionNoise {
  Sys sys;
  VecX f0;
  template <class S>
  Mat<S> operator()(const S& t, const Vec<S>& x) const {
    (void)t;
    return gram_schmidt_frame(ReducedMetric<Sys>{sys, f0}, x);
  }
};

template <class Sys>
struct ChaplyginDiffusionDrift {
  Sys sys;
  VecX f0;
  ReducedDrift form = ReducedDrift::from_beta;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& x) const {
    (void)t;
    const int m = sys.dim_base();
    ReducedMetric<Sys> g0{sys, f0};
    Vec<S> nab = Vec<S>::Zero(m);
    for (int a = 0; a < m; ++a) {
      auto ua = [&](const auto& y) {
        using T = detail::scalar_of<decltype(y)>;
        return Vec<T>(gram_schmidt_frame(g0, Vec<T>(y)).col(a));
      };
      nab += geometry::covariant_derivative(g0, ua, ua, x);
    }
    return Vec<S>(S(0.5) * (reduced_drift(sys, f0, x, form) - nab));
  }
};

/// The Chaplygin diffusion on M (generator ½Δ^{μ0} + ½b), Stratonovich, dim
/// and noise dimension dim_base(); f0 = the fibre point at which μ0 and b
/// are evaluated (both are G-invariant; default 0).
template <class Sys>
stochastic::Sde<ChaplyginDiffusionDrift<Sys>, ChaplyginDiffusionNoise<Sys>> chaplygin_diffusion_sde(
    const Sys& sys, ReducedDrift form = ReducedDrift::from_beta, VecX f0 = VecX()) {
  static_assert(
      ChaplyginSystem<Sys>,
      "chaplygin_diffusion_sde: Sys must model mechanics::ChaplyginSystem (concepts.hpp)");
  if (f0.size() == 0) f0 = VecX::Zero(sys.dim_group());
  if (f0.size() != sys.dim_group())
    throw InputError("chaplygin_diffusion_sde: the fibre point f0 must have dim_group() entries");
  return stochastic::make_sde(sys.dim_base(), sys.dim_base(), stochastic::NoiseClass::general,
                              stochastic::Calculus::stratonovich,
                              ChaplyginDiffusionDrift<Sys>{sys, f0, form},
                              ChaplyginDiffusionNoise<Sys>{sys, f0});
}

template <class Sys, class F>
struct HorizontalLiftOf {
  Sys sys;
  F base;  ///< (t, x) ↦ vector (drift) or matrix (noise) on M
  template <class S>
  auto operator()(const S& t, const Vec<S>& q) const {
    const Vec<S> x = q.head(sys.dim_base());
    using R = std::decay_t<decltype(base(t, x))>;
    return R(horizontal_lift_matrix(sys, q) * base(t, x));
  }
};

/// Horizontal lift to Q of a Stratonovich SDE on M (see the header).  The
/// base SDE's breakpoints carry over; its domain is tested on π(q).
template <class Sys, class D, class N>
stochastic::Sde<HorizontalLiftOf<Sys, D>, HorizontalLiftOf<Sys, N>> horizontal_lift_sde(
    const Sys& sys, const stochastic::Sde<D, N>& base) {
  static_assert(ChaplyginSystem<Sys>,
                "horizontal_lift_sde: Sys must model mechanics::ChaplyginSystem (concepts.hpp)");
  if (base.calculus != stochastic::Calculus::stratonovich)
    throw InputError(
        "horizontal_lift_sde: the base SDE must be Stratonovich (an Itô equation is not lifted by "
        "lifting its fields; convert it first)");
  if (base.dim != sys.dim_base())
    throw InputError("horizontal_lift_sde: the base SDE has dimension " + std::to_string(base.dim) +
                     ", the base of the system " + std::to_string(sys.dim_base()));
  auto s = stochastic::make_sde(sys.dim_q(), base.noise_dim, stochastic::NoiseClass::general,
                                stochastic::Calculus::stratonovich,
                                HorizontalLiftOf<Sys, D>{sys, base.drift},
                                HorizontalLiftOf<Sys, N>{sys, base.noise});
  s.breakpoints = base.breakpoints;
  if (base.in_domain) {
    const int m = sys.dim_base();
    s.in_domain = [dom = base.in_domain, m](double t, const VecX& q) {
      return dom(t, VecX(q.head(m)));
    };
  }
  return s;
}

template <class Sys, class Control>
struct ControlledBrownianDrift {
  Sys sys;
  Control u;  ///< S ↦ Vec<S> of length dim_base(): the base velocity at time t
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& q) const {
    return Vec<S>(constrained_brownian_drift(sys, q) + horizontal_lift_matrix(sys, q) * u(t));
  }
};

/// Constrained Brownian motion plus the horizontal lift of a deterministic
/// base control u(t) (a generic callable S ↦ Vec<S>, templated so that AD in
/// t works); list the jump times of u in `breakpoints`.
template <class Sys, class Control>
stochastic::Sde<ControlledBrownianDrift<Sys, Control>, ConstrainedBrownianNoise<Sys>>
controlled_constrained_brownian_sde(const Sys& sys, Control u,
                                    std::vector<double> breakpoints = {}) {
  static_assert(ChaplyginSystem<Sys>,
                "controlled_constrained_brownian_sde: Sys must model mechanics::ChaplyginSystem");
  auto s = stochastic::make_sde(sys.dim_q(), sys.dim_base(), stochastic::NoiseClass::general,
                                stochastic::Calculus::stratonovich,
                                ControlledBrownianDrift<Sys, Control>{sys, std::move(u)},
                                ConstrainedBrownianNoise<Sys>{sys});
  s.breakpoints = std::move(breakpoints);
  return s;
}

}  // namespace nhdiff::mechanics
