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
        c.printed_as("against finite differences");
        return c.result("");
      },
      __FILE__);
  // A check that types its own verdict: the registry decides from the
  // sub-checks instead (issue 22 item 1).
  r.add_catalogue_entry("typed", "ref", "statement");
  r.add_check(
      "typed", Kind::identity,
      [](const Context&) {
        Checks c;
        c.evidence("derived form", Method::closed_form, 0.0, 1.0);
        c.printed("printed form", 10.0, 1.0, 3.0);
        Result res = c.result("");
        res.verdict = Verdict::confirmed;  // what the run rejected
        return res;
      },
      __FILE__, Erratum{"printed", "correct", "evidence"});
  EXPECT_EQ(r.run(*r.find("typed"), 0, true).verdict, Verdict::corrected);
  const Result a = r.run(*r.find("legacy"), 0, true);
  EXPECT_EQ(a.verdict, Verdict::failed);
  EXPECT_NE(a.detail.find("no independent evidence"), std::string::npos) << a.detail;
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
  for (const auto& c : reg.claims()) {
    if (!c.erratum) continue;
    EXPECT_TRUE(c.check) << c.id << " has an erratum but no check";
    EXPECT_FALSE(c.erratum->printed.empty()) << c.id;
    EXPECT_FALSE(c.erratum->correct.empty()) << c.id;
    EXPECT_FALSE(c.erratum->evidence.empty()) << c.id;
  }
}

// Issue 22 item 1: the errata come from the run — a corrected verdict with
// its printed sub-checks' numbers; an erratum text whose run accepted the
// printed form is not an erratum.
TEST(Registry, ErrataAreRenderedFromTheRun) {
  Claim rejected{"x:rej",        "Sec. 1", "s",
                 Kind::identity, nullptr,  Erratum{"printed text", "correct text", "derivation"},
                 "here.cpp"};
  Claim accepted{"x:acc",    "Sec. 2", "s", Kind::identity, nullptr, Erratum{"p", "c", "e"},
                 "there.cpp"};
  Checks a;
  a.evidence("derived", Method::closed_form, 1e-16, 1e-12);
  a.printed("printed sign", 0.75, 1e-12, 1e-10);
  Checks b;
  b.evidence("derived", Method::closed_form, 1e-16, 1e-12);
  b.printed_as("derived");
  const std::vector<RunRecord> runs{{&rejected, a.result("")}, {&accepted, b.result("")}};
  ASSERT_EQ(runs[0].result.verdict, Verdict::corrected);
  ASSERT_EQ(runs[1].result.verdict, Verdict::confirmed);
  const std::string e = render_errata(runs, 7, true);
  EXPECT_NE(e.find("## `x:rej`"), std::string::npos) << e;
  EXPECT_NE(e.find("REJECTED: printed sign — residual 0.75 (accepted <= 1e-12, rejected > 1e-10)"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("printed text"), std::string::npos);
  EXPECT_EQ(e.find("## `x:acc`"), std::string::npos) << e;
  EXPECT_NE(e.find("`x:acc (confirmed)`"), std::string::npos) << e;
  EXPECT_NE(e.find("seed 7"), std::string::npos);
}
