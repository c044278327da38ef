// A user's Chaplygin system behind ErasedChaplygin (erased_chaplygin.hpp),
// the route every chaplygin_system_info entry takes: the erased functions
// equal the system's own at every listed scalar; the model, the registry
// entry's drift and its simulation equal the direct (typed) constructions;
// a system that declares simd_lanes simulates on the batch engine, one that
// does not on the type-erased engine, and asking the latter for lanes is an
// error that says why.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/mechanics/simulation.hpp"
#include "nhdiff/mechanics/system_info.hpp"
#include "nhdiff/mechanics/system_registry.hpp"
#include "nhdiff/mechanics/systems/robot.hpp"
#include "nhdiff/stochastic/schemes.hpp"

using namespace nhdiff;
using namespace nhdiff::mechanics;

namespace {

/// The robot without the lanes declaration (a user's system that branches
/// on a coordinate would be such a type).
struct ScalarOnlyRobot {
  RobotSystem r;
  int dim_q() const { return r.dim_q(); }
  int dim_base() const { return r.dim_base(); }
  int dim_group() const { return r.dim_group(); }
  template <class S>
  Mat<S> metric(const Vec<S>& q) const {
    return r.metric<S>(q);
  }
  template <class S>
  Mat<S> connection(const Vec<S>& q) const {
    return r.connection<S>(q);
  }
  template <class S>
  Mat<S> generators(const Vec<S>& q) const {
    return r.generators<S>(q);
  }
};

template <class S>
Vec<S> lift(const VecX& q) {
  Vec<S> v(q.size());
  for (int i = 0; i < q.size(); ++i) v(i) = S(q(i));
  return v;
}

template <class S>
void expect_same(const Mat<S>& a, const Mat<S>& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (int i = 0; i < a.size(); ++i) EXPECT_EQ(ad::value(a(i)), ad::value(b(i)));
}

ChaplyginDescription robot_description(const std::string& name) {
  ChaplyginDescription d;
  d.name = name;
  d.description = "the robot through the user route";
  d.params = {{"R", RobotParams{}.R, "wheel radius"}};
  d.coords = {"psi1", "psi2", "x", "y", "theta"};
  d.base.periods = {2 * M_PI, 2 * M_PI};
  d.group = "SE(2)";
  return d;
}

}  // namespace

TEST(ErasedChaplygin, EqualsTheSystemAtEveryListedScalar) {
  const RobotSystem sys{RobotParams{}};
  const ErasedChaplygin e = erase_chaplygin(sys);
  EXPECT_EQ(e.dim_q(), 5);
  EXPECT_EQ(e.dim_base(), 2);
  EXPECT_EQ(e.dim_group(), 3);
  EXPECT_TRUE(e.lanes());
  VecX q(5);
  q << 0.3, -1.2, 0.7, 2.0, 0.9;
  auto check = [&](auto tag) {
    using S = decltype(tag);
    const Vec<S> qs = lift<S>(q);
    expect_same<S>(e.metric<S>(qs), sys.metric<S>(qs));
    expect_same<S>(e.connection<S>(qs), sys.connection<S>(qs));
    expect_same<S>(e.generators<S>(qs), sys.generators<S>(qs));
  };
  check(double{});
  check(ErasedChaplygin::D1{});
  check(ErasedChaplygin::D2{});
  // Lanes: the first lane's value (ad::value of a batch is not defined, so
  // compare lane 0 of the metric directly).
  const Vec<simd::Batch> qb = lift<simd::Batch>(q);
  const Mat<simd::Batch> gb = e.metric<simd::Batch>(qb), gs = sys.metric<simd::Batch>(qb);
  for (int i = 0; i < gb.size(); ++i) EXPECT_EQ(gb(i).get(0), gs(i).get(0));
}

TEST(ErasedChaplygin, ModelAndEntryEqualTheTypedConstructions) {
  RobotParams p;
  const auto direct = make_chaplygin_model(RobotSystem{p});
  const auto erased = make_chaplygin_model(erase_chaplygin(RobotSystem{p}));
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> U(-3, 3);
  for (int k = 0; k < 10; ++k) {
    VecX x(2);
    x << U(g), U(g);
    const VecX b1 = direct->drift(x), b2 = erased->drift(x);
    const VecX be1 = direct->beta(x), be2 = erased->beta(x);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(b1(i), b2(i));  // the same arithmetic behind one indirect call
      EXPECT_EQ(be1(i), be2(i));
    }
  }
  // The registry entry of the user route against the built-in robot's.
  const SystemInfo user =
      chaplygin_system_info(robot_description("robot_user"), [](const ParamMap& m) {
        RobotParams q;
        q.R = m.at("R");
        return RobotSystem{q};
      });
  const SystemInfo& builtin = system_registry().at("robot");
  const ParamMap at{{"psi1", 0.4}, {"psi2", -0.3}};
  const DriftResult du = user.drift({{"R", p.R}}, at);
  const DriftResult db = builtin.drift(resolve_params(builtin, {}), at);
  ASSERT_EQ(du.b.size(), db.b.size());
  for (int i = 0; i < du.b.size(); ++i)
    EXPECT_NEAR(du.b(i), db.b(i), 1e-14 * (1 + std::abs(db.b(i))));
}

TEST(ErasedChaplygin, LanesDecideTheEngine) {
  // Declared lanes: the entry has batch kernels (runtime dimensions) whose
  // numbers match the built-in robot's (static dimensions) to rounding.
  const SystemInfo user =
      chaplygin_system_info(robot_description("robot_user"), [](const ParamMap& m) {
        RobotParams q;
        q.R = m.at("R");
        return RobotSystem{q};
      });
  const ParamMap start{{"psi1", 0.3}, {"theta", 0.4}};
  const SimulationSpec su = user.simulate({{"R", RobotParams{}.R}}, start);
  const SystemInfo& builtin = system_registry().at("robot");
  const SimulationSpec sb = builtin.simulate(resolve_params(builtin, {}), start);
  ASSERT_TRUE(static_cast<bool>(su.batch));
  stochastic::EnsembleOptions o;
  o.paths = 512;
  o.steps = 20;
  o.seed = 5;
  const auto ru = su.batch(o, "euler-heun"), rb = sb.batch(o, "euler-heun");
  for (int c = 0; c < 5; ++c)
    // Same equation, same increments; the fixed-size and the heap-sized
    // intermediates round differently: 20 steps of O(100) operations.
    EXPECT_NEAR(ru.mean(0, c), rb.mean(0, c), 1e-11 * (1 + std::abs(rb.mean(0, c)))) << c;
  ASSERT_TRUE(static_cast<bool>(su.batch_pair));

  // Without the declaration: the type-erased engine only, and the erased
  // system refuses lanes by name.
  const SystemInfo scalar =
      chaplygin_system_info(robot_description("robot_scalar"), [](const ParamMap& m) {
        RobotParams q;
        q.R = m.at("R");
        return ScalarOnlyRobot{RobotSystem{q}};
      });
  const SimulationSpec ss = scalar.simulate({{"R", RobotParams{}.R}}, start);
  EXPECT_FALSE(static_cast<bool>(ss.batch));
  EXPECT_EQ(choose_engine(ss, "euler-heun", 0), "ensemble");
  const ErasedChaplygin e = erase_chaplygin(ScalarOnlyRobot{RobotSystem{RobotParams{}}});
  EXPECT_FALSE(e.lanes());
  try {
    (void)e.metric<simd::Batch>(Vec<simd::Batch>::Zero(5));
    ADD_FAILURE() << "no error";
  } catch (const std::logic_error& err) {
    EXPECT_NE(std::string(err.what()).find("does not declare simd_lanes"), std::string::npos);
  }
  // The type-erased engine's run of the scalar-only entry has the built-in's
  // law (its own Philox stream): within 5 se per coordinate.
  o.paths = 2000;
  const auto rs =
      stochastic::run_ensemble(ss.system, *stochastic::make_scheme("euler-heun"), ss.x0, o);
  o.paths = 4000;
  const auto rr = sb.batch(o, "euler-heun");
  for (int c = 0; c < 5; ++c) {
    const double se = std::hypot(rs.stderr_(0, c), rr.stderr_(0, c));
    EXPECT_LE(std::abs(rs.mean(0, c) - rr.mean(0, c)), 5 * se + 1e-12) << c;
  }
}
