#pragma once
// The one model concept of the stochastic layer: an SDE written once, as a
// type with templated drift and noise, that every tool of nhdiff takes —
// the batch engine (batch_engine.hpp) and its kernels (batch_schemes.hpp),
// the AD analysis of sde.hpp through to_sde (static_sde.hpp), the
// Scheme-based order studies through kernel_scheme.  docs/sde.md explains
// the conventions and how the older descriptions map onto this one.
//
// A type M models SdeModel when it has
//
//   static constexpr int dim;                 // state dimension, or Eigen::Dynamic
//   static constexpr int noise_dim;           // Brownian motions, or Eigen::Dynamic
//   static constexpr NoiseClass noise_class;  // declared (most specific) class
//   static constexpr Calculus calculus;       // how the drift is to be read
//   template <class S, class T>
//   StateOf<M, S> drift(const T& t, const StateOf<M, S>& x) const;
//   template <class S, class T>
//   NoiseOf<M, S> noise(const T& t, const StateOf<M, S>& x) const;  // column i = X_i
//
// callable at least with S = double, and, where a dimension is Dynamic,
//
//   int runtime_dim() const;                  // when dim == Eigen::Dynamic
//   int runtime_noise_dim() const;            // when noise_dim == Eigen::Dynamic
//
// The class and the calculus are compile-time constants because they choose
// code in the kernels (the number of dual passes of the calculus
// conversion, the combined stages of srk15 and weak2); the dimensions may
// be runtime values, at the cost of heap-allocated intermediates (measured
// in bench/bench_engine).  Optional members, detected by the concepts
// below and used wherever present:
//
//   std::vector<double> breakpoints() const;  // jump times of controls; grids contain them
//   template <class S> auto in_domain(const StateOf<M, S>& x) const;   // bool or lane mask
//   template <class S, class T>
//   Coefficients<M, S> coefficients(const T& t, const StateOf<M, S>& x) const;  // both at once
//   static constexpr bool batch_flatten = false;   // opt out of the flattened block loop
//   static constexpr bool simd_lanes = false;      // functors for scalars only
//
// Scalars.  S is the state scalar: double, the AD duals (nhdiff::ad::Dual,
// ceres::Jet), or the engine's SIMD batch simd::Batch (one path per lane).
// A model callable with simd::Batch (BatchSdeModel) runs on SIMD lanes; one
// that is not (it needs a pivoting decomposition, say; it declares
// simd_lanes = false) runs on the same engine one path at a time
// (lane_scalar_t<M> = double).  T is double in
// the engine and S under AD in t (the weak-order-2 Taylor terms of erase).
// The functors must not branch on state values (simd::select instead); they
// may branch on t.
#include <Eigen/Core>
#include <concepts>
#include <string>
#include <type_traits>
#include <vector>

#include "nhdiff/geometry/types.hpp"
#include "nhdiff/stochastic/noise_class.hpp"
#include "nhdiff/stochastic/simd.hpp"

namespace nhdiff::stochastic {

/// State of a model in scalar S (fixed size where M::dim is static).
template <class M, class S>
using StateOf = Eigen::Matrix<S, M::dim, 1>;
/// Noise matrix of a model in scalar S (column i = X_i).
template <class M, class S>
using NoiseOf = Eigen::Matrix<S, M::dim, M::noise_dim>;

namespace detail {
constexpr bool valid_model_dim(int d) { return d > 0 || d == Eigen::Dynamic; }
}  // namespace detail

/// The constants of a model, and the runtime dimensions where a dimension
/// is Eigen::Dynamic.
template <class M>
concept ModelConstants = requires {
  { M::dim } -> std::convertible_to<int>;
  { M::noise_dim } -> std::convertible_to<int>;
  { M::noise_class } -> std::convertible_to<NoiseClass>;
  { M::calculus } -> std::convertible_to<Calculus>;
}
&&detail::valid_model_dim(M::dim) && detail::valid_model_dim(M::noise_dim) &&
    (M::dim != Eigen::Dynamic ||
     requires(const M& m) {
       { m.runtime_dim() } -> std::convertible_to<int>;
     }) &&
    (M::noise_dim != Eigen::Dynamic || requires(const M& m) {
      { m.runtime_noise_dim() } -> std::convertible_to<int>;
    });

/// Drift and noise callable in scalar S with a double time.
template <class M, class S>
concept ModelCallableWith = requires(const M& m, double t, const StateOf<M, S>& x) {
  { m.drift(t, x) } -> std::convertible_to<StateOf<M, S>>;
  { m.noise(t, x) } -> std::convertible_to<NoiseOf<M, S>>;
};

/// The model concept (see the header comment).
template <class M>
concept SdeModel = ModelConstants<M> && ModelCallableWith<M, double>;

/// A model that declares `static constexpr bool simd_lanes = false;`: its
/// functors compile only for scalars (a pivoting decomposition, a branch on
/// a state value), which no requires-expression can see — Eigen's converting
/// constructors make a call with batch arguments look well-formed.
template <class M>
concept OptsOutOfLanes = requires {
  M::simd_lanes;
}
&&!M::simd_lanes;

/// A model whose functors also run on SIMD lanes.
template <class M>
concept BatchSdeModel = SdeModel<M> && !OptsOutOfLanes<M> && ModelCallableWith<M, simd::Batch>;

/// A model with static dimensions.
template <class M>
concept StaticDimsModel = SdeModel<M> &&(M::dim > 0) && (M::noise_dim > 0);

/// The name the batch engine's models had before SdeModel: static
/// dimensions and SIMD lanes.  Kept so that users' static_asserts compile.
template <class M>
concept StaticSde = BatchSdeModel<M> && StaticDimsModel<M>;

/// The lane scalar the engine runs a model on: the SIMD batch when the
/// model's functors take it, double (one path at a time) otherwise.
template <SdeModel M>
using lane_scalar_t = std::conditional_t<BatchSdeModel<M>, simd::Batch, double>;

/// State dimension (a constant expression for static dimensions).
template <SdeModel M>
constexpr int dim_of(const M& m) {
  if constexpr (M::dim == Eigen::Dynamic)
    return m.runtime_dim();
  else
    return (void)m, M::dim;
}
/// Number of Brownian motions.
template <SdeModel M>
constexpr int noise_dim_of(const M& m) {
  if constexpr (M::noise_dim == Eigen::Dynamic)
    return m.runtime_noise_dim();
  else
    return (void)m, M::noise_dim;
}

/// A state of the model's size (entries unset).
template <class S, SdeModel M>
StateOf<M, S> new_state(const M& m) {
  if constexpr (M::dim == Eigen::Dynamic)
    return StateOf<M, S>(dim_of(m));
  else
    return (void)m, StateOf<M, S>();
}
/// A noise matrix of the model's size (entries unset).
template <class S, SdeModel M>
NoiseOf<M, S> new_noise(const M& m) {
  if constexpr (M::dim == Eigen::Dynamic || M::noise_dim == Eigen::Dynamic)
    return NoiseOf<M, S>(dim_of(m), noise_dim_of(m));
  else
    return (void)m, NoiseOf<M, S>();
}

/// The largest number of Brownian motions a model with noise_dim ==
/// Eigen::Dynamic may have on the batch engine (the step's increments live
/// in fixed arrays on the stack; check_model_dims refuses more).
inline constexpr int kMaxDynamicNoiseDim = 16;
/// Capacity of the per-step increment arrays for model M.
template <class M>
inline constexpr int noise_capacity_v = M::noise_dim > 0 ? M::noise_dim : kMaxDynamicNoiseDim;

/// InputError unless the runtime dimensions are positive and (diagonal
/// noise) noise_dim == dim; with `batch_engine`, also within the engine's
/// capacity for runtime-sized noise.
template <SdeModel M>
void check_model_dims(const M& m, bool batch_engine = false) {
  const int d = dim_of(m), k = noise_dim_of(m);
  if (d < 1) throw InputError("model: state dimension " + std::to_string(d) + " must be ≥ 1");
  if (k < 1) throw InputError("model: noise dimension " + std::to_string(k) + " must be ≥ 1");
  if (batch_engine && k > noise_capacity_v<M>)
    throw InputError("model: noise dimension " + std::to_string(k) +
                     " exceeds the batch engine's " + std::to_string(noise_capacity_v<M>) +
                     " for runtime-sized noise");
  if (M::noise_class == NoiseClass::diagonal && k != d)
    throw InputError("model: diagonal noise needs noise_dim == dim (here " + std::to_string(k) +
                     " and " + std::to_string(d) + ")");
}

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
concept HasCoefficients = requires(const M& m, double t, const StateOf<M, double>& x) {
  { m.coefficients(t, x) } -> std::convertible_to<Coefficients<M, double>>;
};

/// Drift and noise at (t, x): the member `coefficients` when there is one,
/// otherwise the two calls.
template <SdeModel M, class S, class T>
inline Coefficients<M, S> coefficients_of(const M& m, const T& t, const StateOf<M, S>& x) {
  if constexpr (HasCoefficients<M>)
    return m.coefficients(t, x);
  else
    return {m.drift(t, x), m.noise(t, x)};
}

template <SdeModel M>
std::vector<double> breakpoints_of(const M& m) {
  if constexpr (HasBreakpoints<M>)
    return m.breakpoints();
  else
    return {};
}

}  // namespace nhdiff::stochastic
