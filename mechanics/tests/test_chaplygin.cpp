// Unit tests of the G-Chaplygin machinery on the robot, the rolling disk and
// seeded random abelian Chaplygin systems.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/measure.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/mechanics/systems/random_chaplygin.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/mechanics/systems/rolling_disk.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

namespace {
VecX rand_vec(std::mt19937_64& rng, int n, double a) {
  std::uniform_real_distribution<double> U(-a, a);
  VecX v(n);
  for (int i = 0; i < n; ++i) v(i) = U(rng);
  return v;
}
RobotParams rand_robot(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.5, 1.5);
  RobotParams p;
  p.m0 *= U(rng);
  p.mw *= U(rng);
  p.Jw *= U(rng);
  p.J0 *= U(rng);
  p.l *= 2 * U(rng) - 2.0;
  p.R *= U(rng);
  p.c *= U(rng);
  return p;
}
}  // namespace

TEST(Chaplygin, RobotHorizontalLiftIsXi) {
  // D = ker A is spanned by ξ1, ξ2 and hl(∂ψi) = ξi exactly; entries are
  // O(1) and computed in a few flops, so 1e-13 is rounding.
  std::mt19937_64 rng(1);
  for (int s = 0; s < 20; ++s) {
    RobotParams p = rand_robot(rng);
    auto m = make_robot_model(p);
    VecX q = rand_vec(rng, 5, 3.0);
    MatX H = m->horizontal_lift(q);
    EXPECT_LT((H.col(0) - robot_xi1(p, q)).norm(), 1e-13);
    EXPECT_LT((H.col(1) - robot_xi2(p, q)).norm(), 1e-13);
    EXPECT_LT((m->connection(q) * m->generators(q) - MatX::Identity(3, 3)).norm(), 1e-13);
  }
}

TEST(Chaplygin, ConnectionBuiltFromDistributionIsThePrintedOne) {
  // A from D = span{ξ1, ξ2} and the SE(2) action alone equals the paper's
  // se(2)-valued form A (Section 5.1); 4×4 inverse of O(1) entries: 1e-12.
  std::mt19937_64 rng(21);
  for (int s = 0; s < 10; ++s) {
    RobotParams p = rand_robot(rng);
    ConnectionFromDistribution<RobotSystem> built(RobotSystem{p});
    VecX q = rand_vec(rng, 5, 3.0);
    EXPECT_LT((built.connection(q) - robot_connection(p, q)).cwiseAbs().maxCoeff(), 1e-12);
    // and the machinery gives the same drift with either connection
    auto m1 = make_chaplygin_model(built);
    auto m2 = make_robot_model(p);
    VecX x = rand_vec(rng, 2, 3.0);
    EXPECT_LT((m1->drift(x) - m2->drift(x)).norm(), 1e-10);
  }
}

TEST(Chaplygin, CurvatureMatchesFiniteDifferenceBracket) {
  // Curv(∂i^h, ∂j^h) = −A([H_i, H_j]) with the bracket by central finite
  // differences (h = 1e-5: truncation O(h²) ≈ 1e-10, rounding ≈ 1e-11).
  auto m = make_random_chaplygin_model(7);
  std::mt19937_64 rng(2);
  for (int s = 0; s < 5; ++s) {
    VecX q = rand_vec(rng, 4, 3.0);
    auto C = m->curvature(q);
    const double h = 1e-5;
    auto dH = [&](int l) {
      VecX e = VecX::Zero(4);
      e(l) = h;
      return MatX((m->horizontal_lift(q + e) - m->horizontal_lift(q - e)) / (2 * h));
    };
    MatX H = m->horizontal_lift(q);
    VecX br = VecX::Zero(4);
    for (int l = 0; l < 4; ++l) {
      MatX d = dH(l);
      br += d.col(1) * H(l, 0) - d.col(0) * H(l, 1);
    }
    VecX c = -m->connection(q) * br;
    for (int a = 0; a < 2; ++a) EXPECT_NEAR(C[a](0, 1), c(a), 1e-8);
  }
}

TEST(Chaplygin, ReducedMetricIndependentOfFibrePoint) {
  // μ0 = Hᵀ μ H at (x, f) for different f (sec2:mu0-isometry); rounding.
  std::mt19937_64 rng(3);
  RobotParams p = rand_robot(rng);
  auto rob = make_robot_model(p);
  auto rnd = make_random_chaplygin_model(11);
  for (int s = 0; s < 10; ++s) {
    VecX x = rand_vec(rng, 2, 3.0);
    VecX f1 = rand_vec(rng, 3, 5.0), f2 = rand_vec(rng, 3, 5.0);
    MatX a = rob->reduced_metric(lift_point<double>(x, f1));
    MatX b = rob->reduced_metric(lift_point<double>(x, f2));
    EXPECT_LT((a - b).norm(), 1e-12 * a.norm());
    VecX g1 = rand_vec(rng, 2, 5.0), g2 = rand_vec(rng, 2, 5.0);
    a = rnd->reduced_metric(lift_point<double>(x, g1));
    b = rnd->reduced_metric(lift_point<double>(x, g2));
    EXPECT_LT((a - b).norm(), 1e-12 * a.norm());
  }
}

TEST(Chaplygin, BetaFormulasAndDriftAgreeOnRandomSystems) {
  // e:beta1 (−div_σ X by AD) = e:beta2 (frame formula), and the
  // convention-free drift of e:AM equals μ0^{-1}β (lem:b).  Both sides are
  // AD computations of O(1) quantities through ~10^3 flops: 1e-10.
  std::mt19937_64 rng(4);
  for (int sd = 0; sd < 4; ++sd) {
    auto m = make_random_chaplygin_model(100 + sd);
    for (int s = 0; s < 3; ++s) {
      VecX x = rand_vec(rng, 2, 3.0);
      VecX b1 = m->beta(x), b2 = m->beta_by_divergence(x);
      EXPECT_GT(b1.norm(), 1e-3);  // generic data: β is not zero
      EXPECT_LT((b1 - b2).norm(), 1e-10 * (1 + b1.norm()));
      VecX d1 = m->drift(x), d2 = m->drift_from_beta(x);
      EXPECT_LT((d1 - d2).norm(), 1e-10 * (1 + d1.norm()));
    }
  }
}

// The robot's b (e:b-rob) and ⟨J, Curv⟩ (sec5:robot-JK) against the SymPy
// anchor verify/symbolic/robot_chaplygin.py, whose results are committed in
// verify/symbolic/out/robot_chaplygin.json (ctest symbolic:robot_chaplygin
// checks that the script still reproduces them).  No sign is written here:
// the expected values are the anchor's numbers.
namespace {
nlohmann::json load_anchor(const char* name) {
  const std::string path = std::string(NHDIFF_SYMBOLIC_DIR) + "/" + name + ".json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}
RobotParams robot_params_of(const nlohmann::json& j) {
  RobotParams p;
  p.m0 = j.at("m0").get<double>();
  p.mw = j.at("mw").get<double>();
  p.Jw = j.at("Jw").get<double>();
  p.J0 = j.at("J0").get<double>();
  p.l = j.at("l").get<double>();
  p.R = j.at("R").get<double>();
  p.c = j.at("c").get<double>();
  return p;
}
}  // namespace

TEST(Chaplygin, RobotDriftMatchesSymbolicAnchor) {
  // b by the convention-free e:AM machinery (AD through second derivatives
  // of μ, ~10^4 flops on O(1) entries) against the anchor's exact values
  // (printed to 17 digits): 1e-11 relative covers the rounding.  b does not
  // depend on the base point or the fibre point used to build μ0.
  const auto J = load_anchor("robot_chaplygin");
  const auto& cases = J.at("numbers").at("cases");
  ASSERT_GE(cases.size(), 3u);
  std::mt19937_64 rng(5);
  for (const auto& cs : cases) {
    RobotParams p = robot_params_of(cs.at("params"));
    auto m = make_robot_model(p);
    const double b0 = cs.at("b").at(0).get<double>(), b1 = cs.at("b").at(1).get<double>();
    ASSERT_TRUE(std::isfinite(b0) && std::isfinite(b1));
    for (int s = 0; s < 4; ++s) {
      m->set_fibre_point(rand_vec(rng, 3, 2.0));
      VecX b = m->drift(rand_vec(rng, 2, 3.0));
      ASSERT_TRUE(b.allFinite());
      EXPECT_NEAR(b(0), b0, 1e-11 * (1 + std::abs(b0)));
      EXPECT_NEAR(b(1), b1, 1e-11 * (1 + std::abs(b1)));
      // and the anchor says the print has the opposite sign: the machinery
      // is far from the printed value (|b| ≥ 0.39 in every case)
      const double printed = cs.at("b_printed").get<double>();
      EXPECT_GT(std::abs(b(0) - printed), 0.5 * std::abs(printed));
    }
  }
}

TEST(Chaplygin, RobotJKPairingMatchesSymbolicAnchor) {
  // Curv(∂ψ1, ∂ψ2) = −A([ξ1, ξ2]) by AD and ⟨J(q, v¹ξ1 + v²ξ2), Curv⟩ against
  // the anchor (O(1) quantities through ~10^3 flops: 1e-12).
  const auto J = load_anchor("robot_chaplygin");
  for (const auto& cs : J.at("numbers").at("cases")) {
    RobotParams p = robot_params_of(cs.at("params"));
    auto m = make_robot_model(p);
    for (const auto& pt : cs.at("curvature_at_points")) {
      VecX q(5);
      for (int i = 0; i < 5; ++i) q(i) = pt.at("q").at(i).get<double>();
      auto C = m->curvature(q);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(C[a](0, 1), pt.at("curv").at(a).get<double>(), 1e-12);
      for (int k = 0; k < 2; ++k) {
        VecX v = VecX::Zero(2);
        v(k) = 1.0;
        VecX Jm = m->momentum(q, v(0) * robot_xi1(p, q) + v(1) * robot_xi2(p, q));
        double pair = 0.0;
        for (int a = 0; a < 3; ++a) pair += Jm(a) * C[a](0, 1);
        const double want = cs.at(k == 0 ? "pairing_v10" : "pairing_v01").get<double>();
        ASSERT_TRUE(std::isfinite(pair));
        EXPECT_NEAR(pair, want, 1e-12);
      }
    }
  }
}

TEST(Chaplygin, MeasureVerdicts) {
  RobotParams p;
  auto rob = make_robot_model(p);
  MeasureResult r = measure_on_torus(*rob, {});
  EXPECT_TRUE(r.beta_closed);
  EXPECT_FALSE(r.beta_exact);
  EXPECT_FALSE(r.preserved_measure);
  EXPECT_GT(std::abs(r.periods[0]), 1e-3);
  p.l = 0.0;
  auto rob0 = make_robot_model(p);
  r = measure_on_torus(*rob0, {VecX::Zero(2)});
  EXPECT_TRUE(r.preserved_measure);
  ASSERT_TRUE(r.div_residual.has_value());
  EXPECT_LT(*r.div_residual, 1e-10);
  auto disk = make_rolling_disk_model(RollingDiskParams{});
  r = measure_on_torus(*disk, {VecX::Zero(2)});
  EXPECT_TRUE(r.preserved_measure);
  EXPECT_LT(*r.div_residual, 1e-10);
  auto rnd = make_random_chaplygin_model(5);
  r = measure_on_torus(*rnd, {});
  EXPECT_FALSE(r.beta_closed);
  EXPECT_FALSE(r.preserved_measure);
}

TEST(Registry, ParsesAndRejects) {
  const auto& reg = system_registry();
  const SystemInfo& rob = reg.at("robot");
  ParamMap p = resolve_params(rob, {"l=0.5"});
  EXPECT_DOUBLE_EQ(p.at("l"), 0.5);
  EXPECT_THROW(resolve_params(rob, {"nope=1"}), InputError);
  EXPECT_THROW(resolve_params(rob, {"l=abc"}), InputError);
  EXPECT_THROW(reg.at("nosuch"), InputError);
  auto pts = parse_at_points(rob, {"psi1=1", "psi2=2", "psi1=3", "psi2=4"});
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_DOUBLE_EQ(pts[1].at("psi2"), 4.0);
  EXPECT_THROW(parse_at_points(rob, {"theta=1"}), InputError);
  EXPECT_THROW(rob.drift(resolve_params(rob, {"J0=0.001", "l=1"}), pts[0]), InputError);
}
