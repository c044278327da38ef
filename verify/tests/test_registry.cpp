// The claim registry: catalogue completeness against CLAIMS.md, erratum
// rules, per-claim seeds.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "nhdiff/verify/checks.hpp"
#include "nhdiff/verify/registry.hpp"
#include "nhdiff/verify/report.hpp"

using namespace nhdiff::verify;

TEST(Registry, CatalogueMatchesClaimsMd) {
  std::ifstream in(NHDIFF_CLAIMS_MD);
  if (!in) GTEST_SKIP() << "CLAIMS.md not found at " << NHDIFF_CLAIMS_MD;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::regex row(R"(\n\| `([^`]+)` \|)");
  std::set<std::string> wanted;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), row); it != std::sregex_iterator();
       ++it)
    wanted.insert((*it)[1]);
  ASSERT_GT(wanted.size(), 40u);
  std::set<std::string> have;
  for (const auto& c : Registry::instance().claims()) have.insert(c.id);
  for (const auto& id : wanted) EXPECT_TRUE(have.count(id)) << "catalogue lacks " << id;
  for (const auto& id : have) EXPECT_TRUE(wanted.count(id)) << "not in CLAIMS.md: " << id;
}

TEST(Registry, SeedsDependOnIdAndGlobalSeedOnly) {
  EXPECT_EQ(Registry::claim_seed(1, "e:JK"), Registry::claim_seed(1, "e:JK"));
  EXPECT_NE(Registry::claim_seed(1, "e:JK"), Registry::claim_seed(2, "e:JK"));
  EXPECT_NE(Registry::claim_seed(1, "e:JK"), Registry::claim_seed(1, "e:C"));
}

TEST(Registry, CorrectedWithoutErratumFails) {
  Registry r;
  r.add_catalogue_entry("x", "ref", "statement");
  r.add_check(
      "x", Kind::identity,
      [](const Context&) { return identity_result(0.0, 1.0, "", /*corrected=*/true); }, __FILE__);
  EXPECT_EQ(r.run(*r.find("x"), 0, true).verdict, Verdict::failed);
}

TEST(Registry, VerdictNeedsIndependentEvidence) {
  // A legacy Result (no declared sub-checks) and a consistency-only one fail
  // in Registry::run; one evidence sub-check confirms.
  Registry r;
  r.add_catalogue_entry("legacy", "ref", "statement");
  r.add_catalogue_entry("consistency", "ref", "statement");
  r.add_catalogue_entry("evidence", "ref", "statement");
  r.add_check(
      "legacy", Kind::identity, [](const Context&) { return identity_result(0.0, 1.0, ""); },
      __FILE__);
  r.add_check(
      "consistency", Kind::identity,
      [](const Context&) {
        Checks c;
        c.consistency("P + (I - P) = I", 0.0, 1.0);
        return c.result("");
      },
      __FILE__);
  r.add_check(
      "evidence", Kind::identity,
      [](const Context&) {
        Checks c;
        c.consistency("P + (I - P) = I", 0.0, 1.0);
        c.evidence("against finite differences", Method::finite_differences, 0.5, 1.0);
        return c.result("");
      },
      __FILE__);
  const Result a = r.run(*r.find("legacy"), 0, true);
  EXPECT_EQ(a.verdict, Verdict::failed);
  EXPECT_NE(a.detail.find("no declared sub-checks"), std::string::npos) << a.detail;
  EXPECT_EQ(r.run(*r.find("consistency"), 0, true).verdict, Verdict::failed);
  const Result c = r.run(*r.find("evidence"), 0, true);
  EXPECT_EQ(c.verdict, Verdict::confirmed);
  EXPECT_EQ(c.carried_by, "against finite differences");
}

TEST(Registry, UnknownIdAndDoubleRegistrationRejected) {
  Registry r;
  r.add_catalogue_entry("x", "ref", "statement");
  auto fn = [](const Context&) { return identity_result(0.0, 1.0, ""); };
  EXPECT_THROW(r.add_check("nope", Kind::identity, fn, __FILE__), std::logic_error);
  r.add_check("x", Kind::identity, fn, __FILE__);
  EXPECT_THROW(r.add_check("x", Kind::identity, fn, __FILE__), std::logic_error);
}

TEST(Registry, ThrowingCheckIsFailedNotCrash) {
  Registry r;
  r.add_catalogue_entry("x", "ref", "statement");
  r.add_check(
      "x", Kind::identity, [](const Context&) -> Result { throw std::runtime_error("boom"); },
      __FILE__);
  Result res = r.run(*r.find("x"), 0, true);
  EXPECT_EQ(res.verdict, Verdict::failed);
  EXPECT_NE(res.detail.find("boom"), std::string::npos);
}

TEST(Registry, NanResidualIsFailed) {
  EXPECT_EQ(identity_result(std::nan(""), 1.0, "").verdict, Verdict::failed);
  EXPECT_EQ(statistical_result(1.0, 1.0, std::nan(""), 3, 0, "").verdict, Verdict::failed);
  EXPECT_EQ(statistical_result(1.0, 1.1, 0.01, 3, 0.0, "").verdict, Verdict::failed);
  EXPECT_EQ(statistical_result(1.0, 1.02, 0.01, 3, 0.0, "").verdict, Verdict::confirmed);
}

TEST(Registry, ErrataAreCompleteAndNameARegisteredClaim) {
  // Every erratum lives on a catalogue claim (so it names one) and has all
  // three parts; the rendered errata list exactly those claims.
  const Registry& reg = Registry::instance();
  const std::string errata = render_errata(reg);
  for (const auto& c : reg.claims()) {
    if (!c.erratum) continue;
    EXPECT_TRUE(c.check) << c.id << " has an erratum but no check";
    EXPECT_FALSE(c.erratum->printed.empty()) << c.id;
    EXPECT_FALSE(c.erratum->correct.empty()) << c.id;
    EXPECT_FALSE(c.erratum->evidence.empty()) << c.id;
    EXPECT_NE(errata.find("`" + c.id + "`"), std::string::npos) << c.id;
  }
}
