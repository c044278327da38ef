// Tangent bundle: Sasaki properties (i)–(iii), σ's coordinate blocks,
// Pfaffian² = det, Liouville volume = √det σ, Ω = −dθ, connector, and the
// AD derivatives used (σ's Christoffel symbols vs finite differences).
#include <gtest/gtest.h>

#include "fd.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"
#include "nhdiff/geometry/tangent_bundle.hpp"

using namespace nhdiff;
using namespace nhdiff::geometry;

namespace {
constexpr double kAlg = 1e-12;  // n³κε rounding bound, n ≤ 6, κ ≤ 20
}

TEST(TangentBundle, SasakiPropertiesAndBlocks) {
  std::mt19937_64 rng(31);
  for (int n = 2; n <= 6; ++n)
    for (int t = 0; t < 5; ++t) {
      RandomMetric g = RandomMetric::sample(n, rng);
      VecX q = random_point(n, rng), v = random_vector(n, rng);
      MatX mu = g(q), sig = sasaki_metric(g, q, v);
      VecX A = random_vector(n, rng), C = random_vector(n, rng), w = random_vector(n, rng);
      VecX hA = horizontal_lift(g, q, v, A), hC = horizontal_lift(g, q, v, C);
      VecX vw = vertical_lift(w), vA = vertical_lift(A);
      EXPECT_NEAR(hA.dot(sig * hC), A.dot(mu * C), kAlg * 10);  // (i)
      EXPECT_NEAR(hA.dot(sig * vw), 0.0, kAlg * 10);            // (ii)
      EXPECT_NEAR(vw.dot(sig * vA), w.dot(mu * A), kAlg * 10);  // (iii)
      // Off-diagonal block μΓ̃ ≠ 0 on a non-constant metric.
      MatX Gt = contract_first(christoffel(g, q), v);
      EXPECT_LT((sig.bottomLeftCorner(n, n) - mu * Gt).cwiseAbs().maxCoeff(), kAlg);
      EXPECT_GT((mu * Gt).cwiseAbs().maxCoeff(), 1e-3);
      EXPECT_LT((sig - sig.transpose()).cwiseAbs().maxCoeff(), kAlg);
      // SasakiMetric object reproduces the matrix.
      SasakiMetric<RandomMetric> S{g};
      EXPECT_LT((S(join<double>(q, v)) - sig).cwiseAbs().maxCoeff(), 1e-15);
    }
}

TEST(TangentBundle, PfaffianSquaredIsDeterminantAndLiouvilleVolume) {
  std::mt19937_64 rng(32);
  std::normal_distribution<double> N(0, 1);
  for (int m = 1; m <= 6; ++m) {
    MatX B(2 * m, 2 * m);
    for (int i = 0; i < 2 * m; ++i)
      for (int j = 0; j < 2 * m; ++j) B(i, j) = N(rng);
    MatX A = B - B.transpose();
    const double pf = pfaffian<double>(A), det = A.determinant();
    EXPECT_NEAR(pf * pf, det, 1e-11 * (1 + std::abs(det)));
  }
  // Standard symplectic matrix in the ordering (q1, p1, ...): Pf = 1.
  MatX J = MatX::Zero(4, 4);
  J(0, 1) = 1;
  J(1, 0) = -1;
  J(2, 3) = 1;
  J(3, 2) = -1;
  EXPECT_NEAR(pfaffian<double>(J), 1.0, 1e-15);
  for (int n = 2; n <= 6; ++n) {
    RandomMetric g = RandomMetric::sample(n, rng);
    VecX q = random_point(n, rng), v = random_vector(n, rng);
    const double vol = liouville_volume_density(g, q, v);
    EXPECT_NEAR(vol, g(q).determinant(), 1e-11 * vol);
    EXPECT_NEAR(vol, std::sqrt(sasaki_metric(g, q, v).determinant()), 1e-11 * vol);
  }
}

TEST(TangentBundle, OmegaIsMinusDThetaAndSasakiChristoffelMatchesFD) {
  std::mt19937_64 rng(33);
  for (int n = 2; n <= 4; ++n) {
    RandomMetric g = RandomMetric::sample(n, rng);
    VecX q = random_point(n, rng), v = random_vector(n, rng);
    // −dθ by FD of θ.
    VecX x = join<double>(q, v);
    MatX J = test::fd_jacobian([&](const VecX& y) { return liouville_form(g, y); }, x);
    MatX W = riemannian_omega(g, q, v);
    EXPECT_LT(test::rel_err(W, MatX(-(J.transpose() - J))), test::kFdTol);
    // Metric derivatives of σ (hence its Christoffel symbols) vs FD.
    SasakiMetric<RandomMetric> S{g};
    Tensor3<double> d = metric_derivatives(S, x);
    const int N = 2 * n;
    MatX Js = test::fd_jacobian(
        [&](const VecX& y) {
          MatX m = S(y);
          return VecX(Eigen::Map<VecX>(m.data(), N * N));
        },
        x);
    for (int k = 0; k < N; ++k)
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j)
          EXPECT_NEAR(d(k, i, j), Js(j * N + i, k),
                      test::kFdTol * (1 + std::abs(Js(j * N + i, k))));
  }
}
