// work_precision(): rows per scheme and step count, refusals as rows, the
// strong error falling with the step, cheapest() honouring its tolerance.
#include <gtest/gtest.h>

#include <cmath>

#include "nhdiff/stochastic/work_precision.hpp"
#include "test_systems.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

TEST(WorkPrecision, RowsErrorsAndCheapest) {
  const double mu = 0.3, sg = 0.5;
  System gbm = erase(test_systems::gbm(mu, sg), "gbm");
  WorkPrecisionProblem p;
  p.name = "gbm";
  p.system = &gbm;
  p.x0 = VecX::Constant(1, 1.0);
  p.t_end = 1.0;
  p.exact_mean = VecX::Constant(1, std::exp(mu));
  p.exact_path = [&](const BrownianPath& path) {
    return VecX(VecX::Constant(1, std::exp((mu - 0.5 * sg * sg) + sg * path.total(0)(0))));
  };
  WorkPrecisionOptions o;
  o.schemes = {"euler-maruyama", "milstein"};
  o.steps = {4, 64};
  o.paths = 4000;
  o.strong_paths = 400;
  o.seed = 5;
  const auto rows = work_precision(p, o);
  ASSERT_EQ(rows.size(), 4u);
  for (const auto& r : rows) {
    EXPECT_TRUE(r.refused.empty());
    EXPECT_TRUE(std::isfinite(r.weak_error) && std::isfinite(r.weak_se) && r.weak_se > 0);
    EXPECT_TRUE(std::isfinite(r.strong_error));
    EXPECT_GT(r.ns_per_path, 0);
  }
  // Euler–Maruyama: strong order ½, so 16× the steps cut the RMS error by
  // ≈ 4 (accept > 2.5); Milstein: order 1, ≈ 16 (accept > 8).
  EXPECT_GT(rows[0].strong_error / rows[1].strong_error, 2.5);
  EXPECT_GT(rows[2].strong_error / rows[3].strong_error, 8.0);
  const auto best = cheapest(rows, 0.5);
  ASSERT_TRUE(best.has_value());
  EXPECT_LE(best->weak_error + 2 * best->weak_se, 0.5);
  EXPECT_FALSE(cheapest(rows, 0.0).has_value());
  EXPECT_NE(work_precision_markdown(rows).find("milstein"), std::string::npos);
}

TEST(WorkPrecision, RefusalIsARowAndBadInputIsRefused) {
  System trig = erase(test_systems::trig2(), "trig2");  // general (non-commutative) noise
  WorkPrecisionProblem p;
  p.name = "trig2";
  p.system = &trig;
  p.x0 = VecX::Zero(2);
  p.exact_mean = VecX::Zero(2);
  WorkPrecisionOptions o;
  o.schemes = {"milstein"};
  o.steps = {4};
  o.paths = 100;
  const auto rows = work_precision(p, o);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_FALSE(rows[0].refused.empty());
  p.exact_mean = VecX::Zero(3);
  EXPECT_THROW((void)work_precision(p, o), InputError);
}
