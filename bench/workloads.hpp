#pragma once
// The two benchmark workloads of issue #12 and a geometric Brownian motion,
// written once as StaticSde types (static_sde.hpp); the engine tests and
// bench/bench_engine.cpp share them.
//
// W1 "noisy wheels" (Stratonovich, Euler–Heun), q = (ψ1, ψ2, x, y, θ):
//   dq = −λ(t)((ρ+c)/R ξ1 + (ρ−c)/R ξ2) dt + √D1 ξ1 ∘ dW¹ + √D2 ξ2 ∘ dW²,
//   ξ1 = (1, 0, −(R/2) cos θ, −(R/2) sin θ, −R/(2c)),
//   ξ2 = (0, 1, −(R/2) cos θ, −(R/2) sin θ,  R/(2c)),
//   λ(t) = 2t before t1 = √(π/2), 2(t − T)/(t1 − T) after, T = 3π/2 + √(π/2).
// W2 snakeboard (Itô, Euler–Maruyama), X = (φ, ψ, x, y, θ): see Snakeboard.
#include <cmath>
#include <numbers>
#include <vector>

#include "nhdiff/stochastic/static_sde.hpp"

namespace nhdiff::workloads {

using stochastic::Calculus;
using stochastic::NoiseClass;

struct NoisyWheels {
  static constexpr int dim = 5;
  static constexpr int noise_dim = 2;
  static constexpr NoiseClass noise_class = NoiseClass::general;
  static constexpr Calculus calculus = Calculus::stratonovich;

  double rho = 1.0, D1 = 1.2, D2 = 0.8, R = 0.3, c = 0.1;
  static double t1() { return std::sqrt(std::numbers::pi / 2); }
  static double t_end() { return 1.5 * std::numbers::pi + std::sqrt(std::numbers::pi / 2); }
  static Eigen::Matrix<double, 5, 1> start() {
    Eigen::Matrix<double, 5, 1> q0;
    q0 << 0.0, 0.0, 1.0, 0.0, std::numbers::pi / 2;
    return q0;
  }
  std::vector<double> breakpoints() const { return {t1()}; }

  /// The control λ(t) (a function of t only, so it may branch).
  template <class T>
  static T lambda(const T& t) {
    const double a = t1(), T1 = t_end();
    return nhdiff::simd::select(t < a, T(2.0 * t), T(2.0 * (t - T1) / (a - T1)));
  }

  template <class S, class T>
  Eigen::Matrix<S, 5, 1> drift(const T& t, const Eigen::Matrix<S, 5, 1>& q) const {
    const auto [s, co] = nhdiff::simd::sincos(q(4));
    return drift_at(t, s, co);
  }
  template <class S, class T>
  Eigen::Matrix<S, 5, 2> noise(const T&, const Eigen::Matrix<S, 5, 1>& q) const {
    const auto [s, co] = nhdiff::simd::sincos(q(4));
    return noise_at(s, co);
  }
  /// Both at once, sin θ and cos θ computed once.
  template <class S, class T>
  stochastic::Coefficients<NoisyWheels, S> coefficients(const T& t,
                                                        const Eigen::Matrix<S, 5, 1>& q) const {
    const auto [s, co] = nhdiff::simd::sincos(q(4));
    return {drift_at(t, s, co), noise_at(s, co)};
  }

 private:
  template <class S, class T>
  Eigen::Matrix<S, 5, 1> drift_at(const T& t, const S& s, const S& co) const {
    const T lam = lambda(t);
    const S l1 = S(-lam * ((rho + c) / R)), l2 = S(-lam * ((rho - c) / R));
    const S sum = l1 + l2;
    Eigen::Matrix<S, 5, 1> out;
    out << l1, l2, (-0.5 * R) * co * sum, (-0.5 * R) * s * sum, (R / (2 * c)) * (l2 - l1);
    return out;
  }
  template <class S>
  Eigen::Matrix<S, 5, 2> noise_at(const S& s, const S& co) const {
    const double a1 = std::sqrt(D1), a2 = std::sqrt(D2);
    const S hx = (-0.5 * R) * co, hy = (-0.5 * R) * s;
    Eigen::Matrix<S, 5, 2> B;
    B(0, 0) = S(a1), B(1, 0) = S(0.0), B(2, 0) = a1 * hx, B(3, 0) = a1 * hy;
    B(4, 0) = S(-a1 * R / (2 * c));
    B(0, 1) = S(0.0), B(1, 1) = S(a2), B(2, 1) = a2 * hx, B(3, 1) = a2 * hy;
    B(4, 1) = S(a2 * R / (2 * c));
    return B;
  }
};

/// W2: stochastic snakeboard (Itô), X = (φ, ψ, x, y, θ):
///   a = −r cos φ (cos(θ−φ) + cos(θ+φ)) = −2r cos²φ cos θ,
///   b = −r cos φ (sin(θ−φ) + sin(θ+φ)) = −2r cos²φ sin θ,  c = sin 2φ,
///   ε = m(a² + b²) + K c², η = Jψ(1 − Jψ c²/ε), K = Jθ + Jψ + Jφ,
///   drift (u_φ′, u_ψ′, −Jψ a c u_ψ′/ε, −Jψ b c u_ψ′/ε, −Jψ c² u_ψ′/ε),
///   noise σ (Jφ^{−½} ∂φ,  η^{−½}(∂ψ − Jψ (c/ε)(a ∂x + b ∂y + c ∂θ))),
///   u_φ = ½ sin 2t, u_ψ = sin 2t.
struct Snakeboard {
  static constexpr int dim = 5;
  static constexpr int noise_dim = 2;
  static constexpr NoiseClass noise_class = NoiseClass::general;
  static constexpr Calculus calculus = Calculus::ito;

  double r = 0.5, m = 1.0, Jphi = 0.2, Jpsi = 0.1, Jtheta = 0.3, sigma = 0.3;
  static Eigen::Matrix<double, 5, 1> start() {
    Eigen::Matrix<double, 5, 1> x0;
    x0 << 0.1, 0.0, 0.0, 0.0, 0.5;
    return x0;
  }

  template <class S>
  struct Geometry {
    S a, b, c, eps;
  };
  template <class S>
  Geometry<S> geometry(const Eigen::Matrix<S, 5, 1>& x) const {
    const auto [sp, cp] = nhdiff::simd::sincos(x(0));
    const auto [st, ct] = nhdiff::simd::sincos(x(4));
    const double K = Jtheta + Jpsi + Jphi;
    const S cp2 = cp * cp;
    const S a = (-2.0 * r) * cp2 * ct, b = (-2.0 * r) * cp2 * st, c = 2.0 * sp * cp;
    return {a, b, c, m * (a * a + b * b) + K * (c * c)};
  }

  template <class S, class T>
  Eigen::Matrix<S, 5, 1> drift(const T& t, const Eigen::Matrix<S, 5, 1>& x) const {
    return drift_at(t, geometry(x));
  }
  template <class S, class T>
  Eigen::Matrix<S, 5, 2> noise(const T&, const Eigen::Matrix<S, 5, 1>& x) const {
    return noise_at(geometry(x));
  }
  /// Both at once, the geometry (two sincos) computed once.
  template <class S, class T>
  stochastic::Coefficients<Snakeboard, S> coefficients(const T& t,
                                                       const Eigen::Matrix<S, 5, 1>& x) const {
    const Geometry<S> g = geometry(x);
    return {drift_at(t, g), noise_at(g)};
  }

 private:
  template <class S, class T>
  Eigen::Matrix<S, 5, 1> drift_at(const T& t, const Geometry<S>& g) const {
    using std::cos;
    const T uphi_d = cos(2.0 * t), upsi_d = 2.0 * cos(2.0 * t);
    const S k = (-Jpsi * upsi_d) * g.c / g.eps;
    Eigen::Matrix<S, 5, 1> out;
    out << S(uphi_d), S(upsi_d), k * g.a, k * g.b, k * g.c;
    return out;
  }
  template <class S>
  Eigen::Matrix<S, 5, 2> noise_at(const Geometry<S>& g) const {
    using std::sqrt;
    const S eta = Jpsi * (1.0 - Jpsi * g.c * g.c / g.eps);
    const S s2 = sigma / sqrt(eta);
    const S k = -Jpsi * g.c / g.eps;
    Eigen::Matrix<S, 5, 2> B;
    B(0, 0) = S(sigma / std::sqrt(Jphi)), B(1, 0) = S(0.0), B(2, 0) = S(0.0), B(3, 0) = S(0.0);
    B(4, 0) = S(0.0);
    B(0, 1) = S(0.0), B(1, 1) = s2, B(2, 1) = s2 * k * g.a, B(3, 1) = s2 * k * g.b;
    B(4, 1) = s2 * k * g.c;
    return B;
  }
};

/// Geometric Brownian motion dX = μX dt + σX ∘ dW (Stratonovich), with
/// E X_T = x0 exp((μ + σ²/2) T).
struct Gbm {
  static constexpr int dim = 1;
  static constexpr int noise_dim = 1;
  static constexpr NoiseClass noise_class = NoiseClass::scalar;
  static constexpr Calculus calculus = Calculus::stratonovich;
  double mu = 0.1, sigma = 0.4;
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> drift(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return Eigen::Matrix<S, 1, 1>(mu * x(0));
  }
  template <class S, class T>
  Eigen::Matrix<S, 1, 1> noise(const T&, const Eigen::Matrix<S, 1, 1>& x) const {
    return Eigen::Matrix<S, 1, 1>(sigma * x(0));
  }
  /// Positive half-line (a mask for every scalar).
  template <class S>
  auto in_domain(const Eigen::Matrix<S, 1, 1>& x) const {
    return x(0) > S(0.0);
  }
};

/// trig5, the diagonal-noise benchmark of bench_schemes (Stratonovich):
///   dx_i = (sin x_{i+1 mod 5} − 0.1 x_i) dt + (0.3 + 0.2 cos x_i) ∘ dW_i,
/// x0 = (0.3, …, 0.3).  Every scheme runs it (srk15 included).
template <int D = 5, bool Lanes = true>
struct Trig5Of {
  // The same equation with static (D = 5) or runtime (D = Eigen::Dynamic)
  // dimensions, on SIMD lanes or (Lanes = false) one path at a time: the
  // rows of bench_engine's model-dimensions table.
  static constexpr bool simd_lanes = Lanes;
  static constexpr int dim = D;
  static constexpr int noise_dim = D;
  static constexpr NoiseClass noise_class = NoiseClass::diagonal;
  static constexpr Calculus calculus = Calculus::stratonovich;
  int runtime_dim() const { return 5; }
  int runtime_noise_dim() const { return 5; }
  static Eigen::Matrix<double, D, 1> start() {
    return Eigen::Matrix<double, D, 1>::Constant(5, 0.3);
  }
  template <class S, class T>
  Eigen::Matrix<S, D, 1> drift(const T&, const Eigen::Matrix<S, D, 1>& x) const {
    using std::sin;
    Eigen::Matrix<S, D, 1> v = stochastic::new_state<S>(*this);
    for (int i = 0; i < 5; ++i) v(i) = sin(x((i + 1) % 5)) - 0.1 * x(i);
    return v;
  }
  template <class S, class T>
  Eigen::Matrix<S, D, D> noise(const T&, const Eigen::Matrix<S, D, 1>& x) const {
    using std::cos;
    Eigen::Matrix<S, D, D> B = stochastic::new_noise<S>(*this);
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) B(i, j) = S(0.0);
    for (int i = 0; i < 5; ++i) B(i, i) = 0.3 + 0.2 * cos(x(i));
    return B;
  }
};
using Trig5 = Trig5Of<>;

}  // namespace nhdiff::workloads
