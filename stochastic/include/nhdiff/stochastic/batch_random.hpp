#pragma once
// Counter-based normals for the batch engine: Philox4x32-10 evaluated for
// many counters at once (plain loops over lanes that the compiler turns into
// vector code) and a Box–Muller transform on SIMD batches.
//
// The normals of path p at grid step s are a pure function of
// (seed, p, s, stream): normal pair j (normals 2j and 2j+1) comes from one
// Philox4x32-10 call with
//     counter = (lo32(p), hi32(p), s, (stream << 16) | j),   key = (lo32(seed), hi32(seed)).
// The four 32-bit outputs (r0, r1, r2, r3) give two uniforms with 52 random
// bits, u = (k + ½)·2⁻⁵² ∈ (0, 1) with k = r0·2²⁰ + ⌊r1 / 2¹²⌋ (and r2, r3
// for the second), and
//     z_{2j} = √(−2 log u₁) cos(2π(u₂ − ½)),   z_{2j+1} = √(−2 log u₁) sin(2π(u₂ − ½)).
// This is a different stream from Philox::normals (brownian.hpp, Philox4x64
// with Random123's Box–Muller): the batch engine's statistics agree with the
// type-erased engine's in distribution, not path by path.
//
// The bits and the logarithm (log_positive, plain code) are identical
// whatever the lane count; sin and cos are xsimd's for batches and the C
// library's for S = double, so a batch run and the scalar reference
// (S = double) agree to rounding.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__AVX2__) || defined(__SSE2__)
#include <immintrin.h>
#endif

#include "nhdiff/mutation.hpp"
#include "nhdiff/stochastic/simd.hpp"

namespace nhdiff::stochastic {

/// Philox4x32 constants (Salmon et al. 2011; as in Random123).
inline constexpr std::uint32_t kPhiloxM0 = 0xD2511F53u, kPhiloxM1 = 0xCD9E8D57u;
inline constexpr std::uint32_t kPhiloxW0 = 0x9E3779B9u, kPhiloxW1 = 0xBB67AE85u;

/// Philox4x32-10 on L counters in place: c[w][l] is word w of lane l.  Equal
/// bit for bit to r123::Philox4x32 (tested), one key for all lanes.
namespace detail {
/// Plain Philox4x32-10 on L lanes (any instruction set; the compiler
/// vectorises the lane loop, with a pack/unpack around every multiply).
template <int L>
inline void philox4x32_10_generic(std::uint32_t (&c)[4][L], std::uint32_t k0, std::uint32_t k1) {
  for (int l = 0; l < L; ++l) {
    std::uint32_t x0 = c[0][l], x1 = c[1][l], x2 = c[2][l], x3 = c[3][l];
    std::uint32_t a = k0, b = k1;
#pragma GCC unroll 10
    for (int r = 0; r < 10; ++r) {
      const std::uint64_t p0 = static_cast<std::uint64_t>(kPhiloxM0) * x0;
      const std::uint64_t p1 = static_cast<std::uint64_t>(kPhiloxM1) * x2;
      const std::uint32_t n0 = static_cast<std::uint32_t>(p1 >> 32) ^ x1 ^ a;
      const std::uint32_t n2 = static_cast<std::uint32_t>(p0 >> 32) ^ x3 ^ b;
      x1 = static_cast<std::uint32_t>(p1);
      x3 = static_cast<std::uint32_t>(p0);
      x0 = n0;
      x2 = n2;
      a += kPhiloxW0;
      b += kPhiloxW1;
    }
    c[0][l] = x0;
    c[1][l] = x1;
    c[2][l] = x2;
    c[3][l] = x3;
  }
}

#if defined(__AVX2__) || defined(__SSE2__)
/// 32-bit lanes of one SSE2 or AVX2 register; mulhilo of all lanes from two
/// vpmuludq (even lanes, then odd lanes shifted down) recombined with
/// shifts and masks.
struct PhiloxReg {
#if defined(__AVX2__)
  using V = __m256i;
  static constexpr int lanes = 8;
  static V load(const std::uint32_t* p) {
    return _mm256_loadu_si256(reinterpret_cast<const V*>(p));
  }
  static void store(V v, std::uint32_t* p) { _mm256_storeu_si256(reinterpret_cast<V*>(p), v); }
  static V set1(std::uint32_t x) { return _mm256_set1_epi32(static_cast<int>(x)); }
  static V set1_64(std::uint64_t x) { return _mm256_set1_epi64x(static_cast<long long>(x)); }
  static V mul(V a, V b) { return _mm256_mul_epu32(a, b); }
  static V srl64(V a) { return _mm256_srli_epi64(a, 32); }
  static V sll64(V a) { return _mm256_slli_epi64(a, 32); }
  static V band(V a, V b) { return _mm256_and_si256(a, b); }
  static V bor(V a, V b) { return _mm256_or_si256(a, b); }
  static V bxor(V a, V b) { return _mm256_xor_si256(a, b); }
#else
  using V = __m128i;
  static constexpr int lanes = 4;
  static V load(const std::uint32_t* p) { return _mm_loadu_si128(reinterpret_cast<const V*>(p)); }
  static void store(V v, std::uint32_t* p) { _mm_storeu_si128(reinterpret_cast<V*>(p), v); }
  static V set1(std::uint32_t x) { return _mm_set1_epi32(static_cast<int>(x)); }
  static V set1_64(std::uint64_t x) { return _mm_set1_epi64x(static_cast<long long>(x)); }
  static V mul(V a, V b) { return _mm_mul_epu32(a, b); }
  static V srl64(V a) { return _mm_srli_epi64(a, 32); }
  static V sll64(V a) { return _mm_slli_epi64(a, 32); }
  static V band(V a, V b) { return _mm_and_si128(a, b); }
  static V bor(V a, V b) { return _mm_or_si128(a, b); }
  static V bxor(V a, V b) { return _mm_xor_si128(a, b); }
#endif
  /// hi, lo of m·x in every 32-bit lane (m broadcast in the even lanes).
  static void mulhilo(V m, V x, V& hi, V& lo) {
    const V lo_mask = set1_64(0x00000000FFFFFFFFull), hi_mask = set1_64(0xFFFFFFFF00000000ull);
    const V pe = mul(x, m);         // lanes 0, 2, …: 64-bit products
    const V po = mul(srl64(x), m);  // lanes 1, 3, …
    hi = bor(srl64(pe), band(po, hi_mask));
    lo = bor(band(pe, lo_mask), sll64(po));
  }
};

template <int L>
inline void philox4x32_10_simd(std::uint32_t (&c)[4][L], std::uint32_t k0, std::uint32_t k1) {
  using R = PhiloxReg;
  using V = R::V;
  const V m0 = R::set1_64(kPhiloxM0), m1 = R::set1_64(kPhiloxM1);
  for (int l = 0; l < L; l += R::lanes) {
    V x0 = R::load(&c[0][l]), x1 = R::load(&c[1][l]), x2 = R::load(&c[2][l]),
      x3 = R::load(&c[3][l]);
    std::uint32_t a = k0, b = k1;
    for (int r = 0; r < 10; ++r) {
      V hi0, lo0, hi1, lo1;
      R::mulhilo(m0, x0, hi0, lo0);
      R::mulhilo(m1, x2, hi1, lo1);
      x0 = R::bxor(R::bxor(hi1, x1), R::set1(a));
      x2 = R::bxor(R::bxor(hi0, x3), R::set1(b));
      x1 = lo1;
      x3 = lo0;
      a += kPhiloxW0;
      b += kPhiloxW1;
    }
    R::store(x0, &c[0][l]);
    R::store(x1, &c[1][l]);
    R::store(x2, &c[2][l]);
    R::store(x3, &c[3][l]);
  }
}
#endif
}  // namespace detail

/// Philox4x32-10 on L counters in place: c[w][l] is word w of lane l.  Equal
/// bit for bit to r123::Philox4x32 (tested), one key for all lanes.  On
/// x86-64 the lanes go through SSE2 or AVX2 registers directly.
template <int L>
inline void philox4x32_10(std::uint32_t (&c)[4][L], std::uint32_t k0, std::uint32_t k1) {
#if defined(__AVX2__) || defined(__SSE2__)
  if constexpr (L % detail::PhiloxReg::lanes == 0) {
    detail::philox4x32_10_simd<L>(c, k0, k1);
    return;
  }
#endif
  detail::philox4x32_10_generic<L>(c, k0, k1);
}

/// (k + ½)·2⁻⁵² from the top 52 bits of (hi, lo), exactly, in (0, 1).
inline double uniform_open52(std::uint32_t hi, std::uint32_t lo) {
  const std::uint64_t k = (static_cast<std::uint64_t>(hi) << 20) | (lo >> 12);
  const std::uint64_t bits = 0x3FF0000000000000ull | k;  // 1 + k·2⁻⁵² ∈ [1, 2)
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return (d - 1.0) + 0x1p-53;
}

/// Natural logarithm of a positive, finite, normal double, branch-free so
/// that a loop over lanes vectorises (the C library's log is a call per
/// lane, xsimd's is several times slower than this).  The reduction and the
/// polynomial are fdlibm's (e_log.c): x = 2^e·m with m ∈ [√½, √2),
/// log m = f − s(f − R(s²))-form with s = f/(2 + f), f = m − 1; error below
/// 1 ulp (tested against std::log).
inline double log_positive(double x) {
  constexpr double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  constexpr double Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01,
                   Lg3 = 2.857142874366239149e-01, Lg4 = 2.222219843214978396e-01,
                   Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
                   Lg7 = 1.479819860511658591e-01;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  const std::uint64_t mant = bits & 0x000FFFFFFFFFFFFFull;
  // big = 2^52 exactly when the mantissa m = 1.mant ≥ √2 (its carry): then m/2.
  const std::uint64_t big = (mant + 0x00095F619980C433ull) & 0x0010000000000000ull;
  const double m = std::bit_cast<double>(mant | (0x3FF0000000000000ull ^ big));
  // exponent as a double, exactly: (2^52 + field + carry) − (2^52 + 1023)
  const double e = std::bit_cast<double>(((bits >> 52) + (big >> 52)) | 0x4330000000000000ull) -
                   4503599627371519.0;
  const double f = m - 1.0;
  const double hfsq = 0.5 * f * f, s = f / (2.0 + f), z = s * s, w = z * z;
  const double t1 = w * (Lg2 + w * (Lg4 + w * Lg6));
  const double t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
  const double R = t2 + t1;
  return e * ln2_hi - ((hfsq - (s * (hfsq + R) + e * ln2_lo)) - f);
}

/// Normals of the batch engine.  Lanes per Philox pass (a multiple of every
/// SIMD width in use).
class BatchNormals {
 public:
  static constexpr int kChunk = 16;

  explicit BatchNormals(std::uint64_t seed, std::uint32_t stream = 0)
      : k0_(static_cast<std::uint32_t>(seed)),
        k1_(static_cast<std::uint32_t>(seed >> 32)),
        stream_(stream) {}

  /// The k normals of paths p0 .. p0 + n − 1 at grid step `step`:
  /// out[j * stride + l] is normal j of path p0 + l.  n must be a multiple
  /// of kChunk; S (double or a batch) chooses the transcendental functions.
  template <class S>
  void generate(std::uint64_t p0, int n, std::uint64_t step, int k, double* out, int stride) const {
    if (NHDIFF_MUTANT("batch_philox_counter_reuse")) step = 0;  // mutant: step counter not advanced
    for (int j2 = 0; 2 * j2 < k; ++j2) {
      const bool second = 2 * j2 + 1 < k;
      double* z0 = out + static_cast<std::ptrdiff_t>(2 * j2) * stride;
      double* z1 = second ? out + static_cast<std::ptrdiff_t>(2 * j2 + 1) * stride : nullptr;
      for (int l0 = 0; l0 < n; l0 += kChunk) {
        std::uint32_t c[4][kChunk];
        for (int l = 0; l < kChunk; ++l) {
          const std::uint64_t p = p0 + static_cast<std::uint64_t>(l0 + l);
          c[0][l] = static_cast<std::uint32_t>(p);
          c[1][l] = static_cast<std::uint32_t>(p >> 32);
          c[2][l] = static_cast<std::uint32_t>(step);
          c[3][l] = (stream_ << 16) | static_cast<std::uint32_t>(j2);
        }
        philox4x32_10<kChunk>(c, k0_, k1_);
        alignas(64) double u1[kChunk], u2[kChunk];
        for (int l = 0; l < kChunk; ++l) {
          u1[l] = -2.0 * log_positive(uniform_open52(c[0][l], c[1][l]));
          u2[l] = uniform_open52(c[2][l], c[3][l]) - 0.5;
        }
        box_muller<S>(u1, u2, z0 + l0, second ? z1 + l0 : nullptr);
      }
    }
  }

  /// Box–Muller on kChunk lanes: z0 = r cos a, z1 = r sin a with
  /// r = √q, a = 2π u2, given q = −2 log u1 (u1 ∈ (0, 1)) and u2 ∈ (−½, ½).
  template <class S>
  static void box_muller(const double* q, const double* u2, double* z0, double* z1) {
    constexpr int W = simd::lanes<S>::value;
    static_assert(kChunk % W == 0, "kChunk must be a multiple of the batch width");
    using std::cos;
    using std::sin;
    using std::sqrt;
    constexpr double two_pi = 6.283185307179586476925286766559;
    for (int l = 0; l < kChunk; l += W) {
      const S a = simd::load<S>(q + l);
      const S b = simd::load<S>(u2 + l);
      const S r = sqrt(a);
      const S ang = two_pi * b;
      if constexpr (simd::is_batch_v<S>) {
        const auto sc = simd::sincos(ang);
        simd::store<S>(r * sc.second, z0 + l);
        if (z1) simd::store<S>(r * sc.first, z1 + l);
      } else {
        simd::store<S>(r * cos(ang), z0 + l);
        if (z1) simd::store<S>(r * sin(ang), z1 + l);
      }
    }
  }

 private:
  std::uint32_t k0_, k1_, stream_;
};

}  // namespace nhdiff::stochastic
