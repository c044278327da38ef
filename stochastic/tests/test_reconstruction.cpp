// Tests of the reconstruction model (e:re, prop:mean-re).
#include <gtest/gtest.h>

#include <cmath>

#include "nhdiff/geometry/lie_group.hpp"
#include "nhdiff/stochastic/reconstruction.hpp"
#include "nhdiff/stochastic/schemes.hpp"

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

// recon_vertical_system under rkmk is recon_vertical_step: on the
// coefficient grid h with the grid coefficients, on h/2 with their linear
// interpolation.  Differences: rounding of the interpolation weight at the
// step end (nextafter(t + h, t)) and of the exponential, ~1e-15 per step.
TEST(Reconstruction, VerticalSystemUnderRkmkIsTheVerticalStep) {
  ReconstructionModel mod;
  Vec2 x(0.2, -0.1);
  Mat3 K = Mat3::Identity();
  const int n = 20;
  const double h = 0.05;
  std::vector<std::array<Mat3, ReconstructionModel::k + 1>> c;
  c.push_back(recon_coefficients(mod, x, K));
  ReconIncrements d{h, {0.07, -0.03}, {0.0, 0.0}};
  for (int s = 0; s < n; ++s) {
    recon_horizontal_step(mod, x, K, d);
    c.push_back(recon_coefficients(mod, x, K));
  }
  const System sys = recon_vertical_system(c, 0.0, h);
  const auto rkmk = make_scheme("rkmk");
  rkmk->check(sys);
  Mat3 g = Mat3::Identity(), g2 = g;
  VecX x1 = Eigen::Map<const VecX>(g.data(), 9), x2 = x1;
  Workspace ws;
  Increment inc;
  inc.resize(2, false, false);
  for (int s = 0; s < n; ++s) {
    const std::array<double, 2> a{0.05 - 0.01 * s, 0.03}, b{-0.02, 0.04 + 0.002 * s};
    // grid h
    inc.dW << a[0] + b[0], a[1] + b[1];
    recon_vertical_step(g, c[s], c[s + 1], h, {a[0] + b[0], a[1] + b[1]});
    rkmk->step(sys, {}, s * h, h, inc, x1, ws);
    // grid h/2, interpolated midpoint coefficients
    std::array<Mat3, ReconstructionModel::k + 1> mid;
    for (std::size_t i = 0; i < mid.size(); ++i) mid[i] = 0.5 * (c[s][i] + c[s + 1][i]);
    recon_vertical_step(g2, c[s], mid, h / 2, a);
    recon_vertical_step(g2, mid, c[s + 1], h / 2, b);
    inc.dW << a[0], a[1];
    rkmk->step(sys, {}, s * h, h / 2, inc, x2, ws);
    inc.dW << b[0], b[1];
    rkmk->step(sys, {}, s * h + h / 2, h / 2, inc, x2, ws);
  }
  EXPECT_LT((Eigen::Map<const Mat3>(x1.data()) - g).norm(), 1e-13);
  EXPECT_LT((Eigen::Map<const Mat3>(x2.data()) - g2).norm(), 1e-13);
  EXPECT_THROW(recon_vertical_system({c[0]}, 0.0, h), InputError);
}

// recon_horizontal_system under rkmk is recon_horizontal_step (Heun on x,
// averaged algebra increment on K): 100 steps, rounding only.
TEST(Reconstruction, HorizontalSystemUnderRkmkIsTheHorizontalStep) {
  ReconstructionModel mod;
  Vec2 x(0.2, -0.1);
  Mat3 K = Mat3::Identity();
  const System sys = recon_horizontal_system(mod);
  const auto rkmk = make_scheme("rkmk");
  rkmk->check(sys);
  VecX st = recon_horizontal_state(x, K);
  Workspace ws;
  Increment inc;
  inc.resize(2, false, false);
  for (int s = 0; s < 100; ++s) {
    ReconIncrements d{0.01, {0.07 * std::sin(s), -0.03}, {0.0, 0.0}};
    inc.dW << d.dW[0], d.dW[1];
    recon_horizontal_step(mod, x, K, d);
    rkmk->step(sys, {}, s * 0.01, 0.01, inc, st, ws);
  }
  Vec2 x2;
  Mat3 K2;
  recon_horizontal_point(st, x2, K2);
  EXPECT_LT((x2 - x).norm(), 1e-13);
  EXPECT_LT((K2 - K).norm(), 1e-13);
}
