// Unit tests of the general non-holonomic machinery (nonholonomic.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nhdiff/mechanics/nh_model.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/snakeboard.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

TEST(Nonholonomic, SnakeboardRankDropIsReported) {
  auto m = make_snakeboard_nh_model(SnakeboardParams{});
  VecX q(5);
  q << 0.3, 0.1, 0.2, -0.4, 0.5;
  EXPECT_NO_THROW(m->check_rank(q));
  q(0) = M_PI / 2;  // cos φ = 0: ω1 = −ω2
  EXPECT_THROW(m->check_rank(q), DomainError);
  try {
    m->check_rank(q);
  } catch (const DomainError& e) {
    EXPECT_NE(std::string(e.what()).find("q = (1.5708"), std::string::npos);  // names the point
  }
}

TEST(Nonholonomic, FrobeniusTellsHolonomicFromNonholonomic) {
  // Defects are O(1) for non-integrable D and rounding (AD of Π) otherwise.
  VecX q(5);
  q << 0.3, -0.2, 0.5, 0.1, 0.7;
  EXPECT_GT(make_robot_nh_model(RobotParams{})->frobenius_defect(q), 1e-3);
  EXPECT_GT(make_snakeboard_nh_model(SnakeboardParams{})->frobenius_defect(q), 1e-3);
  VecX p(4);
  p << 0.3, -0.2, 0.5, 0.1;
  EXPECT_GT(make_random_nh_model(3)->frobenius_defect(p), 1e-3);
  EXPECT_LT(make_holonomic_nh_model(3)->frobenius_defect(p), 1e-12);
  // The paper's printed snakeboard forms give an integrable D (erratum of e:sb_cbm).
  EXPECT_LT(make_snakeboard_nh_model(SnakeboardParams{}, true)->frobenius_defect(q), 1e-12);
}

TEST(Nonholonomic, ProjectedFieldMatchesMultipliers) {
  // P X_H = (v, q̈) with q̈ from the multiplier equations; two independent
  // linear-algebra routes on O(1) data, 1e-10 covers rounding.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(-1, 1);
  auto m = make_random_nh_model(5);
  for (int s = 0; s < 5; ++s) {
    VecX q(4), c(3);
    for (int i = 0; i < 4; ++i) q(i) = 2 * U(rng);
    for (int i = 0; i < 3; ++i) c(i) = U(rng);
    VecX v = m->distribution_basis(q) * c;
    VecX X = m->constrained_field(q, v);
    EXPECT_LT((X.head(4) - v).norm(), 1e-12);
    EXPECT_LT((X.tail(4) - m->multiplier_acceleration(q, v)).norm(), 1e-10);
  }
}

TEST(Nonholonomic, SnakeboardPrintedFieldsSpanD) {
  SnakeboardParams p;
  auto m = make_snakeboard_nh_model(p);
  VecX q(5);
  q << 0.4, 0.2, -0.3, 0.8, 1.1;
  MatX U = snakeboard_frame_printed(p, q);
  EXPECT_LT((snakeboard_forms(p, q) * U).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((U.transpose() * m->metric(q) * U - MatX::Identity(3, 3)).cwiseAbs().maxCoeff(), 1e-13);
}
