// Unit tests of the general non-holonomic machinery (nonholonomic.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>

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

TEST(Nonholonomic, SnakeboardFormsMatchSymbolicAnchor) {
  // ω1, ω2 against verify/symbolic/snakeboard_constraints.py, which derives
  // them from the lateral (no-slip) velocity of the two axle midpoints at ∓r
  // on the board's axis with steering angles ±φ (out/snakeboard_constraints.json).
  // The printed_sign variant must reproduce the paper's printed ω2.  A few
  // trigonometric evaluations of O(1) numbers: 1e-15 + 16 ulp.
  const std::string path = std::string(NHDIFF_SYMBOLIC_DIR) + "/snakeboard_constraints.json";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot open " << path;
  const auto J = nlohmann::json::parse(in);
  const auto& pts = J.at("numbers").at("forms_at_points");
  ASSERT_GE(pts.size(), 3u);
  for (const auto& pt : pts) {
    SnakeboardParams p;
    p.r = pt.at("r").get<double>();
    VecX q(5);
    for (int i = 0; i < 5; ++i) q(i) = pt.at("q").at(i).get<double>();
    MatX W = snakeboard_forms(p, q), Wp = snakeboard_forms(p, q, /*printed_sign=*/true);
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(W(0, i), pt.at("omega1").at(i).get<double>(), 4e-15);
      EXPECT_NEAR(W(1, i), pt.at("omega2").at(i).get<double>(), 4e-15);
      EXPECT_NEAR(Wp(1, i), pt.at("omega2_printed").at(i).get<double>(), 4e-15);
    }
  }
}
