#pragma once
// A statically sized SDE: the description the batch engine compiles into
// vector kernels (batch_engine.hpp), and an adapter onto the type-erased
// System so that the existing schemes, ensembles and command line run the
// same description unchanged.  docs/sde.md explains the conventions.
//
// A type M models StaticSde when it has
//
//   static constexpr int dim;                    // state dimension
//   static constexpr int noise_dim;              // number of Brownian motions
//   static constexpr NoiseClass noise_class;     // declared (most specific) class
//   static constexpr Calculus calculus;          // how drift is to be read
//   template <class S, class T>
//   Eigen::Matrix<S, dim, 1> drift(const T& t, const Eigen::Matrix<S, dim, 1>& x) const;
//   template <class S, class T>
//   Eigen::Matrix<S, dim, noise_dim> noise(const T& t, const Eigen::Matrix<S, dim, 1>& x) const;
//
// and optionally
//
//   std::vector<double> breakpoints() const;     // jump times of the controls
//   template <class S> auto in_domain(const Eigen::Matrix<S, dim, 1>& x) const;   // mask
//   template <class S, class T>
//   Coefficients<M, S> coefficients(const T& t, const Eigen::Matrix<S, dim, 1>& x) const;
//
// `coefficients` returns drift and noise together, equal to the two
// separate calls; the batch engine prefers it, so that work the two share
// (sin θ, cos θ, a metric) is done once per stage.  Without it the engine
// calls drift and noise.
//
// S is the state scalar: double, ceres::Jet, nhdiff::ad::Dual, or the
// engine's SIMD batch (simd.hpp), one path per lane.  The engine calls with
// T = double; automatic differentiation in t (erase's weak-order-2 terms)
// calls with T = S.  The functors must not branch on state values (use
// nhdiff::simd::select); they may branch on t when T is double and must
// then still compile for T = S (comparisons of AD scalars give bool).
#include <concepts>
#include <string>
#include <utility>
#include <vector>

#include "nhdiff/stochastic/noise_class.hpp"
#include "nhdiff/stochastic/sde.hpp"
#include "nhdiff/stochastic/simd.hpp"

namespace nhdiff::stochastic {

/// Fixed-size state of a static SDE in scalar S.
template <class M, class S>
using StateOf = Eigen::Matrix<S, M::dim, 1>;
/// Fixed-size noise matrix (column i = X_i) of a static SDE in scalar S.
template <class M, class S>
using NoiseOf = Eigen::Matrix<S, M::dim, M::noise_dim>;

template <class M>
concept StaticSde =
    requires {
      { M::dim } -> std::convertible_to<int>;
      { M::noise_dim } -> std::convertible_to<int>;
      { M::noise_class } -> std::convertible_to<NoiseClass>;
      { M::calculus } -> std::convertible_to<Calculus>;
    } && (M::dim > 0) && (M::noise_dim > 0) &&
    requires(const M& m, double t, const StateOf<M, double>& x,
             const StateOf<M, simd::Batch>& xb) {
      { m.drift(t, x) } -> std::convertible_to<StateOf<M, double>>;
      { m.noise(t, x) } -> std::convertible_to<NoiseOf<M, double>>;
      { m.drift(t, xb) } -> std::convertible_to<StateOf<M, simd::Batch>>;
      { m.noise(t, xb) } -> std::convertible_to<NoiseOf<M, simd::Batch>>;
    };

/// Drift and noise at one point, as returned by the optional member
/// `coefficients`.
template <class M, class S>
struct Coefficients {
  StateOf<M, S> drift;
  NoiseOf<M, S> noise;
};

/// The optional members.
template <class M>
concept HasBreakpoints = requires(const M& m) {
  { m.breakpoints() } -> std::convertible_to<std::vector<double>>;
};
template <class M>
concept HasDomain = requires(const M& m, const StateOf<M, double>& x) {
  { m.in_domain(x) } -> std::convertible_to<bool>;
};

template <class M>
concept HasCoefficients = requires(const M& m, double t, const StateOf<M, simd::Batch>& xb) {
  { m.coefficients(t, xb) } -> std::convertible_to<Coefficients<M, simd::Batch>>;
};

/// Drift and noise at (t, x): the member `coefficients` when there is one,
/// otherwise the two calls.
template <StaticSde M, class S, class T>
inline Coefficients<M, S> coefficients_of(const M& m, const T& t, const StateOf<M, S>& x) {
  if constexpr (HasCoefficients<M>)
    return m.coefficients(t, x);
  else
    return {m.drift(t, x), m.noise(t, x)};
}

template <StaticSde M>
std::vector<double> breakpoints_of(const M& m) {
  if constexpr (HasBreakpoints<M>)
    return m.breakpoints();
  else
    return {};
}

namespace detail {
/// Drift and noise of a static SDE seen through the dynamic-size functor
/// signatures of Sde (sde.hpp).
template <StaticSde M>
struct StaticDrift {
  M m;
  template <class S>
  Vec<S> operator()(const S& t, const Vec<S>& x) const {
    const StateOf<M, S> xf = x;
    return m.drift(t, xf);
  }
};
template <StaticSde M>
struct StaticNoise {
  M m;
  template <class S>
  Mat<S> operator()(const S& t, const Vec<S>& x) const {
    const StateOf<M, S> xf = x;
    return m.noise(t, xf);
  }
};
}  // namespace detail

/// The static SDE as a (dynamic-size, templated) Sde value, for the AD tools
/// of sde.hpp (stratonovich_correction, generator, measured_noise_class, …).
template <StaticSde M>
Sde<detail::StaticDrift<M>, detail::StaticNoise<M>> to_sde(const M& m) {
  auto s = make_sde(M::dim, M::noise_dim, M::noise_class, M::calculus, detail::StaticDrift<M>{m},
                    detail::StaticNoise<M>{m});
  s.breakpoints = breakpoints_of(m);
  if constexpr (HasDomain<M>)
    s.in_domain = [m](double, const VecX& x) {
      const StateOf<M, double> xf = x;
      return static_cast<bool>(m.in_domain(xf));
    };
  return s;
}

/// The static SDE as the type-erased System the schemes and run_ensemble
/// take (AD-derived members filled in by erase).  Weak2 = false skips the
/// weak-order-2 terms (third-order nested duals; slow to compile).
template <bool Weak2 = true, StaticSde M>
System to_system(const M& m, std::string name = "static-sde") {
  return erase<Weak2>(to_sde(m), std::move(name));
}

}  // namespace nhdiff::stochastic
