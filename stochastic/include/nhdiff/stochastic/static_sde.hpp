#pragma once
// Adapters of a model (model.hpp: the one model concept, SdeModel) onto
// the AD tools of sde.hpp (to_sde: stratonovich_correction, generator,
// measured_noise_class, …) and onto the type-erased System of the
// Scheme-based tools (to_system).  The concept itself, its optional members
// and the helpers (StateOf, coefficients_of, breakpoints_of) are in
// model.hpp; this header includes it, so code that included static_sde.hpp
// for StaticSde still compiles.
#include <concepts>
#include <string>
#include <utility>
#include <vector>

#include "nhdiff/stochastic/model.hpp"
#include "nhdiff/stochastic/noise_class.hpp"
#include "nhdiff/stochastic/sde.hpp"
#include "nhdiff/stochastic/simd.hpp"

namespace nhdiff::stochastic {

namespace detail {
/// Drift and noise of a model seen through the dynamic-size functor
/// signatures of Sde (sde.hpp).
template <SdeModel M>
struct StaticDrift {
  M m;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& x) const {
    const StateOf<M, S> xf = x;
    return m.drift(t, xf);
  }
};
template <SdeModel M>
struct StaticNoise {
  M m;
  template <class S>
  Mat<S> operator()(const S& t, const Vec<S>& x) const {
    const StateOf<M, S> xf = x;
    return m.noise(t, xf);
  }
};
}  // namespace detail

/// The model as a (dynamic-size, templated) Sde value, for the AD tools of
/// sde.hpp (stratonovich_correction, generator, measured_noise_class, …).
/// Its functors must then also take the AD scalars, with T = S.
template <SdeModel M>
Sde<detail::StaticDrift<M>, detail::StaticNoise<M>> to_sde(const M& m) {
  check_model_dims(m);
  auto s = make_sde(dim_of(m), noise_dim_of(m), M::noise_class, M::calculus,
                    detail::StaticDrift<M>{m}, detail::StaticNoise<M>{m});
  s.breakpoints = breakpoints_of(m);
  if constexpr (HasDomain<M>)
    s.in_domain = [m](double, const VecX& x) {
      const StateOf<M, double> xf = x;
      return static_cast<bool>(m.in_domain(xf));
    };
  return s;
}

/// The model as the type-erased System the schemes and run_ensemble take
/// (AD-derived members filled in by erase).  Weak2 = false skips the
/// weak-order-2 terms (third-order nested duals; slow to compile).
template <bool Weak2 = true, SdeModel M>
System to_system(const M& m, std::string name = "static-sde") {
  return erase<Weak2>(to_sde(m), std::move(name));
}

}  // namespace nhdiff::stochastic
