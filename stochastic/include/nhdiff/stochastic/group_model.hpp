#pragma once
// Group models: the optional group structure of a model (model.hpp), for
// the Lie-group schemes of the batch engine (batch_schemes.hpp: lie-euler,
// rkmk).  An SDE on a matrix Lie group G ⊂ GL(N) in left-trivialised form,
//
//   δg = g (ξ_0(t, g) δt + Σ_j ξ_j(t, g) δW^j)     (Stratonovich),
//
// with ξ_0, ξ_j in the Lie algebra, is stored as the state vec(g)
// (column-major, dim = N²).  A type M models GroupSdeModel when it is an
// SdeModel (its drift and noise are the embedding fields vec(g ξ_0),
// vec(g ξ_j), so the Euclidean schemes run it too) and has
//
//   static constexpr int group_n;                // N
//   static constexpr GroupKind group_kind;       // which closed-form exponential
//   template <class S, class T>
//   Eigen::Matrix<S, N, N> drift_algebra(const T& t, const Eigen::Matrix<S, N, N>& g) const;   //
//   ξ_0 template <class S, class T> Eigen::Matrix<S, N, N> noise_algebra(const T& t, const
//   Eigen::Matrix<S, N, N>& g, int j) const;  // ξ_j
//
// LeftInvariantModel<Derived, N, K> supplies the constants and the
// embedding drift and noise from the two algebra fields, so a user writes
// only those (CRTP; a derived class may redeclare noise_class).
//
// The exponential on batches (group::exp): closed forms for so(3)
// (Rodrigues), se(2) and se(3) (rotation and the V matrix), their
// small-angle series selected lane-wise; the Taylor series of degree 14
// with scaling and squaring otherwise, the number of
// squarings the same for all lanes of a chunk (from the largest ∞-norm
// among them), so the loop count never depends on one lane's value.
#include <cmath>

#include "nhdiff/mutation.hpp"
#include "nhdiff/stochastic/lane_linalg.hpp"
#include "nhdiff/stochastic/model.hpp"

namespace nhdiff::stochastic {

/// Which closed form the group exponential takes.
enum class GroupKind {
  general,  ///< Taylor series with scaling and squaring
  so3,      ///< 3×3 skew-symmetric algebra: Rodrigues' formula
  se2,      ///< 3×3 [[ω̂, v], [0, 0]] (ω̂ 2×2 skew): rotation and the V matrix in closed form
  se3  ///< 4×4 [[ω̂, v], [0, 0]] (ω̂ 3×3 skew): Rodrigues and the V matrix in closed form
};

template <class S, int N>
using GroupMatrix = Eigen::Matrix<S, N, N>;

template <class M>
concept GroupSdeModel = SdeModel<M> && requires {
  { M::group_n } -> std::convertible_to<int>;
  { M::group_kind } -> std::convertible_to<GroupKind>;
} &&(M::group_n > 0) && (M::dim == M::group_n * M::group_n) &&
    (M::calculus == Calculus::stratonovich) &&
    requires(const M& m, double t, const GroupMatrix<double, M::group_n>& g) {
  { m.drift_algebra(t, g) } -> std::convertible_to<GroupMatrix<double, M::group_n>>;
  { m.noise_algebra(t, g, 0) } -> std::convertible_to<GroupMatrix<double, M::group_n>>;
};

namespace group {

/// g from vec(g) (column-major).
template <int N, class S, int D>
GroupMatrix<S, N> unvec(const Eigen::Matrix<S, D, 1>& x) {
  GroupMatrix<S, N> g;
  for (int c = 0; c < N; ++c)
    for (int r = 0; r < N; ++r) g(r, c) = x(r + N * c);
  return g;
}
/// A B by explicit loops (lane_linalg.hpp: Eigen's product kernels compare
/// scalars for some shapes, which a SIMD batch cannot do).
template <class S, int N>
GroupMatrix<S, N> mul(const GroupMatrix<S, N>& A, const GroupMatrix<S, N>& B) {
  return lane::mul(A, B);
}
template <class S, int N>
GroupMatrix<S, N> identity() {
  GroupMatrix<S, N> I;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) I(r, c) = S(r == c ? 1.0 : 0.0);
  return I;
}
/// The largest finite value among the lanes of v, 0 when there is none (a
/// non-finite lane is stopped by the engine and must not change how its
/// neighbours are computed).
template <class S>
double lane_max_finite(const S& v) {
  if constexpr (simd::is_batch_v<S>) {
    alignas(64) double a[S::size];  // xsimd 8 has no reduce_max
    v.store_aligned(a);
    double m = 0.0;
    for (std::size_t l = 0; l < S::size; ++l)
      if (std::isfinite(a[l]) && a[l] > m) m = a[l];
    return m;
  } else {
    return std::isfinite(v) ? v : 0.0;
  }
}

namespace detail {
/// sin θ/θ, (1 − cos θ)/θ² and (θ − sin θ)/θ³ from θ²: below θ = 1e-3
/// their series 1 − θ²/6 + θ⁴/120, ½ − θ²/24 + θ⁴/720 and
/// 1/6 − θ²/120 + θ⁴/5040 (next terms below 1e-22, far below rounding),
/// selected lane-wise; above, 1 − cos θ as sin²θ/(1 + cos θ) while
/// cos θ > 0 (no cancellation).
template <class S>
struct RodriguesCoefficients {
  S a, b, c;
  explicit RodriguesCoefficients(const S& th2) {
    using std::sqrt;
    const auto small = th2 < S(1e-6);
    const S th2s = simd::select(small, S(1.0), th2);
    const S th = sqrt(th2s);
    const auto [sn, cs] = simd::sincos(th);
    const S omc = simd::select(cs > S(0.0), sn * sn / (S(1.0) + cs), S(1.0) - cs);
    a = simd::select(small, S(1.0) - th2 * (1.0 / 6.0) + th2 * th2 * (1.0 / 120.0), sn / th);
    b = simd::select(small, S(0.5) - th2 * (1.0 / 24.0) + th2 * th2 * (1.0 / 720.0), omc / th2s);
    c = simd::select(small, S(1.0 / 6.0) - th2 * (1.0 / 120.0) + th2 * th2 * (1.0 / 5040.0),
                     (S(1.0) - sn / th) / th2s);
  }
};
}  // namespace detail

/// exp(A) for A in so(3) (A = hat(ω)): I + a A + b A², a = sin θ/θ,
/// b = (1 − cos θ)/θ², θ = |ω| (detail::RodriguesCoefficients).
template <class S>
GroupMatrix<S, 3> so3_exp(const GroupMatrix<S, 3>& A) {
  const S wx = A(2, 1), wy = A(0, 2), wz = A(1, 0);
  const detail::RodriguesCoefficients<S> k(wx * wx + wy * wy + wz * wz);
  const GroupMatrix<S, 3> A2 = mul<S, 3>(A, A);
  // mutant: the second-order term of Rodrigues' formula on lanes with the wrong sign
  const S b = NHDIFF_MUTANT("batch_so3_exp_sign") ? S(-1.0) * k.b : k.b;
  GroupMatrix<S, 3> E;
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q) E(r, q) = S(r == q ? 1.0 : 0.0) + k.a * A(r, q) + b * A2(r, q);
  return E;
}

/// exp of [[ω̂, v], [0, 0]] ∈ se(2), ω̂ = [[0, −ω], [ω, 0]]: the rotation by
/// ω, cos ω = 1 − bω², sin ω = aω, and the translation V v,
/// V = [[a, −bω], [bω, a]].
template <class S>
GroupMatrix<S, 3> se2_exp(const GroupMatrix<S, 3>& A) {
  const S w = A(1, 0);
  const detail::RodriguesCoefficients<S> k(w * w);
  const S cw = S(1.0) - k.b * w * w, sw = k.a * w, bw = k.b * w;
  const S v1 = A(0, 2), v2 = A(1, 2);
  GroupMatrix<S, 3> E;
  E(0, 0) = cw;
  E(0, 1) = -sw;
  E(0, 2) = k.a * v1 - bw * v2;
  E(1, 0) = sw;
  E(1, 1) = cw;
  E(1, 2) = bw * v1 + k.a * v2;
  E(2, 0) = S(0.0);
  E(2, 1) = S(0.0);
  E(2, 2) = S(1.0);
  return E;
}

/// exp of [[ω̂, v], [0, 0]] ∈ se(3): R = I + a ω̂ + b ω̂², translation V v,
/// V = I + b ω̂ + c ω̂², c = (θ − sin θ)/θ³.
template <class S>
GroupMatrix<S, 4> se3_exp(const GroupMatrix<S, 4>& A) {
  GroupMatrix<S, 3> W;
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q) W(r, q) = A(r, q);
  const detail::RodriguesCoefficients<S> k(W(2, 1) * W(2, 1) + W(0, 2) * W(0, 2) +
                                           W(1, 0) * W(1, 0));
  const GroupMatrix<S, 3> W2 = mul<S, 3>(W, W);
  GroupMatrix<S, 4> E;
  for (int r = 0; r < 3; ++r) {
    S t = S(0.0);
    for (int q = 0; q < 3; ++q) {
      const S id = S(r == q ? 1.0 : 0.0);
      E(r, q) = id + k.a * W(r, q) + k.b * W2(r, q);
      t += (id + k.b * W(r, q) + k.c * W2(r, q)) * A(q, 3);
    }
    E(r, 3) = t;
  }
  E(3, 0) = S(0.0);
  E(3, 1) = S(0.0);
  E(3, 2) = S(0.0);
  E(3, 3) = S(1.0);
  return E;
}

/// exp(A) by the Taylor series of degree 14 of exp(A/2^s), squared s times,
/// s the smallest count with ‖A‖_∞/2^s ≤ 1/2 over all finite lanes (the
/// remainder is below (1/2)^15/15! ≈ 2e-17 relative).
template <class S, int N>
GroupMatrix<S, N> taylor_exp(const GroupMatrix<S, N>& A) {
  using std::abs;
  S nrm = S(0.0);
  for (int r = 0; r < N; ++r) {
    S row = abs(A(r, 0));
    for (int c = 1; c < N; ++c) row += abs(A(r, c));
    nrm = simd::select(row > nrm, row, nrm);
  }
  const double n = lane_max_finite(nrm);
  const int sq = n > 0.5 ? static_cast<int>(std::ceil(std::log2(n / 0.5))) : 0;
  const double scale = std::ldexp(1.0, -sq);
  GroupMatrix<S, N> B;
  for (int r = 0; r < N; ++r)
    for (int c = 0; c < N; ++c) B(r, c) = scale * A(r, c);
  // Horner: E = I + B(I + B/2(I + B/3(…(I + B/14)))).
  GroupMatrix<S, N> E = identity<S, N>();
  for (int k = 14; k >= 1; --k) {
    GroupMatrix<S, N> BE = mul<S, N>(B, E);
    for (int r = 0; r < N; ++r)
      for (int c = 0; c < N; ++c) E(r, c) = S(r == c ? 1.0 : 0.0) + (1.0 / k) * BE(r, c);
  }
  for (int i = 0; i < sq; ++i) E = mul<S, N>(E, E);
  return E;
}

/// The group exponential of kind K.
template <GroupKind K, class S, int N>
GroupMatrix<S, N> exp(const GroupMatrix<S, N>& A) {
  if constexpr (K == GroupKind::so3) {
    static_assert(N == 3, "GroupKind::so3 needs 3×3 matrices");
    return so3_exp<S>(A);
  } else if constexpr (K == GroupKind::se2) {
    static_assert(N == 3, "GroupKind::se2 needs 3×3 matrices");
    return se2_exp<S>(A);
  } else if constexpr (K == GroupKind::se3) {
    static_assert(N == 4, "GroupKind::se3 needs 4×4 matrices");
    return se3_exp<S>(A);
  } else {
    return taylor_exp<S, N>(A);
  }
}

}  // namespace group

/// The constants and the embedding fields of a group model from its algebra
/// fields (see the header comment).  Derived defines drift_algebra and
/// noise_algebra.
template <class Derived, int N, int K, GroupKind G = GroupKind::general>
struct LeftInvariantModel {
  static constexpr int group_n = N;
  static constexpr int dim = N * N;
  static constexpr int noise_dim = K;
  static constexpr NoiseClass noise_class = NoiseClass::general;
  static constexpr Calculus calculus = Calculus::stratonovich;
  static constexpr GroupKind group_kind = G;

  /// vec(g ξ_0(t, g)).
  template <class S, class T>
  Eigen::Matrix<S, N * N, 1> drift(const T& t, const Eigen::Matrix<S, N * N, 1>& x) const {
    const GroupMatrix<S, N> g = group::unvec<N>(x);
    const GroupMatrix<S, N> v = group::mul<S, N>(g, self().drift_algebra(t, g));
    Eigen::Matrix<S, N * N, 1> out;
    for (int c = 0; c < N; ++c)
      for (int r = 0; r < N; ++r) out(r + N * c) = v(r, c);
    return out;
  }
  /// Column j = vec(g ξ_j(t, g)).
  template <class S, class T>
  Eigen::Matrix<S, N * N, K> noise(const T& t, const Eigen::Matrix<S, N * N, 1>& x) const {
    const GroupMatrix<S, N> g = group::unvec<N>(x);
    Eigen::Matrix<S, N * N, K> B;
    for (int j = 0; j < K; ++j) {
      const GroupMatrix<S, N> v = group::mul<S, N>(g, self().noise_algebra(t, g, j));
      for (int c = 0; c < N; ++c)
        for (int r = 0; r < N; ++r) B(r + N * c, j) = v(r, c);
    }
    return B;
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace nhdiff::stochastic
