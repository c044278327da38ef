// Sub-checks and the tolerance policy (issue #8 items 3 and 6): a verdict
// needs independent evidence; NaN fails every kind of sub-check; the
// headline is the worst evidence sub-check; the policy's numbers are what
// its formulas say.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/tolerance.hpp"

using namespace nhdiff::verify;

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}

TEST(Checks, ConsistencyAloneCannotConfirm) {
  Checks c;
  c.consistency("P + (I - P) = I", 1e-17, 1e-15, "by construction");
  c.guard("rank", true);
  Result r = c.result("head");
  EXPECT_EQ(r.verdict, Verdict::failed);
  EXPECT_NE(r.detail.find("no independent evidence"), std::string::npos) << r.detail;
  EXPECT_TRUE(r.carried_by.empty());
}

TEST(Checks, EvidenceCarriesAndWorstRatioIsHeadline) {
  Checks c;
  c.evidence("fd", Method::finite_differences, 1e-9, 1e-8);  // ratio 0.1
  c.evidence("ode", Method::ode, 5e-8, 1e-7);                // ratio 0.5: headline
  c.consistency("construction", 1e-30, 1e-15);               // never headline
  c.power("wrong sign rejected", 1.0, 1e-3);
  c.printed_as("fd");  // never the headline either
  Result r = c.result("head");
  EXPECT_EQ(r.verdict, Verdict::confirmed);
  EXPECT_EQ(r.carried_by, "ode");
  EXPECT_DOUBLE_EQ(r.residual, 5e-8);
  EXPECT_DOUBLE_EQ(r.tolerance, 1e-7);
  EXPECT_EQ(r.subchecks.size(), 5u);
}

// Issue 22 item 1: the verdict is the rule's over the run's sub-checks.
TEST(Checks, VerdictRuleReadsThePrintedSubChecks) {
  auto with = [](double printed_residual) {
    Checks c;
    c.evidence("derived form vs closed form", Method::closed_form, 1e-16, 1e-12);
    c.printed("printed form", printed_residual, 1e-12, 1e-10);
    return c.result("h");
  };
  EXPECT_EQ(with(1e-16).verdict, Verdict::confirmed);  // accepted
  EXPECT_EQ(with(0.3).verdict, Verdict::corrected);    // rejected
  const Result mid = with(1e-11);                      // between the band and the threshold
  EXPECT_EQ(mid.verdict, Verdict::failed);
  EXPECT_NE(mid.detail.find("neither accepted nor rejected"), std::string::npos) << mid.detail;
  EXPECT_EQ(with(kNaN).verdict, Verdict::failed);  // a NaN printed form decides nothing
  EXPECT_NE(with(0.3).detail.find("REJECTED"), std::string::npos);
  {  // rejected, but the evidence for the derived form fails: failed, not corrected
    Checks c;
    c.evidence("derived form", Method::closed_form, 2.0, 1.0);
    c.printed("printed form", 0.3, 1e-12, 1e-10);
    EXPECT_EQ(c.result("h").verdict, Verdict::failed);
  }
  {  // no printed sub-check: the paper's statement was not evaluated
    Checks c;
    c.evidence("e", Method::closed_form, 0.0, 1.0);
    const Result r = c.result("h");
    EXPECT_EQ(r.verdict, Verdict::failed);
    EXPECT_NE(r.detail.find("no printed sub-check"), std::string::npos) << r.detail;
  }
  {  // one printed part accepted, one rejected: corrected
    Checks c;
    c.evidence("e", Method::closed_form, 0.0, 1.0);
    c.printed_as("e");
    c.printed("printed sign", 5.0, 1.0, 3.0);
    EXPECT_EQ(c.result("h").verdict, Verdict::corrected);
  }
}

TEST(Checks, PrintedFormsAndTheirBands) {
  Checks c;
  EXPECT_THROW(c.printed_as("no such evidence"), std::logic_error);
  EXPECT_THROW(c.printed("threshold below band", 0.0, 1.0, 0.5), std::logic_error);
  c.evidence_stat("mc", Method::monte_carlo, 1.1, 1.0, 0.02, 4.0, 0.025);  // band 0.105
  const SubCheck& p = c.printed_as("mc");
  EXPECT_EQ(p.basis, Basis::printed);
  EXPECT_NEAR(p.tolerance, 0.105, 1e-15);
  EXPECT_NEAR(p.reject, 0.315, 1e-15);
  EXPECT_DOUBLE_EQ(p.stderr_, 0.02);
  EXPECT_TRUE(p.ok);
  // A statistical printed value: band k se + bias, rejected beyond 3 bands.
  const SubCheck& s = c.printed_stat("printed value", 1.0, 1.5, 0.02, 4.0, 0.02);
  EXPECT_NEAR(s.tolerance, 0.1, 1e-15);
  EXPECT_TRUE(s.rejected);
  const SubCheck& a = c.printed_stat("printed value 2", 1.0, 1.05, 0.02, 4.0, 0.02);
  EXPECT_TRUE(a.ok);
  EXPECT_FALSE(a.rejected);
  EXPECT_EQ(decide_verdict(c.subchecks()), Verdict::corrected);
}

TEST(Checks, AnyFailingSubCheckFails) {
  for (int which = 0; which < 4; ++which) {
    Checks c;
    c.evidence("e", Method::closed_form, which == 0 ? 2.0 : 0.5, 1.0);
    c.consistency("c", which == 1 ? 2.0 : 0.5, 1.0);
    c.power("p", which == 2 ? 0.5 : 2.0, 1.0);
    c.guard("g", which != 3);
    c.info("i", "reported only");
    EXPECT_EQ(c.result("h").verdict, Verdict::failed) << "sub-check " << which;
  }
}

TEST(Checks, NaNFailsEveryKind) {
  {
    Checks c;
    c.evidence("e", Method::monte_carlo, kNaN, 1.0);
    Result r = c.result("h");
    EXPECT_EQ(r.verdict, Verdict::failed);
    EXPECT_TRUE(std::isnan(r.residual)) << "a NaN evidence residual becomes the headline";
  }
  {
    Checks c;
    c.evidence("e", Method::closed_form, 0.1, 1.0);
    c.evidence("nan tol", Method::closed_form, 0.1, kNaN);
    EXPECT_EQ(c.result("h").verdict, Verdict::failed);
  }
  {
    Checks c;
    c.evidence("e", Method::closed_form, 0.1, 1.0);
    c.power("p", kNaN, 1.0);  // a NaN miss rejects nothing
    EXPECT_EQ(c.result("h").verdict, Verdict::failed);
  }
  {
    Checks c;
    c.evidence_stat("mc", Method::monte_carlo, 1.0, 1.0, kNaN, 4.0, 0.0);
    EXPECT_EQ(c.result("h").verdict, Verdict::failed);
  }
}

TEST(Checks, EvidenceNeedsAMethod) {
  Checks c;
  EXPECT_THROW(c.evidence("e", Method::none, 0.0, 1.0), std::logic_error);
}

TEST(Checks, StatisticalEvidenceIsKSigmaPlusBias) {
  Checks c;
  c.evidence_stat("mc", Method::monte_carlo, 1.1, 1.0, 0.02, 4.0, 0.025);
  c.printed_as("mc");
  Result r = c.result("h");
  EXPECT_EQ(r.verdict, Verdict::confirmed);
  EXPECT_NEAR(r.tolerance, 0.105, 1e-15);
  EXPECT_DOUBLE_EQ(r.stderr_, 0.02);
  Checks d;
  d.evidence_stat("mc", Method::monte_carlo, 1.2, 1.0, 0.02, 4.0, 0.025);
  d.printed_as("mc");
  EXPECT_EQ(d.result("h").verdict, Verdict::failed);
}

TEST(Checks, RequireEvidenceOnLegacyResults) {
  Result r;
  r.verdict = Verdict::confirmed;
  r.residual = 0;
  r.tolerance = 1;
  require_evidence(r);
  EXPECT_EQ(r.verdict, Verdict::failed);
}

TEST(Tolerance, PolicyFormulas) {
  const double e = tol::kEps;
  EXPECT_DOUBLE_EQ(tol::rounding(100, 2.0).value, 10 * 100 * 2.0 * e);
  EXPECT_DOUBLE_EQ(tol::algebraic(4, 50).value, 10 * 64 * 50 * e);
  EXPECT_DOUBLE_EQ(tol::ode(1e-10, 300).value, 10 * 300 * 1e-10);
  EXPECT_NEAR(tol::finite_difference(2, 1e-4, 3.0, 1.0).value, 10 * (3e-8 + e / 1e-4), 1e-22);
  EXPECT_DOUBLE_EQ(tol::discretisation(0.5, 0.01, 1.0).value, 0.005);
  EXPECT_DOUBLE_EQ(tol::quadrature(1e-9).value, 1e-8);
  EXPECT_NE(tol::algebraic(4, 50).why.find("kappa"), std::string::npos);
  EXPECT_NE(tol::fixed(0.3, "interval width cap").text().find("0.3"), std::string::npos);
}

TEST(Tolerance, RefusesBadInput) {
  EXPECT_THROW(tol::algebraic(4, 0.5), std::invalid_argument);  // κ < 1 is not a condition number
  EXPECT_THROW(tol::algebraic(4, kNaN), std::invalid_argument);
  EXPECT_THROW(tol::rounding(-1), std::invalid_argument);
  EXPECT_THROW(tol::ode(0, 10), std::invalid_argument);
  EXPECT_THROW(tol::fixed(1e-3, ""), std::invalid_argument);
  EXPECT_THROW(tol::k_sigma(0), std::invalid_argument);
}

TEST(Tolerance, KSigmaIsTheNormalQuantile) {
  // Φ⁻¹(1 − 0.025) = 1.959964 (one comparison at α = 0.05).
  EXPECT_NEAR(tol::k_sigma(1, 0.05), 1.959963985, 1e-8);
  // Bonferroni over 10 comparisons at α = 1e-4: Φ⁻¹(1 − 5e-6) = 4.417173.
  EXPECT_NEAR(tol::k_sigma(10, 1e-4), 4.41717341, 1e-6);
  EXPECT_GT(tol::k_sigma(20), tol::k_sigma(2));
}
