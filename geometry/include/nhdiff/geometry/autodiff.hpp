#pragma once
// Automatic differentiation used throughout nhdiff.
//
// Two forward-mode types are supported by every public template:
//
//  * ceres::Jet<double, N> — first derivatives in N directions at once.  It is
//    the fast path for Jacobians of double-valued functions (see
//    jacobian_jet below: chunks of kJetChunk directions).
//
//  * nhdiff::ad::Dual<T> — a one-direction dual number over ANY scalar T,
//    including another Dual or a ceres::Jet.  It is the second-order (and
//    higher) type.  Why not nested Jets: with Ceres 2.1 and Eigen 3.4 a
//    Jet<Jet<double,N>,M> cannot be built from a plain number, so Eigen's
//    Scalar(0)/Scalar(1) (setZero, Identity, inverse) fail to compile, and
//    Eigen::AutoDiffScalar over a Jet has the same defect.  Dual<T> is
//    implicitly constructible from every arithmetic type and from any scalar
//    that T is constructible from, so Dual<Dual<double>>, Dual<Jet<double,N>>
//    and deeper nests go through Eigen (inverse, LLT, LDLT included).  A
//    derivative of order k costs n^k evaluations; dimensions here are small.
//
// Convention: Dual{a, d} represents a + d·ε with ε² = 0.
#include <ceres/jet.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <type_traits>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::ad {

template <class T>
struct Dual;

template <class T>
struct is_dual : std::false_type {};
template <class T>
struct is_dual<Dual<T>> : std::true_type {};

template <class T>
struct Dual {
  T a;  ///< value
  T d;  ///< directional derivative

  Dual() : a(0), d(0) {}
  Dual(const T& value, const T& deriv) : a(value), d(deriv) {}
  // Implicit from arithmetic types (so Eigen's Scalar(0), Scalar(1) work).
  template <class U, std::enable_if_t<std::is_arithmetic_v<U>, int> = 0>
  Dual(U x) : a(T(x)), d(T(0)) {}  // NOLINT(google-explicit-constructor)
  // Implicit from any non-arithmetic scalar that T can be built from (T
  // itself, or a lower level of a nest).
  template <class U, std::enable_if_t<!std::is_arithmetic_v<U> && !std::is_same_v<U, Dual<T>> &&
                                          std::is_constructible_v<T, const U&>,
                                      int> = 0>
  Dual(const U& x) : a(T(x)), d(T(0)) {}  // NOLINT(google-explicit-constructor)

  Dual& operator+=(const Dual& o) {
    a += o.a;
    d += o.d;
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    a -= o.a;
    d -= o.d;
    return *this;
  }
  Dual& operator*=(const Dual& o) {
    d = d * o.a + a * o.d;
    a *= o.a;
    return *this;
  }
  Dual& operator/=(const Dual& o) {
    T inv = T(1) / o.a;
    d = (d * o.a - a * o.d) * inv * inv;
    a *= inv;
    return *this;
  }
  Dual operator-() const { return Dual(-a, -d); }
  Dual operator+() const { return *this; }
};

// ---- arithmetic ---------------------------------------------------------
template <class T>
inline Dual<T> operator+(const Dual<T>& x, const Dual<T>& y) {
  return Dual<T>(x.a + y.a, x.d + y.d);
}
template <class T>
inline Dual<T> operator-(const Dual<T>& x, const Dual<T>& y) {
  return Dual<T>(x.a - y.a, x.d - y.d);
}
template <class T>
inline Dual<T> operator*(const Dual<T>& x, const Dual<T>& y) {
  return Dual<T>(x.a * y.a, x.d * y.a + x.a * y.d);
}
template <class T>
inline Dual<T> operator/(const Dual<T>& x, const Dual<T>& y) {
  T inv = T(1) / y.a;
  return Dual<T>(x.a * inv, (x.d * y.a - x.a * y.d) * inv * inv);
}

template <class T, class U>
using enable_mixed =
    std::enable_if_t<!std::is_same_v<U, Dual<T>> && std::is_constructible_v<Dual<T>, const U&>,
                     int>;

#define NHDIFF_DUAL_MIXED_OP(OP)                             \
  template <class T, class U, enable_mixed<T, U> = 0>        \
  inline Dual<T> operator OP(const Dual<T>& x, const U& y) { \
    return x OP Dual<T>(y);                                  \
  }                                                          \
  template <class T, class U, enable_mixed<T, U> = 0>        \
  inline Dual<T> operator OP(const U& x, const Dual<T>& y) { \
    return Dual<T>(x) OP y;                                  \
  }
NHDIFF_DUAL_MIXED_OP(+)
NHDIFF_DUAL_MIXED_OP(-)
NHDIFF_DUAL_MIXED_OP(*)
NHDIFF_DUAL_MIXED_OP(/)
#undef NHDIFF_DUAL_MIXED_OP

// ---- value extraction ---------------------------------------------------
inline double value(double x) { return x; }
inline double value(float x) { return x; }
template <int N>
inline double value(const ceres::Jet<double, N>& x) {
  return x.a;
}
template <class T>
inline double value(const Dual<T>& x) {
  return value(x.a);
}

// ---- comparisons (on the value) -----------------------------------------
#define NHDIFF_DUAL_CMP(OP)                                     \
  template <class T>                                            \
  inline bool operator OP(const Dual<T>& x, const Dual<T>& y) { \
    return value(x) OP value(y);                                \
  }                                                             \
  template <class T, class U, enable_mixed<T, U> = 0>           \
  inline bool operator OP(const Dual<T>& x, const U& y) {       \
    return value(x) OP value(Dual<T>(y));                       \
  }                                                             \
  template <class T, class U, enable_mixed<T, U> = 0>           \
  inline bool operator OP(const U& x, const Dual<T>& y) {       \
    return value(Dual<T>(x)) OP value(y);                       \
  }
NHDIFF_DUAL_CMP(<)
NHDIFF_DUAL_CMP(>)
NHDIFF_DUAL_CMP(<=)
NHDIFF_DUAL_CMP(>=)
NHDIFF_DUAL_CMP(==)
NHDIFF_DUAL_CMP(!=)
#undef NHDIFF_DUAL_CMP

// ---- elementary functions (chain rule; ADL finds the inner overloads) ----
template <class T>
inline Dual<T> sin(const Dual<T>& x) {
  using std::cos;
  using std::sin;
  return Dual<T>(sin(x.a), cos(x.a) * x.d);
}
template <class T>
inline Dual<T> cos(const Dual<T>& x) {
  using std::cos;
  using std::sin;
  return Dual<T>(cos(x.a), -sin(x.a) * x.d);
}
template <class T>
inline Dual<T> tan(const Dual<T>& x) {
  using std::tan;
  T t = tan(x.a);
  return Dual<T>(t, (T(1) + t * t) * x.d);
}
template <class T>
inline Dual<T> exp(const Dual<T>& x) {
  using std::exp;
  T e = exp(x.a);
  return Dual<T>(e, e * x.d);
}
template <class T>
inline Dual<T> log(const Dual<T>& x) {
  using std::log;
  return Dual<T>(log(x.a), x.d / x.a);
}
template <class T>
inline Dual<T> sqrt(const Dual<T>& x) {
  using std::sqrt;
  T s = sqrt(x.a);
  return Dual<T>(s, x.d / (T(2) * s));
}
template <class T>
inline Dual<T> pow(const Dual<T>& x, double p) {
  using std::pow;
  return Dual<T>(pow(x.a, p), T(p) * pow(x.a, p - 1.0) * x.d);
}
template <class T>
inline Dual<T> pow(const Dual<T>& x, const Dual<T>& y) {
  return exp(y * log(x));
}
template <class T>
inline Dual<T> atan(const Dual<T>& x) {
  using std::atan;
  return Dual<T>(atan(x.a), x.d / (T(1) + x.a * x.a));
}
template <class T>
inline Dual<T> asin(const Dual<T>& x) {
  using std::asin;
  using std::sqrt;
  return Dual<T>(asin(x.a), x.d / sqrt(T(1) - x.a * x.a));
}
template <class T>
inline Dual<T> acos(const Dual<T>& x) {
  using std::acos;
  using std::sqrt;
  return Dual<T>(acos(x.a), -x.d / sqrt(T(1) - x.a * x.a));
}
template <class T>
inline Dual<T> atan2(const Dual<T>& y, const Dual<T>& x) {
  using std::atan2;
  T r2 = x.a * x.a + y.a * y.a;
  return Dual<T>(atan2(y.a, x.a), (x.a * y.d - y.a * x.d) / r2);
}
template <class T>
inline Dual<T> sinh(const Dual<T>& x) {
  using std::cosh;
  using std::sinh;
  return Dual<T>(sinh(x.a), cosh(x.a) * x.d);
}
template <class T>
inline Dual<T> cosh(const Dual<T>& x) {
  using std::cosh;
  using std::sinh;
  return Dual<T>(cosh(x.a), sinh(x.a) * x.d);
}
template <class T>
inline Dual<T> tanh(const Dual<T>& x) {
  using std::tanh;
  T t = tanh(x.a);
  return Dual<T>(t, (T(1) - t * t) * x.d);
}
template <class T>
inline Dual<T> abs(const Dual<T>& x) {
  return value(x) < 0 ? -x : x;
}
template <class T>
inline Dual<T> fabs(const Dual<T>& x) {
  return abs(x);
}
template <class T>
inline bool isfinite(const Dual<T>& x) {
  using std::isfinite;
  return isfinite(x.a) && isfinite(x.d);
}
template <class T>
inline bool isnan(const Dual<T>& x) {
  using std::isnan;
  return isnan(x.a) || isnan(x.d);
}

// ---- derivative drivers ------------------------------------------------

/// Seed a vector of Dual<S> at x along direction k.
template <class S>
Vec<Dual<S>> seed(const Vec<S>& x, int k) {
  Vec<Dual<S>> xd(x.size());
  for (int i = 0; i < x.size(); ++i) xd(i) = Dual<S>(x(i), S(i == k ? 1 : 0));
  return xd;
}

/// Jacobian J(i, k) = ∂f_i/∂x_k of f: R^n → R^m for any scalar S, by n
/// evaluations of f at Dual<S>.  f must be a generic callable.
template <class S, class F>
Mat<S> jacobian(const F& f, const Vec<S>& x) {
  const int n = static_cast<int>(x.size());
  Mat<S> J;
  for (int k = 0; k < n; ++k) {
    Vec<Dual<S>> y = f(seed(x, k));
    if (k == 0) J.resize(y.size(), n);
    for (int i = 0; i < y.size(); ++i) J(i, k) = y(i).d;
  }
  if (n == 0) J.resize(0, 0);
  return J;
}

/// Gradient of a scalar function f: R^n → R for any scalar S.
template <class S, class F>
Vec<S> gradient(const F& f, const Vec<S>& x) {
  const int n = static_cast<int>(x.size());
  Vec<S> g(n);
  for (int k = 0; k < n; ++k) g(k) = f(seed(x, k)).d;
  return g;
}

/// Derivative of a matrix-valued function in direction k: ∂_k F(x).
template <class S, class F>
Mat<S> partial_matrix(const F& f, const Vec<S>& x, int k) {
  Mat<Dual<S>> y = f(seed(x, k));
  Mat<S> out(y.rows(), y.cols());
  for (int i = 0; i < y.rows(); ++i)
    for (int j = 0; j < y.cols(); ++j) out(i, j) = y(i, j).d;
  return out;
}

/// Number of directions a Jet carries in jacobian_jet.
inline constexpr int kJetChunk = 8;
using Jet = ceres::Jet<double, kJetChunk>;

/// Jacobian of a double function by ceres::Jet, kJetChunk directions per
/// evaluation.  Same result as jacobian() up to rounding; faster for n > 1.
template <class F>
MatX jacobian_jet(const F& f, const VecX& x) {
  const int n = static_cast<int>(x.size());
  MatX J;
  for (int k0 = 0; k0 < n || (n == 0 && k0 == 0); k0 += kJetChunk) {
    Vec<Jet> xj(n);
    for (int i = 0; i < n; ++i) {
      xj(i) = Jet(x(i));
      if (i >= k0 && i < k0 + kJetChunk) xj(i).v(i - k0) = 1.0;
    }
    Vec<Jet> y = f(xj);
    if (k0 == 0) J.resize(y.size(), n);
    for (int i = 0; i < y.size(); ++i)
      for (int k = k0; k < std::min(n, k0 + kJetChunk); ++k) J(i, k) = y(i).v(k - k0);
    if (n == 0) break;
  }
  return J;
}

}  // namespace nhdiff::ad

namespace Eigen {
template <class T>
struct NumTraits<nhdiff::ad::Dual<T>> : NumTraits<double> {
  using Real = nhdiff::ad::Dual<T>;
  using NonInteger = nhdiff::ad::Dual<T>;
  using Nested = nhdiff::ad::Dual<T>;
  using Literal = nhdiff::ad::Dual<T>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2 * NumTraits<T>::ReadCost,
    AddCost = 2 * NumTraits<T>::AddCost,
    MulCost = 3 * NumTraits<T>::MulCost + NumTraits<T>::AddCost
  };
  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real(std::numeric_limits<double>::max()); }
  static inline Real lowest() { return Real(-std::numeric_limits<double>::max()); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
};
template <class T, typename BinaryOp>
struct ScalarBinaryOpTraits<nhdiff::ad::Dual<T>, double, BinaryOp> {
  using ReturnType = nhdiff::ad::Dual<T>;
};
template <class T, typename BinaryOp>
struct ScalarBinaryOpTraits<double, nhdiff::ad::Dual<T>, BinaryOp> {
  using ReturnType = nhdiff::ad::Dual<T>;
};
}  // namespace Eigen
