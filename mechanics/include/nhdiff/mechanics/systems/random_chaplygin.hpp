#pragma once
// A seeded random abelian Chaplygin system on Q = T² × R² (G = R²
// translating the fibre coordinates f = (f1, f2)), used for identity checks
// at generic data and exposed as the built-in system `random_chaplygin`:
//
//   μ(q) = B(x)ᵀB(x) + c·I (4×4, non-diagonal, depends on x only, so G acts
//          by isometries),  B_ij(x) = δ_ij + ε b_ij sin(k_ij·x + φ_ij),
//   A(q) = [a(x) | I₂],  a_ij(x) = ε a0_ij cos(k'_ij·x + φ'_ij),
//
// with integer frequency vectors k, k' (so that everything is 2π-periodic
// in x).  Its β is generically NOT closed, so it has no preserved measure:
// the further system "whose β is not closed" of the mechanics issue.
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff::mechanics {

class ChaplyginModel;

struct RandomChaplyginSystem {
  /// metric and connection take SIMD batches (the batch engine runs it on lanes)
  static constexpr bool simd_lanes = true;
  double eps = 0.4;
  double c = 0.5;
  MatX b, phi, a0, phi2;            // 4×4, 4×4, 2×2, 2×2
  std::vector<Eigen::Vector2d> k;   // 16 frequency vectors for B
  std::vector<Eigen::Vector2d> k2;  // 4 frequency vectors for a

  static RandomChaplyginSystem sample(std::uint64_t seed, double eps = 0.4) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.0, 6.283185307179586);
    std::uniform_int_distribution<int> K(-2, 2);
    RandomChaplyginSystem s;
    s.eps = eps;
    s.b.resize(4, 4);
    s.phi.resize(4, 4);
    s.a0.resize(2, 2);
    s.phi2.resize(2, 2);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        s.b(i, j) = U(rng);
        s.phi(i, j) = P(rng);
        Eigen::Vector2d kk(K(rng), K(rng));
        if (kk.squaredNorm() == 0) kk(0) = 1;
        s.k.push_back(kk);
      }
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        s.a0(i, j) = U(rng);
        s.phi2(i, j) = P(rng);
        Eigen::Vector2d kk(K(rng), K(rng));
        if (kk.squaredNorm() == 0) kk(1) = 1;
        s.k2.push_back(kk);
      }
    return s;
  }

  int dim_q() const { return 4; }
  int dim_base() const { return 2; }
  int dim_group() const { return 2; }
  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    using std::sin;
    Mat<S> B(4, 4);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const auto& kk = k[i * 4 + j];
        B(i, j) =
            S(i == j ? 1.0 : 0.0) + eps * b(i, j) * sin(kk(0) * q(0) + kk(1) * q(1) + phi(i, j));
      }
    Mat<S> mu = B.transpose() * B;
    for (int i = 0; i < 4; ++i) mu(i, i) += S(c);
    return mu;
  }
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    using std::cos;
    Mat<S> A = Mat<S>::Zero(2, 4);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        const auto& kk = k2[i * 2 + j];
        A(i, j) = eps * a0(i, j) * cos(kk(0) * q(0) + kk(1) * q(1) + phi2(i, j));
      }
    A(0, 2) = S(1.0);
    A(1, 3) = S(1.0);
    return A;
  }
  template <class S>
  Mat<S> generators(const Vec<S>&) const {
    Mat<S> Z = Mat<S>::Zero(4, 2);
    Z(2, 0) = S(1.0);
    Z(3, 1) = S(1.0);
    return Z;
  }
};

std::unique_ptr<ChaplyginModel> make_random_chaplygin_model(std::uint64_t seed, double eps = 0.4);

}  // namespace nhdiff::mechanics
