// Tests of the reconstruction model (e:re, prop:mean-re).
#include <gtest/gtest.h>

#include "nhdiff/geometry/lie_group.hpp"
#include "nhdiff/stochastic/reconstruction.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

TEST(Reconstruction, FixedRodriguesMatchesGeometry) {
  for (double s : {1e-4, 0.05, 0.9, 2.5}) {
    Vec3 w(0.3 * s, -0.8 * s, 0.5 * s);
    VecX v = w;
    MatX R = geometry::lie::SO3().exp<double>(v);
    EXPECT_LT((so3_exp(w) - Mat3(R)).norm(), 1e-15);
  }
}

// Same increments: the full and the horizontal step move x identically; the
// full process with no vertical part (ξ-terms) would equal K, so R Kᵀ carries
// exactly the vertical motion, which stays in SO(3).
TEST(Reconstruction, StepsShareBaseAndStayOnGroup) {
  ReconstructionModel mod;
  Vec2 x1(0.2, -0.1), x2 = x1;
  Mat3 R = Mat3::Identity(), K = Mat3::Identity(), g = Mat3::Identity();
  ReconIncrements d{0.01, {0.07, -0.03}, {0.05, 0.02}};
  for (int s = 0; s < 100; ++s) {
    auto c0 = recon_coefficients(mod, x2, K);
    recon_full_step(mod, x1, R, d);
    recon_horizontal_step(mod, x2, K, d);
    auto c1 = recon_coefficients(mod, x2, K);
    recon_vertical_step(g, c0, c1, d.h, d.dB);
    for (const auto& c : c1) EXPECT_LT((c + c.transpose()).norm(), 1e-14);  // in so(3)
  }
  EXPECT_EQ((x1 - x2).norm(), 0.0);
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-13);
  EXPECT_LT((g.transpose() * g - Mat3::Identity()).norm(), 1e-13);
  // one step of size h: R and g·K differ by O(h) (non-commuting increments), not O(1)
  EXPECT_LT((R - g * K).norm(), 0.5);
}

// The mean ODE with s = 0 and skew b stays in SO(3); with the ½Σa² term
// (symmetric negative semidefinite) it contracts: det c < 1.
TEST(Reconstruction, MeanOdeLeavesTheGroup) {
  ReconstructionModel mod;
  Vec2 x(0.1, 0.4);
  Mat3 K = so3_exp(Vec3(0.2, 0.1, -0.3));
  auto c = recon_coefficients(mod, x, K);
  Eigen::Matrix3d m0 = Eigen::Matrix3d::Identity(), m1 = m0;
  for (int s = 0; s < 20; ++s) {
    recon_mean_ode_step(m0, c, c, 0.05, 0.0);
    recon_mean_ode_step(m1, c, c, 0.05, 1.0);
  }
  EXPECT_LT((m0.transpose() * m0 - Mat3::Identity()).norm(), 1e-13);
  EXPECT_LT(m1.determinant(), 0.99);
}
