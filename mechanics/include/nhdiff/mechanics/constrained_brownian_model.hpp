#pragma once
// Constrained Brownian motion of a G-Chaplygin system as a model
// (stochastic/model.hpp) for the batch engine: the equation of
// constrained_brownian.hpp,
//     δq = X_0 δt + Σ_a X_a ∘ δW^a,   X_a = H u_a,   X_0 = −½ Σ_a Π ∇_{X_a} X_a,
// (u_a) the Gram–Schmidt frame of μ0 = Hᵀ μ H, H the horizontal lift,
// Π = H μ0⁻¹ Hᵀ μ, computed with the lane-safe algebra of
// stochastic/lane_linalg.hpp, so that it runs on SIMD lanes (S =
// simd::Batch) and under forward duals of them:
//   H:  the fibre block A_F of the connection solved by Gaussian elimination
//       with the pivot chosen lane by lane (no comparison of a batch);
//   u:  Gram–Schmidt in μ0 (square roots, no branch);
//   Π:  Cholesky of μ0 without pivoting (μ0 is SPD);
//   ∇:  the drift needs no Christoffel symbols and no μ⁻¹: Π applies μ
//       first, and μ Γ(X, X) = (Dμ[X]) X − ½ ∇_q(Xᵀ μ X)|_X fixed, so
//       X_0 = −½ H μ0⁻¹ Hᵀ Σ_a [μ (DX_a) X_a + (Dμ[X_a]) X_a − ½ g_a],
//       g_a(l) = X_aᵀ (∂_l μ) X_a: m dual passes of the noise along the X_a,
//       m dual passes of μ along the X_a and n along the coordinates.
// A lane whose fibre block is singular or whose μ0 loses rank turns
// non-finite and is stopped by the engine with that reason; the other
// lanes go on.  Nothing here pivots on a value, so no derivative is lost.
//
// The system's metric<S> and connection<S> must compile for the batch type
// and its duals (no branch on a coordinate value: use simd::select); the
// built-in systems do.  N and Mb are the dimensions of Q and of the base
// when known at compile time: then every intermediate of the construction
// is fixed-size (only the system's own metric and connection return
// dynamic-size matrices); with Eigen::Dynamic the same code runs on
// heap-sized ones.  mechanics/tests/test_cbm_model.cpp checks the
// model against constrained_brownian_sde (the scalar route) point by point.
#include <Eigen/Core>
#include <array>
#include <type_traits>
#include <vector>

#include "nhdiff/geometry/autodiff.hpp"
#include "nhdiff/geometry/types.hpp"
#include "nhdiff/mutation.hpp"
#include "nhdiff/stochastic/lane_linalg.hpp"
#include "nhdiff/stochastic/model.hpp"

namespace nhdiff::mechanics {

template <class Sys, int N = Eigen::Dynamic, int Mb = Eigen::Dynamic>
struct ConstrainedBrownianModel {
  static constexpr bool batch_flatten = false;  // the system's dynamic-size functors
  static constexpr int dim = N;
  static constexpr int noise_dim = Mb;
  static constexpr stochastic::NoiseClass noise_class = stochastic::NoiseClass::general;
  static constexpr stochastic::Calculus calculus = stochastic::Calculus::stratonovich;
  /// The fibre dimension when both are known.
  static constexpr int K = (N == Eigen::Dynamic || Mb == Eigen::Dynamic) ? Eigen::Dynamic : N - Mb;
  template <class S>
  using MatNN = Eigen::Matrix<S, N, N>;
  template <class S>
  using MatNM = Eigen::Matrix<S, N, Mb>;
  template <class S>
  using MatMM = Eigen::Matrix<S, Mb, Mb>;
  template <class S>
  using VecN = Eigen::Matrix<S, N, 1>;

  Sys sys;
  int runtime_dim() const { return sys.dim_q(); }
  int runtime_noise_dim() const { return sys.dim_base(); }

  /// H(q), n × m: [I_m; −A_F⁻¹ A_B] (intermediates of static size where
  /// N and Mb are).
  template <class S>
  MatNM<S> horizontal_lift(const Vec<S>& q) const {
    const int n = sys.dim_q(), m = sys.dim_base(), k = sys.dim_group();
    const Mat<S> A = sys.template connection<S>(q);
    auto AF = stochastic::lane::sized<Eigen::Matrix<S, K, K>>(k, k);
    auto AB = stochastic::lane::sized<Eigen::Matrix<S, K, Mb>>(k, m);
    for (int r = 0; r < k; ++r) {
      for (int c = 0; c < k; ++c) AF(r, c) = A(r, m + c);
      for (int c = 0; c < m; ++c) AB(r, c) = A(r, c);
    }
    const Eigen::Matrix<S, K, Mb> Hb = stochastic::lane::solve(AF, AB);
    auto H = stochastic::lane::sized<MatNM<S>>(n, m);
    for (int r = 0; r < m; ++r)
      for (int c = 0; c < m; ++c) H(r, c) = S(r == c ? 1.0 : 0.0);
    for (int r = 0; r < k; ++r)
      for (int c = 0; c < m; ++c) H(m + r, c) = -Hb(r, c);
    return H;
  }

  /// The frame X = H U (column a = X_a).
  template <class S>
  MatNM<S> frame(const Vec<S>& q) const {
    const MatNM<S> H = horizontal_lift(q);
    const MatNN<S> mu = sys.template metric<S>(q);
    const MatMM<S> mu0 = stochastic::lane::tmul(H, stochastic::lane::mul(mu, H));
    return stochastic::lane::mul(H, stochastic::lane::gram_schmidt(mu0));
  }

  /// X_0(q); with `frame_out`, also the frame X it is built from.
  template <class S>
  VecN<S> drift_dynamic(const Vec<S>& q, MatNM<S>* frame_out = nullptr) const {
    using D = ad::Dual<S>;
    const int n = sys.dim_q(), m = sys.dim_base();
    const MatNM<S> H = horizontal_lift(q);
    const MatNN<S> mu = sys.template metric<S>(q);
    const MatMM<S> mu0 = stochastic::lane::tmul(H, stochastic::lane::mul(mu, H));
    const MatNM<S> X = stochastic::lane::mul(H, stochastic::lane::gram_schmidt(mu0));
    if (frame_out) *frame_out = X;
    // ∂_l μ, l = 1..n (shared by every X_a).
    std::conditional_t<N == Eigen::Dynamic, std::vector<MatNN<S>>,
                       std::array<MatNN<S>, (N > 0 ? N : 1)>>
        dmu;
    if constexpr (N == Eigen::Dynamic) dmu.resize(static_cast<std::size_t>(n));
    Vec<D> qd(n);
    for (int l = 0; l < n; ++l) {
      for (int i = 0; i < n; ++i) qd(i) = D(q(i), S(i == l ? 1.0 : 0.0));
      const Mat<D> md = sys.template metric<D>(qd);
      MatNN<S>& d = dmu[static_cast<std::size_t>(l)];
      if constexpr (N == Eigen::Dynamic) d.resize(n, n);
      for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) d(r, c) = md(r, c).d;
    }
    auto w = stochastic::lane::sized<VecN<S>>(n, 1);  // Σ_a [μ (DX_a) X_a + (Dμ[X_a]) X_a − ½ g_a]
    for (int i = 0; i < n; ++i) w(i) = S(0.0);
    for (int a = 0; a < m; ++a) {
      for (int i = 0; i < n; ++i) qd(i) = D(q(i), X(i, a));
      const Eigen::Matrix<D, N, Mb> Xd = frame<D>(qd);  // its dual part, column a: (DX_a) X_a
      for (int i = 0; i < n; ++i) {
        S v = S(0.0);
        for (int j = 0; j < n; ++j) {
          S dmux = S(0.0);  // (Dμ[X_a])_{ij} = Σ_l ∂_l μ_ij X_a^l
          for (int l = 0; l < n; ++l) dmux += dmu[static_cast<std::size_t>(l)](i, j) * X(l, a);
          v += mu(i, j) * Xd(j, a).d + dmux * X(j, a);
        }
        S g = S(0.0);  // X_aᵀ (∂_i μ) X_a
        for (int r = 0; r < n; ++r)
          for (int c = 0; c < n; ++c)
            g += X(r, a) * dmu[static_cast<std::size_t>(i)](r, c) * X(c, a);
        w(i) += v - 0.5 * g;
      }
    }
    // X_0 = −½ H μ0⁻¹ Hᵀ w.
    auto Htw = stochastic::lane::sized<Eigen::Matrix<S, Mb, 1>>(m, 1);
    for (int c = 0; c < m; ++c) {
      S v = S(0.0);
      for (int i = 0; i < n; ++i) v += H(i, c) * w(i);
      Htw(c) = v;
    }
    const Eigen::Matrix<S, Mb, 1> z = stochastic::lane::spd_solve(mu0, Htw);
    auto out = stochastic::lane::sized<VecN<S>>(n, 1);
    const double half = NHDIFF_MUTANT("cbm_drift_half") ? -1.0 : -0.5;
    for (int i = 0; i < n; ++i) {
      S v = S(0.0);
      for (int c = 0; c < m; ++c) v += H(i, c) * z(c);
      out(i) = half * v;
    }
    return out;
  }

  template <class S, class T>
  Eigen::Matrix<S, N, 1> drift(const T&, const Eigen::Matrix<S, N, 1>& q) const {
    const Vec<S> qv = q;
    return drift_dynamic<S>(qv);
  }
  template <class S, class T>
  Eigen::Matrix<S, N, Mb> noise(const T&, const Eigen::Matrix<S, N, 1>& q) const {
    const Vec<S> qv = q;
    return frame<S>(qv);
  }
  /// Drift and noise together (what the schemes ask for at every stage): the
  /// frame the drift is built from is the noise, so it is computed once.
  template <class S, class T>
  stochastic::Coefficients<ConstrainedBrownianModel, S> coefficients(
      const T&, const Eigen::Matrix<S, N, 1>& q) const {
    const Vec<S> qv = q;
    stochastic::Coefficients<ConstrainedBrownianModel, S> c;
    MatNM<S> X;
    c.drift = drift_dynamic<S>(qv, &X);
    c.noise = X;
    return c;
  }
};

/// The model of sys with its dimensions taken at run time.
template <class Sys>
ConstrainedBrownianModel<Sys> constrained_brownian_model(const Sys& sys) {
  return ConstrainedBrownianModel<Sys>{sys};
}

}  // namespace nhdiff::mechanics
