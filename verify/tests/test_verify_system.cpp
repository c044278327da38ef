// verify --system (issue 23 item 4): the general claims whose checks take a
// population run on a system that is none of the built-in ones, with a base
// of dimension 3 (the claims' own populations all have 2-dimensional bases),
// through the user's route (chaplygin_system_info).  A holonomic instance of
// the same system (beta = 0) shows that a power test whose alternative equals
// the statement on the system is reported as degenerate, not as a failure,
// and only under --system.
#include <gtest/gtest.h>

#include <string>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/system_info.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/verify/registry.hpp"

using namespace nhdiff;
using namespace nhdiff::verify;

namespace {

// Q = R^4 ∋ (x, y, w, z), G = R translating z, base M = R^3 ∋ (x, y, w).
// Metric: μ = dx² + (1 + 0.3 x²) dy² + 2 dw² + 0.4 dx dw (positive definite:
// the (x, w) block [[1, 0.2], [0.2, 2]] has determinant 1.96).  Constraint:
// ż = c y ẋ + d sin(x) ẇ, i.e. A = dz − c y dx − d sin(x) dw.  With c = d = 0
// the constraint is holonomic (A = dz), hl is the inclusion and β = 0.
struct ThreeBaseParticle {
  double c = 1.0, d = 0.7;
  int dim_q() const { return 4; }
  int dim_base() const { return 3; }
  int dim_group() const { return 1; }
  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    Mat<S> g = Mat<S>::Identity(4, 4);
    g(1, 1) = S(1.0) + 0.3 * q(0) * q(0);
    g(2, 2) = S(2.0);
    g(0, 2) = g(2, 0) = S(0.2);
    return g;
  }
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    using std::sin;
    Mat<S> A(1, 4);
    A << -c * q(1), S(0.0), -d * sin(q(0)), S(1.0);
    return A;
  }
  template <class S>
  Mat<S> generators(const Vec<S>&) const {
    Mat<S> Z = Mat<S>::Zero(4, 1);
    Z(3, 0) = S(1.0);
    return Z;
  }
};

mechanics::SystemInfo three_base_info() {
  return mechanics::chaplygin_system_info(
      {.name = "three_base_particle",
       .description = "test system with a 3-dimensional base",
       .params = {{"c", 1.0, "y dx term"}, {"d", 0.7, "sin(x) dw term"}},
       .coords = {"x", "y", "w", "z"},
       .base = mechanics::BaseTopology::plane(3),
       .group = "R"},
      [](const mechanics::ParamMap& p) {
        return ThreeBaseParticle{p.at("c"), p.at("d")};
      });
}

SystemUnderTest sut(double c, double d) {
  const mechanics::SystemInfo info = three_base_info();
  mechanics::ParamMap p{{"c", c}, {"d", d}};
  return system_under_test(
      SystemModelSource{"three_base_particle", info.model(p), {}, 1.0, info.nh_model(p)});
}

const char* const kPorted[] = {"sec2:mu0-isometry", "lem:div", "e:N1", "lem:b",
                               "e:beta2",           "e:JK",    "e:AM", "prop:pm",
                               "prop:comp"};

bool has_degenerate_info(const Result& r) {
  for (const auto& s : r.subchecks)
    if (s.basis == Basis::info && s.name.find("(degenerate)") != std::string::npos) return true;
  return false;
}
int power_count(const Result& r) {
  int n = 0;
  for (const auto& s : r.subchecks) n += s.basis == Basis::power;
  return n;
}

}  // namespace

TEST(VerifySystem, GeneralClaimsConfirmOnAThreeDimensionalBase) {
  const Registry& reg = Registry::instance();
  const SystemUnderTest s = sut(1.0, 0.7);
  ASSERT_EQ(s.model->dim_base(), 3);
  for (const char* id : kPorted) {
    const Claim* c = reg.find(id);
    ASSERT_NE(c, nullptr) << id;
    EXPECT_TRUE(c->general && c->takes_system) << id;
    const Result r = reg.run(*c, 20260101, true, &s);
    EXPECT_EQ(r.verdict, Verdict::confirmed) << id << ": " << r.detail;
    EXPECT_TRUE(r.not_applicable.empty()) << id << ": " << r.not_applicable;
    EXPECT_NE(r.detail.find("three_base_particle"), std::string::npos) << id << ": " << r.detail;
    // β ≠ 0 and the constraint is not holonomic: every power test is measured.
    EXPECT_FALSE(has_degenerate_info(r)) << id << ": " << r.detail;
    EXPECT_GE(power_count(r), 1) << id << ": " << r.detail;
  }
}

TEST(VerifySystem, APowerTestTheSystemCannotSeparateIsReportedAsDegenerate) {
  const Registry& reg = Registry::instance();
  const SystemUnderTest flat = sut(0.0, 0.0);  // A = dz: β = 0, hl the inclusion
  for (const char* id : {"lem:b", "e:beta2", "lem:div", "sec2:mu0-isometry", "e:JK", "e:AM"}) {
    const Result r = reg.run(*reg.find(id), 20260101, true, &flat);
    EXPECT_EQ(r.verdict, Verdict::confirmed) << id << ": " << r.detail;
    EXPECT_TRUE(has_degenerate_info(r)) << id << ": " << r.detail;
  }
  // The volume density det μ0 = 1.96 (1 + 0.3 x²) is not constant: e:N1's
  // power test still separates.
  const Result n1 = reg.run(*reg.find("e:N1"), 20260101, true, &flat);
  EXPECT_EQ(n1.verdict, Verdict::confirmed) << n1.detail;
  EXPECT_FALSE(has_degenerate_info(n1)) << n1.detail;
  // The claims' own populations never declare a power test degenerate.
  for (const char* id : kPorted) {
    const Result r = reg.run(*reg.find(id), 20260101, true);
    EXPECT_FALSE(has_degenerate_info(r)) << id;
    EXPECT_GE(power_count(r), 1) << id;
  }
}

// thm:chap-diff and thm:main solve on T^2: they run on a built-in system whose
// declared base is that torus, on both branches of the measure verdict (the
// rolling disk preserves the volume, the robot with l != 0 preserves no
// measure), and do not apply to a base R^3.
TEST(VerifySystem, TheoremsOnTheTorusFollowTheDeclaredTopology) {
  const Registry& reg = Registry::instance();
  for (const char* name : {"rolling_disk", "robot"}) {
    const mechanics::SystemInfo& info = mechanics::system_registry().at(name);
    ASSERT_EQ(info.base_topology.periods.size(), 2u) << name;
    const SystemUnderTest s =
        system_under_test(SystemModelSource{name, info.model(mechanics::resolve_params(info, {})),
                                            info.base_topology.periods, info.base_topology.box});
    ASSERT_TRUE(s.base_is_standard_torus()) << name;
    for (const char* id : {"thm:chap-diff", "thm:main"}) {
      const Result r = reg.run(*reg.find(id), 20260101, true, &s);
      EXPECT_EQ(r.verdict, Verdict::confirmed) << name << " " << id << ": " << r.detail;
      EXPECT_NE(
          r.detail.find(std::string("measure ") + (std::string(name) == "robot" ? "no" : "yes")),
          std::string::npos)
          << name << " " << id << ": " << r.detail;
    }
  }
  const SystemUnderTest flat3 = sut(1.0, 0.7);
  for (const char* id : {"thm:chap-diff", "thm:main"}) {
    const Result r = reg.run(*reg.find(id), 20260101, true, &flat3);
    EXPECT_NE(r.not_applicable.find("T^2"), std::string::npos) << id << ": " << r.not_applicable;
  }
}

// Random points follow the declared topology: periodic coordinates in
// [0, period), lines and fibre coordinates in [-box, box].
TEST(VerifySystem, RandomPointsFollowTheDeclaredTopologyAndBox) {
  const mechanics::SystemInfo info = three_base_info();
  SystemModelSource src{
      "three_base_particle", info.model({{"c", 1.0}, {"d", 0.7}}), {2 * M_PI, 0.0, 3.0}, 0.25};
  const SystemUnderTest s = system_under_test(src);
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    const VecX x = s.random_base_point(rng), f = s.random_fibre_point(rng);
    EXPECT_TRUE(x(0) >= 0 && x(0) < 2 * M_PI) << x.transpose();
    EXPECT_TRUE(std::abs(x(1)) <= 0.25) << x.transpose();
    EXPECT_TRUE(x(2) >= 0 && x(2) < 3.0) << x.transpose();
    EXPECT_TRUE(std::abs(f(0)) <= 0.25) << f.transpose();
  }
  EXPECT_FALSE(s.base_is_standard_torus());
  src.periods = {1.0};  // wrong length
  EXPECT_THROW(system_under_test(src), nhdiff::InputError);
  src.periods = {};
  src.box = 0.0;
  EXPECT_THROW(system_under_test(src), nhdiff::InputError);
}

// prop:pm on both branches: the rolling disk (beta = 0, the volume) and the
// particle (beta exact and non-zero, N = (1 + f^2)^(-1/2)) preserve a
// measure, the robot with l != 0 (beta closed with non-zero periods) none;
// the detail names the verdict the run found.
TEST(VerifySystem, PreservedMeasureOnBothBranches) {
  const Registry& reg = Registry::instance();
  for (const auto& [name, preserved] : std::vector<std::pair<std::string, bool>>{
           {"rolling_disk", true}, {"particle", true}, {"robot", false}}) {
    const mechanics::SystemInfo& info = mechanics::system_registry().at(name);
    const SystemUnderTest s =
        system_under_test(SystemModelSource{name, info.model(mechanics::resolve_params(info, {})),
                                            info.base_topology.periods, info.base_topology.box});
    const Result r = reg.run(*reg.find("prop:pm"), 20260101, true, &s);
    EXPECT_EQ(r.verdict, Verdict::confirmed) << name << ": " << r.detail;
    EXPECT_NE(r.detail.find(preserved ? "verdict: preserved measure" : "verdict: no preserved"),
              std::string::npos)
        << name << ": " << r.detail;
  }
}

// e:JK's printed form is the abelian formula: the run decides whether the
// group is abelian from the brackets of its generators.  The rolling disk's
// R^2 translations commute (the claim runs and confirms), the robot's SE(2)
// fields do not (the claim does not apply, and says why).
TEST(VerifySystem, AbelianGroupIsDecidedByTheBracketsOfTheGenerators) {
  const Registry& reg = Registry::instance();
  for (const auto& [name, abelian] :
       std::vector<std::pair<std::string, bool>>{{"rolling_disk", true}, {"robot", false}}) {
    const mechanics::SystemInfo& info = mechanics::system_registry().at(name);
    const SystemUnderTest s =
        system_under_test(SystemModelSource{name, info.model(mechanics::resolve_params(info, {})),
                                            info.base_topology.periods, info.base_topology.box});
    ASSERT_EQ(s.model->dim_group(), abelian ? 2 : 3) << name;
    const Result r = reg.run(*reg.find("e:JK"), 20260101, true, &s);
    if (abelian) {
      EXPECT_EQ(r.verdict, Verdict::confirmed) << name << ": " << r.detail;
      EXPECT_TRUE(r.not_applicable.empty()) << name << ": " << r.not_applicable;
    } else {
      EXPECT_NE(r.not_applicable.find("is not abelian"), std::string::npos)
          << name << ": " << r.not_applicable;
    }
  }
}
