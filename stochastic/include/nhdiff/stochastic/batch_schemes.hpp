#pragma once
// The step kernels of the batch engine (batch_engine.hpp), generic in the
// scalar S: double (the scalar reference) or a SIMD batch (one path per
// lane).  Every kernel is a plain function of (t, h, x, increments): no
// allocation, no type erasure, no autodiff tape.
//
//   scheme          converges to   noise classes               strong  weak
//   euler-maruyama  Itô            all                         0.5/1*  1
//   euler-heun      Stratonovich   all                         0.5/1** 1
//   milstein        Stratonovich   additive, scalar, diagonal, commutative  1  1
//   srk15           Itô            additive, scalar, diagonal  1.5     1.5
//   weak2           Itô            all                         —       2
//   euler-implicit  Itô            all (declared Itô, or additive)  0.5/1*  1
//   lie-euler       Stratonovich   group models (group_model.hpp)  0.5/1**  1
//   rkmk            Stratonovich   group models                0.5/1** 1
//   (* 1 for additive noise; ** 1 for commutative noise)
//
// Calculus conversion.  A scheme reads the drift in its own calculus.  When
// the system's calculus (M::calculus, a compile-time constant) differs, the
// drift is converted by the noise-induced drift c = ½ Σ_j (DX_j) X_j
// (Itô drift = Stratonovich drift + c), the directional derivatives taken
// by one forward dual (nhdiff::ad::Dual<S>) pass of the user's noise functor
// per direction, compiled once with the kernel:
//   additive          c = 0, no pass;
//   scalar            one pass along X_1;
//   diagonal          one pass along 1 = (1, …, 1): for X_j = β_j(t, x_j) e_j
//                     it returns β_j and ∂_j β_j, so DX_j X_j = β_j ∂_j β_j e_j
//                     and the noise itself come from the same pass;
//   commutative, general  k passes, along X_1, …, X_k.
// The functors must therefore compile for S = ad::Dual<S> as well (the
// convention of static_sde.hpp: no branching on state values).
//
// srk15 is Rößler's SRI method for diagonal noise (four stages, stochastic
// order 1.5; A. Rößler, SIAM J. Numer. Anal. 48 (2010) 922–952, the
// coefficients listed at srk15_step), written with matrix–vector products so
// that the same stages serve additive and scalar noise.  Its cost per step
// does not grow with the number of Brownian motions: three drift and four
// noise evaluations (plus the conversion passes).  Its weak order is 1.5
// as measured (this tableau does not meet the weak order-2 conditions; use
// weak2 for expectations).  It needs (ΔW_j, ΔZ_j),
// ΔZ_j = ∫ (W_j(s) − W_j(t)) ds, drawn as ΔZ = ½ h^{3/2} (ξ + η/√3).
//
// weak2 is the explicit (derivative-free) order 2.0 weak scheme of Platen
// (Kloeden & Platen 1992, §15.1; derived term by term at weak2_step) with
// three-point ΔŴ_j ∈ {0, ±√(3h)} (probabilities 2/3, 1/6, 1/6) and two-point
// V_{j1 j2} = ±h.  For additive, scalar and diagonal noise the supporting
// values of all Brownian motions are evaluated in one call (column j of the
// noise reads coordinate j only), so a step costs two drift and three noise
// evaluations; otherwise 1 + 4k noise evaluations.  The type-erased engine's
// srk15 (Platen's 1.5 scheme) and weak2 (the weak Itô–Taylor scheme with AD
// coefficients) are other members of the same orders; the batch kernels are
// checked for their own orders (stochastic/tests/test_batch_schemes.cpp).
//
// Steps whose stages lie at the end of the step evaluate the coefficients
// at nextafter(t + h, t) (their left limit there), as schemes.cpp does.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/mutation.hpp"
#include "nhdiff/stochastic/group_model.hpp"
#include "nhdiff/stochastic/lane_linalg.hpp"
#include "nhdiff/stochastic/model.hpp"

namespace nhdiff::ad {
/// sin and cos of a dual over a SIMD batch from one xsimd::sincos (one range
/// reduction instead of two; the generic Dual<T> overloads call sin and cos
/// separately).  More specialised than the generic templates, so ADL picks
/// them for the conversion passes of the batch kernels.
template <class A>
inline Dual<xsimd::batch<double, A>> sin(const Dual<xsimd::batch<double, A>>& x) {
  const auto sc = simd::sincos(x.a);
  return Dual<xsimd::batch<double, A>>(sc.first, sc.second * x.d);
}
template <class A>
inline Dual<xsimd::batch<double, A>> cos(const Dual<xsimd::batch<double, A>>& x) {
  const auto sc = simd::sincos(x.a);
  return Dual<xsimd::batch<double, A>>(sc.second, -sc.first * x.d);
}
}  // namespace nhdiff::ad

namespace nhdiff::stochastic {

enum class BatchScheme {
  automatic,
  euler_maruyama,
  euler_heun,
  milstein,
  srk15,
  weak2,
  euler_implicit,
  lie_euler,
  rkmk
};

inline std::string to_string(BatchScheme s) {
  switch (s) {
    case BatchScheme::automatic:
      return "automatic";
    case BatchScheme::euler_maruyama:
      return "euler-maruyama";
    case BatchScheme::euler_heun:
      return "euler-heun";
    case BatchScheme::milstein:
      return "milstein";
    case BatchScheme::srk15:
      return "srk15";
    case BatchScheme::weak2:
      return "weak2";
    case BatchScheme::euler_implicit:
      return "euler-implicit";
    case BatchScheme::lie_euler:
      return "lie-euler";
    case BatchScheme::rkmk:
      return "rkmk";
  }
  return "?";
}

/// "euler-maruyama" (em), "euler-heun" (heun), "milstein", "srk15",
/// "weak2", "euler-implicit", "lie-euler", "rkmk" (lie-heun), "automatic"
/// (auto); anything else is an InputError naming --scheme.
inline BatchScheme parse_batch_scheme(const std::string& n) {
  if (n == "euler-maruyama" || n == "em") return BatchScheme::euler_maruyama;
  if (n == "euler-heun" || n == "heun") return BatchScheme::euler_heun;
  if (n == "milstein") return BatchScheme::milstein;
  if (n == "srk15") return BatchScheme::srk15;
  if (n == "weak2") return BatchScheme::weak2;
  if (n == "euler-implicit") return BatchScheme::euler_implicit;
  if (n == "lie-euler") return BatchScheme::lie_euler;
  if (n == "rkmk" || n == "lie-heun") return BatchScheme::rkmk;
  if (n == "automatic" || n == "auto") return BatchScheme::automatic;
  throw InputError("--scheme " + n +
                   ": the batch engine runs euler-maruyama, euler-heun, milstein, srk15, weak2, "
                   "euler-implicit, lie-euler or "
                   "rkmk");
}

/// The calculus a (resolved) scheme converges to.
constexpr Calculus batch_scheme_calculus(BatchScheme s) {
  return s == BatchScheme::euler_heun || s == BatchScheme::milstein ||
                 s == BatchScheme::lie_euler || s == BatchScheme::rkmk
             ? Calculus::stratonovich
             : Calculus::ito;
}
/// Whether the scheme steps on a group (needs a GroupSdeModel).
constexpr bool batch_scheme_on_group(BatchScheme s) {
  return s == BatchScheme::lie_euler || s == BatchScheme::rkmk;
}

/// Standard normals drawn per path and step: k for the Euler schemes, 2k
/// for srk15 (ΔW and the area), k + k(k−1)/2 for weak2 (ΔŴ and V).
constexpr int batch_normals_per_step(BatchScheme s, int k) {
  return s == BatchScheme::srk15 ? 2 * k : s == BatchScheme::weak2 ? k + k * (k - 1) / 2 : k;
}
constexpr int batch_max_normals_per_step(int k) {
  return k + (k > k * (k - 1) / 2 ? k : k * (k - 1) / 2);
}

/// Φ⁻¹(5/6): a standard normal exceeds it with probability 1/6, so
/// √(3h)·(1[z > q] − 1[z < −q]) is the three-point variable of weak2.
inline constexpr double kThreePointQuantile = 0.9674215661017014;

// ---------------------------------------------------------------------------
// Calculus conversion
// ---------------------------------------------------------------------------

namespace detail {
/// Diagonal noise, one dual pass along 1 = (1, …, 1): for X_j = β_j(t, x_j) e_j
/// the pass returns β_j (value) and ∂_j β_j (derivative), so B and
/// c_j = ½ β_j ∂_j β_j come together, with no separate noise evaluation.
template <class S, SdeModel M>
inline void diagonal_noise_and_drift(const M& m, double t, const StateOf<M, S>& x, NoiseOf<M, S>& B,
                                     StateOf<M, S>& c) {
  static_assert(
      M::noise_dim == M::dim || M::dim == Eigen::Dynamic || M::noise_dim == Eigen::Dynamic,
      "a model declaring diagonal noise must have noise_dim == dim");  // runtime: check_model_dims
  using D = ad::Dual<S>;
  const int d = dim_of(m), k = noise_dim_of(m);
  StateOf<M, D> xd = new_state<D>(m);
  for (int i = 0; i < d; ++i) xd(i) = D(x(i), S(1.0));
  const NoiseOf<M, D> Bd = m.noise(t, xd);
  for (int i = 0; i < d; ++i) {
    for (int j = 0; j < k; ++j) B(i, j) = Bd(i, j).a;
    c(i) = 0.5 * Bd(i, i).a * Bd(i, i).d;
  }
}
}  // namespace detail

/// c = ½ Σ_j (DX_j) X_j at (t, x), given B = noise(t, x) (see the header
/// comment for the number of dual passes per noise class; diagonal noise
/// uses the pass along 1 of detail::diagonal_noise_and_drift).
template <class S, SdeModel M>
inline StateOf<M, S> noise_drift(const M& m, double t, const StateOf<M, S>& x,
                                 const NoiseOf<M, S>& B) {
  using D = ad::Dual<S>;
  const int d = dim_of(m), k = noise_dim_of(m);
  StateOf<M, S> c = new_state<S>(m);
  for (int i = 0; i < d; ++i) c(i) = S(0.0);
  if constexpr (M::noise_class == NoiseClass::additive) {
    return c;
  } else if constexpr (M::noise_class == NoiseClass::diagonal) {
    NoiseOf<M, S> Bv = new_noise<S>(m);
    detail::diagonal_noise_and_drift<S>(m, t, x, Bv, c);
    return c;
  } else if constexpr (M::noise_class == NoiseClass::scalar) {
    StateOf<M, D> xd = new_state<D>(m);
    for (int i = 0; i < d; ++i) xd(i) = D(x(i), B(i, 0));
    const NoiseOf<M, D> Bd = m.noise(t, xd);
    for (int i = 0; i < d; ++i) c(i) = 0.5 * Bd(i, 0).d;
    return c;
  } else {
    for (int j = 0; j < k; ++j) {
      StateOf<M, D> xd = new_state<D>(m);
      for (int i = 0; i < d; ++i) xd(i) = D(x(i), B(i, j));
      const NoiseOf<M, D> Bd = m.noise(t, xd);
      for (int i = 0; i < d; ++i) c(i) += 0.5 * Bd(i, j).d;
    }
    return c;
  }
}

/// Drift read in calculus `To` and the noise at (t, x).
template <Calculus To, class S, SdeModel M>
inline Coefficients<M, S> coefficients_in(const M& m, double t, const StateOf<M, S>& x) {
  if constexpr (To == M::calculus || M::noise_class == NoiseClass::additive) {
    return coefficients_of(m, t, x);
  } else {
    Coefficients<M, S> c;
    StateOf<M, S> nd = new_state<S>(m);
    if constexpr (M::noise_class == NoiseClass::diagonal) {
      c.drift = m.drift(t, x);
      c.noise = new_noise<S>(m);
      detail::diagonal_noise_and_drift<S>(m, t, x, c.noise, nd);
    } else {
      c = coefficients_of(m, t, x);
      nd = noise_drift<S>(m, t, x, c.noise);
    }
    const int d = dim_of(m);
    for (int i = 0; i < d; ++i)
      c.drift(i) = To == Calculus::ito ? c.drift(i) + nd(i) : c.drift(i) - nd(i);
    return c;
  }
}

/// The drift alone in calculus `To` (the noise only where the conversion needs it).
template <Calculus To, class S, SdeModel M>
inline StateOf<M, S> drift_in(const M& m, double t, const StateOf<M, S>& x) {
  if constexpr (To == M::calculus || M::noise_class == NoiseClass::additive)
    return m.drift(t, x);
  else
    return coefficients_in<To, S>(m, t, x).drift;
}

// ---------------------------------------------------------------------------
// Kernels: one step of one chunk (S = double: one path)
// ---------------------------------------------------------------------------

/// The times of one step, computed once per step for all chunks: t, h, √h
/// and t⁺ = nextafter(t + h, t), the end-of-step stage time.
struct StepTimes {
  double t, h, sh, te;
  StepTimes(double t_, double h_)
      : t(t_), h(h_), sh(std::sqrt(h_)), te(std::nextafter(t_ + h_, t_)) {}
};

/// x ← x + a(t, x) h + Σ_j X_j(t, x) ΔW^j, a the Itô drift.
template <class S, SdeModel M>
inline void euler_maruyama_step(const M& m, const StepTimes& st, StateOf<M, S>& x, const S* dW) {
  const double h = st.h;
  const int d = dim_of(m), k = noise_dim_of(m);
  const Coefficients<M, S> c = coefficients_in<Calculus::ito, S>(m, st.t, x);
  for (int i = 0; i < d; ++i) {
    S xi = x(i) + h * c.drift(i);
    for (int j = 0; j < k; ++j) xi += c.noise(i, j) * dW[j];
    x(i) = xi;
  }
}

/// Euler–Heun: predictor y = x + a h + B ΔW, then
/// x ← x + ½(a + a(t⁺, y)) h + ½(B + B(t⁺, y)) ΔW, a the Stratonovich drift,
/// t⁺ = nextafter(t + h, t).
template <class S, SdeModel M>
inline void euler_heun_step(const M& m, const StepTimes& st, StateOf<M, S>& x, const S* dW) {
  constexpr Calculus St = Calculus::stratonovich;
  const double h = st.h;
  const int d = dim_of(m), k = noise_dim_of(m);
  const Coefficients<M, S> c1 = coefficients_in<St, S>(m, st.t, x);
  StateOf<M, S> y = new_state<S>(m);
  for (int i = 0; i < d; ++i) {
    S yi = x(i) + h * c1.drift(i);
    for (int j = 0; j < k; ++j) yi += c1.noise(i, j) * dW[j];
    y(i) = yi;
  }
  const Coefficients<M, S> c2 = coefficients_in<St, S>(m, st.te, y);
  // mutant: Itô read as Stratonovich on lanes — no noise corrector (B(x) ΔW only)
  const double w2 = NHDIFF_MUTANT("batch_heun_ito_reading") ? 0.0 : 0.5;
  const double w1 = 1.0 - w2;
  for (int i = 0; i < d; ++i) {
    S xi = x(i) + (0.5 * h) * (c1.drift(i) + c2.drift(i));
    for (int j = 0; j < k; ++j) xi += (w1 * c1.noise(i, j) + w2 * c2.noise(i, j)) * dW[j];
    x(i) = xi;
  }
}

/// Milstein (Stratonovich, commutative noise):
///   x ← x + a h + B ΔW + ½ Σ_{j1, j2} (DX_{j2}) X_{j1} ΔW_{j1} ΔW_{j2},
/// a the Stratonovich drift.  The double sum is (D B)[v] ΔW with
/// v = B ΔW = Σ_{j1} X_{j1} ΔW_{j1}: one forward-dual pass of the noise
/// along v gives every column's derivative at once (none for additive
/// noise, where the scheme is Euler's).  Without Lévy areas this is order 1
/// only for commutative noise; resolve_scheme refuses general noise.
template <class S, SdeModel M>
inline void milstein_step(const M& m, const StepTimes& st, StateOf<M, S>& x, const S* dW) {
  const double h = st.h;
  const int d = dim_of(m), k = noise_dim_of(m);
  const Coefficients<M, S> c = coefficients_in<Calculus::stratonovich, S>(m, st.t, x);
  // mutant: the ½ of Milstein's double sum dropped
  const double half = NHDIFF_MUTANT("batch_milstein_half_dropped") ? 1.0 : 0.5;
  StateOf<M, S> v = new_state<S>(m);
  for (int i = 0; i < d; ++i) {
    S vi = c.noise(i, 0) * dW[0];
    for (int j = 1; j < k; ++j) vi += c.noise(i, j) * dW[j];
    v(i) = vi;
  }
  if constexpr (M::noise_class == NoiseClass::additive) {
    for (int i = 0; i < d; ++i) x(i) = x(i) + h * c.drift(i) + v(i);
  } else {
    using D = ad::Dual<S>;
    StateOf<M, D> xd = new_state<D>(m);
    for (int i = 0; i < d; ++i) xd(i) = D(x(i), v(i));
    const NoiseOf<M, D> Bd = m.noise(st.t, xd);
    for (int i = 0; i < d; ++i) {
      S q = Bd(i, 0).d * dW[0];
      for (int j = 1; j < k; ++j) q += Bd(i, j).d * dW[j];
      x(i) = x(i) + h * c.drift(i) + v(i) + half * q;
    }
  }
}

namespace detail {
/// out(i) = Σ_j B(i, j) w[j].
template <class S, SdeModel M>
inline StateOf<M, S> noise_times(const M& m, const NoiseOf<M, S>& B, const S* w) {
  const int d = dim_of(m), k = noise_dim_of(m);
  StateOf<M, S> out = new_state<S>(m);
  for (int i = 0; i < d; ++i) {
    S v = B(i, 0) * w[0];
    for (int j = 1; j < k; ++j) v += B(i, j) * w[j];
    out(i) = v;
  }
  return out;
}
/// out(i) = Σ_j B(i, j) (the sum of the noise fields).
template <class S, SdeModel M>
inline StateOf<M, S> noise_sum(const M& m, const NoiseOf<M, S>& B) {
  const int d = dim_of(m), k = noise_dim_of(m);
  StateOf<M, S> out = new_state<S>(m);
  for (int i = 0; i < d; ++i) {
    S v = B(i, 0);
    for (int j = 1; j < k; ++j) v += B(i, j);
    out(i) = v;
  }
  return out;
}
}  // namespace detail

/// srk15: Rößler's SRI method for diagonal noise (Itô), for additive, scalar
/// and diagonal noise.  With I_j = ΔW_j, I_jj = (ΔW_j² − h)/2,
/// I_j0 = ΔZ_j, I_jjj = (ΔW_j³ − 3hΔW_j)/6, a the Itô drift, B the noise
/// and 1 = (1, …, 1):
///   stage 1: H⁰₁ = H¹₁ = x                                  f₁ = a(t, x),          g₁ = B(t, x)
///   stage 2: H⁰₂ = x + h f₁,  H¹₂ = x + ¼h f₁ − ½√h g₁1          f₂ = a(t + h, H⁰₂),   g₂ = B(t +
///   ¼h, H¹₂) stage 3: H⁰₃ = x + ¼h(f₁ + f₂) + (g₁ + ½g₂) I₀/h,
///            H¹₃ = x + h f₁ + √h g₁1                        f₃ = a(t + ½h, H⁰₃),  g₃ = B(t + h,
///            H¹₃)
///   stage 4: H¹₄ = x + ¼h f₃ + √h (2g₁ − g₂ + ½g₃)1          g₄ = B(t + ¼h, H¹₄)
///   x ← x + h(f₁/6 + f₂/6 + 2f₃/3) + Σ_s g_s w_s,
///   w_s = β¹_s I + β²_s I_jj/√h + β³_s I₀/h + β⁴_s I_jjj/h (componentwise in j),
///   β¹ = (−1, 4/3, 2/3, 0), β² = (1, −4/3, 1/3, 0), β³ = (2, −4/3, −2/3, 0),
///   β⁴ = (−2, 5/3, −2/3, 1).
/// For diagonal noise column j of g_s reads coordinate j of H¹_s only, so
/// one vector H¹_s carries the stage of every Brownian motion.
template <class S, SdeModel M>
inline void srk15_step(const M& m, const StepTimes& st, StateOf<M, S>& x, const S* dW,
                       const S* dZ) {
  constexpr Calculus Ito = Calculus::ito;
  constexpr int K = noise_capacity_v<M>;
  const int k = noise_dim_of(m), d = dim_of(m);
  const double t = st.t, h = st.h, sh = st.sh, te = st.te;
  S I0h[K], w1[K], w2[K], w3[K], w4[K];
  for (int j = 0; j < k; ++j) {
    const S W = dW[j];
    const S Ijj = 0.5 * (W * W - h);
    const S Ijjj = (W * W - 3.0 * h) * W * (1.0 / 6.0);
    I0h[j] = dZ[j] * (1.0 / h);
    const S a = Ijj * (1.0 / sh), c = Ijjj * (1.0 / h);
    w1[j] = -W + a + 2.0 * I0h[j] - 2.0 * c;
    w2[j] = (4.0 / 3.0) * W - (4.0 / 3.0) * a - (4.0 / 3.0) * I0h[j] + (5.0 / 3.0) * c;
    w3[j] = (2.0 / 3.0) * W + (1.0 / 3.0) * a - (2.0 / 3.0) * I0h[j] - (2.0 / 3.0) * c;
    w4[j] = c;
  }
  const Coefficients<M, S> c1 = coefficients_in<Ito, S>(m, t, x);
  const StateOf<M, S>& f1 = c1.drift;
  const NoiseOf<M, S>& g1 = c1.noise;
  const StateOf<M, S> g1s = detail::noise_sum<S>(m, g1);
  StateOf<M, S> H = new_state<S>(m);
  for (int i = 0; i < d; ++i) H(i) = x(i) + h * f1(i);
  const StateOf<M, S> f2 = drift_in<Ito, S>(m, te, H);
  for (int i = 0; i < d; ++i) H(i) = x(i) + (0.25 * h) * f1(i) - (0.5 * sh) * g1s(i);
  const NoiseOf<M, S> g2 = m.noise(t + 0.25 * h, H);
  const StateOf<M, S> g2s = detail::noise_sum<S>(m, g2);
  {
    NoiseOf<M, S> g12 = new_noise<S>(m);
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < k; ++j) g12(i, j) = g1(i, j) + 0.5 * g2(i, j);
    const StateOf<M, S> z = detail::noise_times<S>(m, g12, I0h);
    for (int i = 0; i < d; ++i) H(i) = x(i) + (0.25 * h) * (f1(i) + f2(i)) + z(i);
  }
  const StateOf<M, S> f3 = drift_in<Ito, S>(m, t + 0.5 * h, H);
  for (int i = 0; i < d; ++i) H(i) = x(i) + h * f1(i) + sh * g1s(i);
  const NoiseOf<M, S> g3 = m.noise(te, H);
  const StateOf<M, S> g3s = detail::noise_sum<S>(m, g3);
  for (int i = 0; i < d; ++i)
    H(i) = x(i) + (0.25 * h) * f3(i) + sh * (2.0 * g1s(i) - g2s(i) + 0.5 * g3s(i));
  const NoiseOf<M, S> g4 = m.noise(t + 0.25 * h, H);
  const StateOf<M, S> n1 = detail::noise_times<S>(m, g1, w1),
                      n2 = detail::noise_times<S>(m, g2, w2),
                      n3 = detail::noise_times<S>(m, g3, w3),
                      n4 = detail::noise_times<S>(m, g4, w4);
  for (int i = 0; i < d; ++i)
    x(i) = x(i) + h * ((1.0 / 6.0) * (f1(i) + f2(i)) + (2.0 / 3.0) * f3(i)) + n1(i) + n2(i) +
           n3(i) + n4(i);
}

/// weak2: Platen's explicit order 2.0 weak scheme (Itô).  With a the Itô
/// drift, b^j the noise fields at (t, x), ΔŴ_j three-point and V_{j1 j2}
/// two-point (V_jj = −h, V_{j2 j1} = −V_{j1 j2}; V[j1(j1−1)/2 + j2] = V_{j1 j2}
/// for j1 > j2):
///   Ῡ = x + a h + Σ_j b^j ΔŴ_j,  R±_j = x + a h ± √h b^j,  U±_r = x ± √h b^r,
///   x ← x + ½h (a + a(t⁺, Ῡ))
///       + ¼ Σ_j [b^j(t⁺, R+_j) + b^j(t⁺, R−_j) + 2b^j + Σ_{r≠j} (b^j(t, U+_r) + b^j(t, U−_r) −
///       2b^j)] ΔŴ_j
///       + 1/(4√h) Σ_j [(b^j(t⁺, R+_j) − b^j(t⁺, R−_j))(ΔŴ_j² − h)
///                      + Σ_{r≠j} (b^j(t, U+_r) − b^j(t, U−_r))(ΔŴ_j ΔŴ_r + V_{r j})].
/// Taylor expansion of the supporting values reproduces the weak Itô–Taylor
/// scheme of order 2 (schemes.cpp, Weak2) up to terms whose first two
/// moments are O(h³): the drift pair gives a h + ½L⁰a h² + ½h Σ_j L^j a ΔŴ_j,
/// the first bracket Σ_j (b^j + ½h L⁰b^j) ΔŴ_j, the second
/// ½ Σ_{j1 j2} L^{j1} b^{j2} (ΔŴ_{j1} ΔŴ_{j2} + V_{j1 j2}).
/// Additive, scalar and diagonal noise: R± are one vector each
/// (x + a h ± √h Σ_j b^j) and the U terms vanish exactly.
template <class S, SdeModel M>
inline void weak2_step(const M& m, const StepTimes& st, StateOf<M, S>& x, const S* dW, const S* V) {
  constexpr Calculus Ito = Calculus::ito;
  const int k = noise_dim_of(m), d = dim_of(m);
  const double t = st.t, h = st.h, sh = st.sh, te = st.te;
  const Coefficients<M, S> c = coefficients_in<Ito, S>(m, t, x);
  const StateOf<M, S>& a = c.drift;
  const NoiseOf<M, S>& B = c.noise;
  StateOf<M, S> Y = x, base = new_state<S>(m);
  {
    const StateOf<M, S> bw = detail::noise_times<S>(m, B, dW);
    for (int i = 0; i < d; ++i) {
      base(i) = x(i) + h * a(i);
      Y(i) = base(i) + bw(i);
    }
  }
  const StateOf<M, S> a2 = drift_in<Ito, S>(m, te, Y);
  StateOf<M, S> out = new_state<S>(m);
  for (int i = 0; i < d; ++i) out(i) = x(i) + (0.5 * h) * (a(i) + a2(i));
  const double q = 0.25 / sh;
  constexpr bool combined = M::noise_class == NoiseClass::additive ||
                            M::noise_class == NoiseClass::scalar ||
                            M::noise_class == NoiseClass::diagonal;
  if constexpr (combined) {
    const StateOf<M, S> bs = detail::noise_sum<S>(m, B);
    StateOf<M, S> Rp = new_state<S>(m), Rm = new_state<S>(m);
    for (int i = 0; i < d; ++i) {
      Rp(i) = base(i) + sh * bs(i);
      Rm(i) = base(i) - sh * bs(i);
    }
    const NoiseOf<M, S> Bp = m.noise(te, Rp), Bm = m.noise(te, Rm);
    for (int j = 0; j < k; ++j) {
      const S w = 0.25 * dW[j], w2 = q * (dW[j] * dW[j] - h);
      for (int i = 0; i < d; ++i)
        out(i) += (Bp(i, j) + Bm(i, j) + 2.0 * B(i, j)) * w + (Bp(i, j) - Bm(i, j)) * w2;
    }
  } else {
    auto Vrj = [&](int r, int j) -> S {
      return r > j ? V[r * (r - 1) / 2 + j] : -V[j * (j - 1) / 2 + r];
    };
    for (int j = 0; j < k; ++j) {
      StateOf<M, S> Rp = new_state<S>(m), Rm = new_state<S>(m);
      for (int i = 0; i < d; ++i) {
        Rp(i) = base(i) + sh * B(i, j);
        Rm(i) = base(i) - sh * B(i, j);
      }
      const NoiseOf<M, S> Bp = m.noise(te, Rp), Bm = m.noise(te, Rm);
      const S w = 0.25 * dW[j], w2 = q * (dW[j] * dW[j] - h);
      for (int i = 0; i < d; ++i)
        out(i) += (Bp(i, j) + Bm(i, j) + 2.0 * B(i, j)) * w + (Bp(i, j) - Bm(i, j)) * w2;
    }
    for (int r = 0; r < k; ++r) {
      StateOf<M, S> Up = new_state<S>(m), Um = new_state<S>(m);
      for (int i = 0; i < d; ++i) {
        Up(i) = x(i) + sh * B(i, r);
        Um(i) = x(i) - sh * B(i, r);
      }
      const NoiseOf<M, S> Bp = m.noise(t, Up), Bm = m.noise(t, Um);
      for (int j = 0; j < k; ++j) {
        if (j == r) continue;
        const S w = 0.25 * dW[j], w2 = q * (dW[j] * dW[r] + Vrj(r, j));
        for (int i = 0; i < d; ++i)
          out(i) += (Bp(i, j) + Bm(i, j) - 2.0 * B(i, j)) * w + (Bp(i, j) - Bm(i, j)) * w2;
      }
    }
  }
  x = out;
}

namespace detail {
/// Ω = ξ_0(t, g) h + Σ_j ξ_j(t, g) ΔW^j.
template <class S, GroupSdeModel M>
inline GroupMatrix<S, M::group_n> algebra_increment(const M& m, double t, double h,
                                                    const GroupMatrix<S, M::group_n>& g,
                                                    const S* dW) {
  constexpr int N = M::group_n;
  const int k = noise_dim_of(m);
  const GroupMatrix<S, N> x0 = m.drift_algebra(t, g);
  GroupMatrix<S, N> om;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) om(r, c) = h * x0(r, c);
  for (int j = 0; j < k; ++j) {
    const GroupMatrix<S, N> xj = m.noise_algebra(t, g, j);
    for (int r = 0; r < N; ++r)
      for (int c = 0; c < N; ++c) om(r, c) += dW[j] * xj(r, c);
  }
  return om;
}
template <class S, int N, class V>
inline void store_vec(const GroupMatrix<S, N>& g, V& x) {
  for (int c = 0; c < N; ++c)
    for (int r = 0; r < N; ++r) x(r + N * c) = g(r, c);
}
}  // namespace detail

/// Lie–Euler (Stratonovich, on the group): g ← g exp(ξ_0 h + Σ_j ξ_j ΔW^j),
/// the fields at (t, g).  Keeps g on the group to the exponential's rounding.
template <class S, SdeModel M>
inline void lie_euler_step(const M& m, const StepTimes& st, StateOf<M, S>& x, const S* dW) {
  if constexpr (GroupSdeModel<M>) {
    constexpr int N = M::group_n;
    const GroupMatrix<S, N> g = group::unvec<N>(x);
    const GroupMatrix<S, N> om = detail::algebra_increment<S>(m, st.t, st.h, g, dW);
    detail::store_vec<S, N>(group::mul<S, N>(g, group::exp<M::group_kind, S, N>(om)), x);
  } else {
    (void)m, (void)st, (void)x, (void)dW;
    throw std::logic_error("lie_euler_step: not a group model");
  }
}

/// RKMK (Lie–Heun, Stratonovich): Ω₁ from the fields at (t, g),
/// g̃ = g exp(Ω₁), Ω₂ from the fields at (t⁺, g̃), g ← g exp(½(Ω₁ + Ω₂)),
/// t⁺ = nextafter(t + h, t), as the type-erased rkmk.
template <class S, SdeModel M>
inline void rkmk_step(const M& m, const StepTimes& st, StateOf<M, S>& x, const S* dW) {
  if constexpr (GroupSdeModel<M>) {
    constexpr int N = M::group_n;
    constexpr GroupKind K = M::group_kind;
    const GroupMatrix<S, N> g = group::unvec<N>(x);
    const GroupMatrix<S, N> om1 = detail::algebra_increment<S>(m, st.t, st.h, g, dW);
    const GroupMatrix<S, N> gt = group::mul<S, N>(g, group::exp<K, S, N>(om1));
    const GroupMatrix<S, N> om2 = detail::algebra_increment<S>(m, st.te, st.h, gt, dW);
    GroupMatrix<S, N> om;
    for (int r = 0; r < N; ++r)
      for (int c = 0; c < N; ++c) om(r, c) = 0.5 * (om1(r, c) + om2(r, c));
    detail::store_vec<S, N>(group::mul<S, N>(g, group::exp<K, S, N>(om)), x);
  } else {
    (void)m, (void)st, (void)x, (void)dW;
    throw std::logic_error("rkmk_step: not a group model");
  }
}

// ---------------------------------------------------------------------------
// Drift-implicit Euler
// ---------------------------------------------------------------------------

/// Newton iterations of the drift-implicit solve: a fixed count, so that
/// every lane of a chunk runs the same loop; a lane stops updating once its
/// step is below kImplicitStepTolerance relative.
inline constexpr int kImplicitNewtonIterations = 8;
inline constexpr double kImplicitStepTolerance = 1e-15;
/// Step halvings that keep a Newton iterate inside a declared domain.
inline constexpr int kImplicitDomainHalvings = 30;
/// A lane is accepted when the residual of its implicit equation is within
/// this many ulps of the size of its terms (rounding of a sum of a few
/// terms is a few ulps; Newton's last step leaves the residual at that
/// level); otherwise it is set non-finite, and the engine stops it.
inline constexpr double kImplicitResidualUlps = 1024;

/// A model's own solve of its implicit equation z = y + h a(t, z) (a the
/// Itô drift), e.g. a closed-form root; used instead of Newton when present.
template <class M, class S>
concept HasImplicitSolve = requires(const M& m, double t, double h, const StateOf<M, S>& y) {
  { m.implicit_solve(t, h, y) } -> std::convertible_to<StateOf<M, S>>;
};

/// Whether euler-implicit can run M: its Newton Jacobian differentiates the
/// Itô drift once, so the drift must be the declared one (declared Itô) or
/// need no conversion (additive noise).
template <class M>
inline constexpr bool implicit_euler_applies_v =
    M::calculus == Calculus::ito || M::noise_class == NoiseClass::additive;

/// Drift-implicit Euler (Itô): x' = x + h a(t⁺, x') + B(t, x) ΔW,
/// t⁺ = nextafter(t + h, t).  With y = x + B ΔW the equation
/// F(z) = z − y − h a(t⁺, z) = 0 is solved by the model's implicit_solve
/// when it has one, otherwise by Newton from the explicit predictor
/// z = y + h a(t, x): J = I − h Da(z) by d forward-dual passes of the drift,
/// J δ = F by lane::solve (partial pivoting chosen lane by lane; a singular
/// J makes the lane non-finite), kImplicitNewtonIterations iterations with a per-lane mask;
/// for a model with a domain, a predictor outside it is replaced by x and
/// each Newton step is halved until the iterate stays inside.
/// A lane whose residual stays above the rounding level (no root, a
/// diverged iteration) is set non-finite and stopped by the engine; the
/// other lanes of its chunk go on.
template <class S, SdeModel M>
inline void implicit_euler_step(const M& m, const StepTimes& st, StateOf<M, S>& x, const S* dW) {
  if constexpr (!implicit_euler_applies_v<M>) {
    (void)m, (void)st, (void)x, (void)dW;
    throw std::logic_error("implicit_euler_step: the model is neither declared Itô nor additive");
  } else {
    using std::abs;
    const int d = dim_of(m), k = noise_dim_of(m);
    const double h = st.h;
    const NoiseOf<M, S> B = m.noise(st.t, x);
    StateOf<M, S> y = new_state<S>(m);
    for (int i = 0; i < d; ++i) {
      S yi = x(i);
      for (int j = 0; j < k; ++j) yi += B(i, j) * dW[j];
      y(i) = yi;
    }
    if constexpr (HasImplicitSolve<M, S>) {
      x = m.implicit_solve(st.te, h, y);
      return;
    } else {
      using D = ad::Dual<S>;
      StateOf<M, S> z = new_state<S>(m);
      {
        const StateOf<M, S> a0 = m.drift(st.t, x);
        for (int i = 0; i < d; ++i) z(i) = y(i) + h * a0(i);
        if constexpr (HasDomain<M>) {  // a predictor outside the domain: start from x
          const auto in = m.in_domain(z);
          for (int i = 0; i < d; ++i) z(i) = simd::select(in, z(i), x(i));
        }
      }
      Eigen::Matrix<S, M::dim, M::dim> J;
      if constexpr (M::dim == Eigen::Dynamic) J.resize(d, d);
      StateOf<M, S> F = new_state<S>(m), a = new_state<S>(m);
      auto active = S(1.0) > S(0.0);
      for (int it = 0; it < kImplicitNewtonIterations; ++it) {
        for (int c = 0; c < d; ++c) {  // column c of Da, and a itself, by one dual pass each
          StateOf<M, D> zd = new_state<D>(m);
          for (int i = 0; i < d; ++i) zd(i) = D(z(i), S(i == c ? 1.0 : 0.0));
          const StateOf<M, D> da = m.drift(st.te, zd);
          for (int i = 0; i < d; ++i) {
            J(i, c) = S(i == c ? 1.0 : 0.0) - h * da(i).d;
            if (c == 0) a(i) = da(i).a;
          }
        }
        for (int i = 0; i < d; ++i) F(i) = z(i) - y(i) - h * a(i);
        F = lane::solve(J, F);  // δ = J⁻¹ F, the pivot chosen lane by lane (lane_linalg.hpp)
        // With a declared domain the step is halved (up to
        // kImplicitDomainHalvings times, the same count on every lane) until
        // the iterate stays inside, so the iteration keeps to the branch
        // of roots the path is on (Bessel: the positive root; Calogero: the
        // ordered cone); a lane that cannot step stays where it is.
        S lam = S(1.0);
        if constexpr (HasDomain<M>) {
          StateOf<M, S> cand = new_state<S>(m);
          for (int i = 0; i < d; ++i) cand(i) = z(i) - F(i);
          auto inside = m.in_domain(cand);
          for (int q = 0; q < kImplicitDomainHalvings; ++q) {
            lam = simd::select(inside, lam, 0.5 * lam);
            for (int i = 0; i < d; ++i) cand(i) = z(i) - lam * F(i);
            inside = simd::mask_or(inside, m.in_domain(cand));
          }
          lam = simd::select(inside, lam, S(0.0));
        }
        S big = S(0.0), zmax = S(0.0);
        for (int r = 0; r < d; ++r) {
          const S dr = lam * F(r);
          const S zr = simd::select(active, z(r) - dr, z(r));
          const S step = abs(dr), az = abs(zr);
          big = simd::select(step > big, step, big);
          zmax = simd::select(az > zmax, az, zmax);
          z(r) = zr;
        }
        active = simd::mask_and(active, big > kImplicitStepTolerance * (S(1.0) + zmax));
      }
      // Acceptance: the residual of the equation at the final z.
      const StateOf<M, S> af = m.drift(st.te, z);
      S res = S(0.0), scale = S(1.0);
      for (int i = 0; i < d; ++i) {
        const S ri = abs(z(i) - y(i) - h * af(i)), si = abs(z(i)) + abs(y(i)) + abs(h * af(i));
        res = simd::select(ri > res, ri, res);
        scale = simd::select(si > scale, si, scale);
      }
      const auto ok = res <= (kImplicitResidualUlps * 2.220446049250313e-16) * scale;
      const S nan = S(std::numeric_limits<double>::quiet_NaN());
      for (int i = 0; i < d; ++i) x(i) = simd::select(ok, z(i), nan);
    }
  }
}

/// The increments of one step from the step's standard normals z (normal
/// n of the chunk at z[n * stride]): inc[0..k) = ΔW (three-point ΔŴ for
/// weak2), inc[k..) = ΔZ (srk15) or V (weak2).
template <class S>
inline void batch_increments(BatchScheme s, int k, const StepTimes& st, const double* z, int stride,
                             S* inc) {
  const double h = st.h, sh = st.sh;
  if (s == BatchScheme::weak2) {
    const double a = std::sqrt(3.0 * h);
    for (int j = 0; j < k; ++j) {
      const S zj = simd::load<S>(z + j * stride);
      inc[j] = simd::select(zj > S(kThreePointQuantile), S(a),
                            simd::select(zj < S(-kThreePointQuantile), S(-a), S(0.0)));
    }
    for (int p = 0; p < k * (k - 1) / 2; ++p)
      inc[k + p] = simd::select(simd::load<S>(z + (k + p) * stride) > S(0.0), S(h), S(-h));
    return;
  }
  for (int j = 0; j < k; ++j) inc[j] = sh * simd::load<S>(z + j * stride);
  if (s == BatchScheme::srk15) {
    const double c = 0.5 * h * sh, r3 = 1.0 / std::sqrt(3.0);
    for (int j = 0; j < k; ++j)
      inc[k + j] = c * (simd::load<S>(z + j * stride) + r3 * simd::load<S>(z + (k + j) * stride));
  }
}

/// One step of the resolved scheme s on one chunk, increments from
/// batch_increments.
template <class S, SdeModel M>
inline void batch_step(const M& m, BatchScheme s, const StepTimes& st, StateOf<M, S>& x,
                       const S* inc) {
  switch (s) {
    case BatchScheme::euler_maruyama:
      euler_maruyama_step<S>(m, st, x, inc);
      return;
    case BatchScheme::euler_heun:
      euler_heun_step<S>(m, st, x, inc);
      return;
    case BatchScheme::milstein:
      milstein_step<S>(m, st, x, inc);
      return;
    case BatchScheme::srk15:
      srk15_step<S>(m, st, x, inc, inc + noise_dim_of(m));
      return;
    case BatchScheme::weak2:
      weak2_step<S>(m, st, x, inc, inc + noise_dim_of(m));
      return;
    case BatchScheme::euler_implicit:
      implicit_euler_step<S>(m, st, x, inc);
      return;
    case BatchScheme::lie_euler:
      lie_euler_step<S>(m, st, x, inc);
      return;
    case BatchScheme::rkmk:
      rkmk_step<S>(m, st, x, inc);
      return;
    case BatchScheme::automatic:
      break;
  }
  throw std::logic_error("batch_step: unresolved scheme");
}

/// The kernels with (t, h) instead of StepTimes (one nextafter and one
/// square root per call).
template <class S, SdeModel M>
inline void euler_maruyama_step(const M& m, double t, double h, StateOf<M, S>& x, const S* dW) {
  euler_maruyama_step<S>(m, StepTimes(t, h), x, dW);
}
template <class S, SdeModel M>
inline void euler_heun_step(const M& m, double t, double h, StateOf<M, S>& x, const S* dW) {
  euler_heun_step<S>(m, StepTimes(t, h), x, dW);
}
template <class S, SdeModel M>
inline void srk15_step(const M& m, double t, double h, StateOf<M, S>& x, const S* dW, const S* dZ) {
  srk15_step<S>(m, StepTimes(t, h), x, dW, dZ);
}
template <class S, SdeModel M>
inline void weak2_step(const M& m, double t, double h, StateOf<M, S>& x, const S* dW, const S* V) {
  weak2_step<S>(m, StepTimes(t, h), x, dW, V);
}

}  // namespace nhdiff::stochastic
