// Orthonormal frame bundle: layout, horizontal lift, connection form,
// O(d)-equivariance of the L_i, re-orthonormalisation, defect; AD vs FD of
// the canonical fields.
#include <gtest/gtest.h>

#include "fd.hpp"
#include "nhdiff/geometry/frame_bundle.hpp"
#include "nhdiff/geometry/random_metric.hpp"
#include "nhdiff/geometry/standard_metrics.hpp"

using namespace nhdiff;
using namespace nhdiff::geometry;

namespace {
constexpr double kAlg = 1e-12;  // n³κε, n ≤ 6, κ ≤ 20
}

TEST(FrameBundle, LayoutIsColumnMajor) {
  VecX q(2);
  q << 1, 2;
  MatX e(2, 2);
  e << 3, 4, 5, 6;  // columns (3,5), (4,6)
  VecX x = frame_join<double>(q, e);
  EXPECT_EQ(x(2), 3);
  EXPECT_EQ(x(3), 5);
  EXPECT_EQ(x(4), 4);
  Frame<double> f = frame_split(x);
  EXPECT_EQ(f.e, e);
  EXPECT_EQ(f.q, q);
  EXPECT_THROW(frame_split(VecX(VecX::Zero(5))), InputError);
}

TEST(FrameBundle, ConnectionFormAndEquivariance) {
  std::mt19937_64 rng(41);
  for (int n = 2; n <= 6; ++n)
    for (int t = 0; t < 5; ++t) {
      RandomMetric g = RandomMetric::sample(n, rng);
      VecX q = random_point(n, rng);
      MatX e = random_frame(g, q, rng);
      VecX x = frame_join<double>(q, e);
      EXPECT_LT(frame_defect(g, x), kAlg);
      MatX L = canonical_horizontal_fields(g, x);
      for (int i = 0; i < n; ++i) {
        EXPECT_LT((canonical_horizontal_field(g, x, i) - L.col(i)).cwiseAbs().maxCoeff(), 1e-15);
        EXPECT_LT(frame_connection_form(g, x, VecX(L.col(i))).cwiseAbs().maxCoeff(), kAlg);
        EXPECT_LT((L.col(i).head(n) - e.col(i)).cwiseAbs().maxCoeff(), 1e-15);
      }
      MatX B = MatX::Random(n, n), A = B - B.transpose();
      VecX fund = frame_join<double>(VecX::Zero(n), MatX(e * A));
      EXPECT_LT((frame_connection_form(g, x, fund) - A).cwiseAbs().maxCoeff(), kAlg);
      // Equivariance: T R_G L(x) = L(xG) Gᵀ (T R_G by AD).
      MatX G = random_orthogonal(n, rng);
      EXPECT_LT((G.transpose() * G - MatX::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-14);
      MatX JR = ad::jacobian([&](const auto& y) { return frame_right_action(y, G); }, x);
      MatX LG = canonical_horizontal_fields(g, frame_right_action(x, G));
      EXPECT_LT((JR * L - LG * G.transpose()).cwiseAbs().maxCoeff(), kAlg);
      // A wrong (non-equivariant) candidate is detected: L(xG) without Gᵀ.
      EXPECT_GT((JR * L - LG).cwiseAbs().maxCoeff(), 1e-3);
    }
}

TEST(FrameBundle, ReorthonormalizeRestoresTheFrame) {
  std::mt19937_64 rng(42);
  for (int n = 2; n <= 6; ++n) {
    RandomMetric g = RandomMetric::sample(n, rng);
    VecX q = random_point(n, rng);
    MatX e = random_frame(g, q, rng);
    MatX pert = 1e-3 * MatX::Random(n, n);
    VecX x = frame_join<double>(q, MatX(e + pert));
    EXPECT_GT(frame_defect(g, x), 1e-5);
    VecX y = reorthonormalize(g, x);
    EXPECT_LT(frame_defect(g, y), kAlg);
    // μ-polar projection moves the frame by O(perturbation) only and keeps
    // an orthonormal frame fixed.
    EXPECT_LT((frame_split(y).e - e).norm(), 10 * pert.norm());
    EXPECT_LT((reorthonormalize(g, frame_join<double>(q, e)) - frame_join<double>(q, e))
                  .cwiseAbs()
                  .maxCoeff(),
              kAlg);
  }
}

TEST(FrameBundle, CanonicalFieldDerivativesMatchFD) {
  std::mt19937_64 rng(43);
  for (int n = 2; n <= 4; ++n) {
    RandomMetric g = RandomMetric::sample(n, rng);
    VecX q = random_point(n, rng);
    VecX x = frame_join<double>(q, random_frame(g, q, rng));
    for (int i = 0; i < n; ++i) {
      MatX J = ad::jacobian([&](const auto& y) { return canonical_horizontal_field(g, y, i); }, x);
      MatX Jfd =
          test::fd_jacobian([&](const VecX& y) { return canonical_horizontal_field(g, y, i); }, x);
      EXPECT_LT(test::rel_err(J, Jfd), test::kFdTol);
    }
  }
}
