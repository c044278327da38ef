// budget.hpp: the dropped-path bias bound.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nhdiff/verify/budget.hpp"

using namespace nhdiff::verify;

TEST(Budget, WilsonUpperCoversAndStaysPositiveAtZero) {
  // 0 of M: k²/(M + k²).
  EXPECT_NEAR(wilson_upper(0, 20000, 4.0), 16.0 / 20016.0, 1e-15);
  // p = 0.1, M = 10000, k = 2: ≈ p + 2·0.003 = 0.106 (Wilson: 0.10613).
  const double u = wilson_upper(1000, 10000, 2.0);
  EXPECT_GT(u, 0.1 + 1.9 * 0.003);
  EXPECT_LT(u, 0.1 + 2.1 * 0.003);
  EXPECT_LE(wilson_upper(10, 10, 4.0), 1.0);
  EXPECT_TRUE(std::isnan(wilson_upper(11, 10, 4.0)));
  EXPECT_TRUE(std::isnan(wilson_upper(0, 0, 4.0)));
}

TEST(Budget, BoundHoldsForAKnownConditioning) {
  // f(X) = X with X ~ N(1, 1), "stopped" when X > 2 (P = 0.1587): the
  // survivors' mean E[X | X ≤ 2] = 1 − φ(1)/Φ(1) = 0.71234; the true mean is
  // 1, so the conditioning bias is 0.28766.  E X² = 2.  The bound with the
  // exact P: √0.1587·√2·(1 + √(0.1587/0.8413)) = 0.8109 ≥ 0.28766.
  const double P = 0.15865525393145707;
  const std::int64_t M = 1000000;
  const auto stopped = static_cast<std::int64_t>(std::llround(P * M));
  const SurvivalBias b = survival_bias(stopped, M, 2.0, 4.0);
  EXPECT_GT(b.bound, 0.28766);
  EXPECT_GT(b.p_upper, P);
  EXPECT_LT(b.p_upper, P + 5 * std::sqrt(P * (1 - P) / M));
  EXPECT_NEAR(b.bound,
              std::sqrt(b.p_upper) * std::sqrt(2.0) * (1 + std::sqrt(b.p_upper / (1 - b.p_upper))),
              1e-15);
  // A mutant that dropped the survivors' renormalisation term would give
  // √P√2 = 0.563, still above 0.288 here; the bound's shape is checked above.
}

TEST(Budget, NonFiniteInputGivesNaN) {
  EXPECT_TRUE(std::isnan(survival_bias(0, 100, std::nan(""), 4.0).bound));
  EXPECT_TRUE(std::isnan(survival_bias(0, 100, -1.0, 4.0).bound));
  EXPECT_TRUE(std::isnan(survival_bias(5, 0, 1.0, 4.0).bound));
  EXPECT_EQ(survival_bias(0, 100, 0.0, 4.0).bound, 0.0);
}
