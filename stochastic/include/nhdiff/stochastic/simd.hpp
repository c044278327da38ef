#pragma once
// The SIMD batch scalar of the batch engine (static_sde.hpp, batch_engine.hpp)
// and the few helpers a branch-free functor needs.
//
// Batch is xsimd::batch<double> for the instruction set the translation unit
// is compiled for (2 lanes with the x86-64 baseline SSE2, 4 with AVX2, 8 with
// AVX-512).  Its arithmetic and its sin, cos, sincos, exp, log, sqrt are
// vectorised by xsimd; comparisons give a mask (xsimd::batch_bool).  The
// Eigen::NumTraits specialisation below lets Eigen::Matrix<Batch, N, 1> hold
// one state coordinate per row, one path per lane.
//
// A functor written for StaticSde is generic in its scalar S and must not
// branch on state values.  Where it needs a case distinction it writes
//     nhdiff::simd::select(mask, a, b)
// which is `mask ? a : b` for plain numbers, AD scalars (mask a bool) and
// lane-wise for batches (mask a batch_bool).  Functions of t alone may branch
// freely (t is a double in the engine).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <xsimd/xsimd.hpp>

namespace nhdiff::simd {

/// The default batch of doubles for this translation unit's instruction set.
using Batch = xsimd::batch<double>;
/// Its mask type (result of comparing two Batch values).
using Mask = xsimd::batch_bool<double>;
/// Lanes of Batch.
inline constexpr int kWidth = static_cast<int>(Batch::size);

template <class T>
struct is_batch : std::false_type {};
template <class T, class A>
struct is_batch<xsimd::batch<T, A>> : std::true_type {};
template <class T>
inline constexpr bool is_batch_v = is_batch<std::decay_t<T>>::value;

/// Number of lanes of a scalar type (1 for everything but batches).
template <class S>
struct lanes : std::integral_constant<int, 1> {};
template <class T, class A>
struct lanes<xsimd::batch<T, A>>
    : std::integral_constant<int, static_cast<int>(xsimd::batch<T, A>::size)> {};

// ---- select ----------------------------------------------------------------
/// mask ? a : b for a plain boolean mask (double, Jet, Dual, ...).
template <class T>
inline T select(bool mask, const T& a, const T& b) {
  return mask ? a : b;
}
/// Lane-wise choice for batches.
template <class T, class A>
inline xsimd::batch<T, A> select(const xsimd::batch_bool<T, A>& mask, const xsimd::batch<T, A>& a,
                                 const xsimd::batch<T, A>& b) {
  return xsimd::select(mask, a, b);
}
template <class T, class A>
inline xsimd::batch<T, A> select(const xsimd::batch_bool<T, A>& mask, const xsimd::batch<T, A>& a,
                                 T b) {
  return xsimd::select(mask, a, xsimd::batch<T, A>(b));
}
template <class T, class A>
inline xsimd::batch<T, A> select(const xsimd::batch_bool<T, A>& mask, T a,
                                 const xsimd::batch<T, A>& b) {
  return xsimd::select(mask, xsimd::batch<T, A>(a), b);
}

/// (sin x, cos x): one call for batches (xsimd::sincos shares the range
/// reduction), the pair of functions otherwise (GCC fuses them for double).
///
/// For batches the call is forced inline together with xsimd's body
/// (always_inline + flatten: GCC otherwise keeps xsimd::sincos out of line,
/// and the call, with the state spilled around it, cost a third of a
/// Euler–Heun step of W1 in bench_engine).
template <class S>
#if defined(__GNUC__)
[[gnu::always_inline, gnu::flatten]]
#endif
inline std::pair<S, S>
sincos(const S& x) {
  if constexpr (is_batch_v<S>) {
    return xsimd::sincos(x);
  } else {
    using std::cos;
    using std::sin;
    return {sin(x), cos(x)};
  }
}

// ---- masks -------------------------------------------------------------------
/// Lane-wise "is finite" (a bool for plain scalars).
inline bool is_finite(double x) { return std::isfinite(x); }
template <class T, class A>
inline xsimd::batch_bool<T, A> is_finite(const xsimd::batch<T, A>& x) {
  return xsimd::isfinite(x);
}
/// Lane-wise and of two masks.
inline bool mask_and(bool a, bool b) { return a && b; }
template <class T, class A>
inline xsimd::batch_bool<T, A> mask_and(const xsimd::batch_bool<T, A>& a,
                                        const xsimd::batch_bool<T, A>& b) {
  return a && b;
}
/// Lane-wise or, and not.
inline bool mask_or(bool a, bool b) { return a || b; }
template <class T, class A>
inline xsimd::batch_bool<T, A> mask_or(const xsimd::batch_bool<T, A>& a,
                                       const xsimd::batch_bool<T, A>& b) {
  return a || b;
}
inline bool mask_not(bool a) { return !a; }
template <class T, class A>
inline xsimd::batch_bool<T, A> mask_not(const xsimd::batch_bool<T, A>& a) {
  return !a;
}

// ---- lanes and memory -------------------------------------------------------------
/// Broadcast / load / store, written once for plain doubles and batches so
/// that the engine's kernels serve the scalar reference (S = double) too.
template <class S>
inline S load(const double* p) {
  if constexpr (is_batch_v<S>)
    return S::load_unaligned(p);
  else
    return *p;
}
template <class S>
inline void store(const S& v, double* p) {
  if constexpr (is_batch_v<S>)
    v.store_unaligned(p);
  else
    *p = v;
}
/// A mask turned into 1.0 (true) / 0.0 (false) lanes.
template <class S, class M>
inline S mask_to_value(const M& m) {
  if constexpr (is_batch_v<S>)
    return xsimd::select(m, S(1.0), S(0.0));
  else
    return m ? 1.0 : 0.0;
}
/// Lanes of a value equal to 1.0 → true.
template <class S>
inline auto value_to_mask(const S& v) {
  return v == S(1.0);
}

}  // namespace nhdiff::simd

namespace Eigen {
// A batch is a field element lane by lane; Eigen only needs to know its
// costs and that it is a real, non-integer, signed type.
template <class A>
struct NumTraits<xsimd::batch<double, A>> : GenericNumTraits<double> {
  using Real = xsimd::batch<double, A>;
  using NonInteger = xsimd::batch<double, A>;
  using Nested = xsimd::batch<double, A>;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
  static inline Real epsilon() { return Real(NumTraits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static inline Real highest() { return Real(NumTraits<double>::highest()); }
  static inline Real lowest() { return Real(NumTraits<double>::lowest()); }
  static inline int digits10() { return NumTraits<double>::digits10(); }
};
// Products and sums of a batch with a double stay batches (h * v, 0.5 * B).
template <class A, typename BinaryOp>
struct ScalarBinaryOpTraits<xsimd::batch<double, A>, double, BinaryOp> {
  using ReturnType = xsimd::batch<double, A>;
};
template <class A, typename BinaryOp>
struct ScalarBinaryOpTraits<double, xsimd::batch<double, A>, BinaryOp> {
  using ReturnType = xsimd::batch<double, A>;
};
}  // namespace Eigen
