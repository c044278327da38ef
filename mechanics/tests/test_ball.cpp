// Chaplygin's ball on the SO(3) atlas: chart consistency of the drift and of
// the potential.
#include <gtest/gtest.h>

#include <cmath>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/systems/chaplygin_ball.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

TEST(ChaplyginBall, DriftIsChartIndependent) {
  // b at the rotation q: computed at the centre of the chart centred at q
  // (left-invariant components) and in the identity chart at φ = gibbs(q)
  // (chart components, mapped to the left frame by E(φ)).  Both by AD,
  // O(1) data: 1e-9.
  ChaplyginBallParams p;
  Eigen::Quaterniond q(0.8, 0.3, -0.4, 0.2);
  q.normalize();
  auto mq = make_chaplygin_ball_model(p, q);
  auto mi = make_chaplygin_ball_model(p, Eigen::Quaterniond::Identity());
  VecX phi = gibbs_coordinates(Eigen::Quaterniond::Identity(), q);
  VecX b_left = mq->drift(VecX::Zero(3));
  MatX E = ball_body_jacobian<double>(Eigen::Quaterniond::Identity(), phi);
  VecX b_chart = mi->drift(phi);
  EXPECT_GT(b_left.norm(), 1e-3);
  EXPECT_LT((b_left - E * b_chart).norm(), 1e-9);
  EXPECT_LT((mi->drift(phi) - mi->drift_from_beta(phi)).norm(), 1e-9);
}

TEST(ChaplyginBall, PotentialIsPathIndependent) {
  // F(q) through the atlas vs directly in the identity chart (q within 90°
  // of the identity, so both are available): β is closed, so the two line
  // integrals agree up to quadrature error (≪ 1e-9 for these short paths).
  ChaplyginBallParams p;
  Eigen::Quaterniond q(0.75, 0.5, 0.3, -0.3);
  q.normalize();
  auto mi = make_chaplygin_ball_model(p, Eigen::Quaterniond::Identity());
  const double direct =
      mi->potential(VecX(gibbs_coordinates(Eigen::Quaterniond::Identity(), q)), VecX::Zero(3));
  const double atlas = ball_potential(p, q);
  EXPECT_NEAR(direct, atlas, 1e-9);
  EXPECT_GT(std::abs(direct), 1e-4);  // β is not zero
}
