// Issue 24 items 3–4 and issue 23 item 3 (the hitches of the command line):
// strict numbers with one rule on every subcommand, limits refused before
// any work, the user's input named in errors from inside, non-finite runs
// failing unless --allow-nonfinite, several --at points, full precision.
// Every case here reproduces a failure found at ae0f7ae.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cli_test_util.hpp"

namespace {
using nhdiff_cli_test::lines;
using nhdiff_cli_test::run;
using nhdiff_cli_test::RunResult;

bool has(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

/// One line on stderr, exit status 2, naming every string of `names`.
void expect_refused(const std::string& args, std::initializer_list<const char*> names) {
  const RunResult r = run(args, true);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
  EXPECT_EQ(lines(r.out), 1) << args << "\n" << r.out;
  for (const char* n : names) EXPECT_TRUE(has(r.out, n)) << args << ": '" << n << "' in\n" << r.out;
}
}  // namespace

TEST(CliNumbers, SeedsAreNeverWrapped) {
  // Both used to run as 18446744073709551615.
  expect_refused("simulate wheels --paths 8 --steps 2 --seed -1", {"--seed", "-1", "out of range"});
  expect_refused("simulate wheels --paths 8 --steps 2 --seed 18446744073709551616",
                 {"--seed", "18446744073709551616", "out of range"});
  expect_refused("verify --seed abc --list", {"--seed", "'abc'", "not a non-negative integer"});
  expect_refused("plan wheels --seed 1.5", {"--seed", "1.5"});
  expect_refused("report --seed -3 --figures-only", {"--seed", "out of range"});
  // The largest seed is accepted and echoed exactly.
  const RunResult r = run("simulate wheels --paths 8 --steps 2 --seed 18446744073709551615 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["seed"].get<std::uint64_t>(), 18446744073709551615ull);
}

TEST(CliNumbers, NonFiniteRealsAreRefused) {
  // --t-end nan used to run with t_end = 1.
  expect_refused("simulate wheels --paths 8 --steps 2 --t-end nan", {"--t-end", "'nan'", "finite"});
  expect_refused("simulate wheels --paths 8 --steps 2 --t-end inf", {"--t-end", "finite"});
  expect_refused("simulate wheels --paths 8 --steps 2 --t-end 1e400",
                 {"--t-end", "overflows a double"});
  expect_refused("simulate wheels --paths 8 --steps 2 --t-end -1", {"--t-end", "positive"});
  expect_refused("simulate wheels --paths 8 --steps 2 --t-end 1x", {"--t-end", "not a number"});
  // drift robot --at psi1=nan used to succeed.
  expect_refused("drift robot --at psi1=nan --at psi2=0", {"--at psi1", "'nan'", "finite"});
  expect_refused("drift robot --param R=inf", {"--param R", "finite"});
  expect_refused("simulate wheels --paths 8 --steps 2 --start psi1=nan",
                 {"--start psi1", "finite"});
  expect_refused("simulate wheels --paths 8 --steps 2 --times 1,nan", {"--times", "finite"});
}

TEST(CliNumbers, JobsAndThreadsFollowOneRuleEverywhere) {
  // verify --jobs 0/-1/100000 and report --threads 0 used to be accepted.
  for (const char* v : {"0", "-1", "100000"}) {
    expect_refused(std::string("verify --list --jobs ") + v, {"--jobs", "[1, 1024]"});
    expect_refused(std::string("report --figures-only --jobs ") + v, {"--jobs", "[1, 1024]"});
    expect_refused(std::string("report --figures-only --threads ") + v, {"--threads", "[1, 1024]"});
    expect_refused(std::string("simulate wheels --paths 8 --steps 2 --threads ") + v,
                   {"--threads", "[1, 1024]"});
    expect_refused(std::string("plan wheels --threads ") + v, {"--threads", "[1, 1024]"});
  }
  expect_refused("simulate wheels --paths 8 --steps 2 --threads 2.5", {"--threads", "'2.5'"});
}

TEST(CliNumbers, TheJsonSaysHowManyThreadsRan) {
  // 100 paths are 2 blocks: 16 threads requested, at most 2 run.
  const RunResult r = run("simulate wheels --paths 100 --steps 2 --threads 16 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["threads_requested"], 16);
  EXPECT_GE(j["threads"].get<int>(), 1);
  EXPECT_LE(j["threads"].get<int>(), 2);
}

TEST(CliNumbers, LimitsAreRefusedBeforeAnyWork) {
  // Used to end in "merge tree incomplete after all blocks" and std::bad_alloc.
  expect_refused("simulate wheels --paths 9223372036854775807 --steps 2",
                 {"--paths", "1125899906842624"});
  expect_refused("simulate wheels --paths 99999999999999999999 --steps 2",
                 {"--paths", "out of range"});
  expect_refused("simulate wheels --paths 8 --steps 2147483647", {"--steps", "100000000"});
  expect_refused("simulate wheels --paths 0 --steps 2", {"--paths", "[1, "});
  expect_refused("plan wheels --steps 0", {"--steps", "[1, "});
}

TEST(CliNumbers, NonFinitePathsFailTheRunUnlessAllowed) {
  // c = 1e-170 makes the wheels' statistics overflow: the run used to exit 0
  // with a mean of 1e167 and stderr null.
  const std::string args = "simulate wheels --paths 64 --steps 4 --param c=1e-170 --json";
  const RunResult r = run(args, false);
  EXPECT_EQ(r.status, 1);
  const RunResult e = run(args, true);  // stdout and stderr together
  EXPECT_EQ(e.status, 1);
  EXPECT_TRUE(has(e.out, "--allow-nonfinite")) << e.out;
  EXPECT_TRUE(has(e.out, "--param c=1e-170")) << e.out;
  const auto j = nlohmann::json::parse(r.out);  // the results are still written in full
  // The states (~1e167) are finite, but their squares would overflow the
  // statistics: such paths count as exploded, reason non-finite.
  ASSERT_TRUE(j.contains("exploded_nonfinite"));
  EXPECT_GT(j["exploded_nonfinite"].back().get<double>(), 0.0);
  EXPECT_EQ(j["exploded_nonfinite"].back(), j["exploded"].back());
  EXPECT_EQ(run(args + " --allow-nonfinite").status, 0);
  // A finite run is unaffected.
  EXPECT_EQ(run("simulate wheels --paths 64 --steps 4 --json").status, 0);
}

TEST(CliNumbers, ErrorsFromInsideNameTheInput) {
  // Used to say only "metric: non-finite entry".
  {
    const RunResult r = run("drift robot --param R=1e300", true);
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(lines(r.out), 1) << r.out;
    EXPECT_TRUE(has(r.out, "--param R=1e300")) << r.out;
    EXPECT_TRUE(has(r.out, "point 1")) << r.out;
  }
  // Used to say "horizontal_lift … degenerate" without --t-end.
  {
    const RunResult r = run("simulate robot --paths 8 --steps 4 --t-end 1e300", true);
    EXPECT_NE(r.status, 0);
    EXPECT_TRUE(has(r.out, "--t-end 1e+300") || has(r.out, "--t-end")) << r.out;
  }
}

TEST(CliNumbers, ARepeatedCoordinateStartsANewPoint) {
  // Used to say "coordinate 'psi1' missing" with no word of the rule.
  expect_refused("drift robot --at psi1=1 --at psi2=2 --at psi2=5",
                 {"point 2", "lacks psi1", "a repeated coordinate starts a new point"});
  expect_refused("measure robot --at psi1=1", {"point 1", "lacks psi2"});
}

TEST(CliNumbers, DriftTakesSeveralPointsWithMu0AndBeta) {
  // docs/mechanics.md promised several points; drift used to refuse them.
  // The particle: b depends on the point (the robot's does not).
  const RunResult r = run("drift particle --at x=0 --at y=0.1 --at x=0.5 --at y=0.7 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["points"].size(), 2u);
  EXPECT_EQ(j["points"][1]["at"]["y"], 0.7);
  // The single-point fields stay, for the first point.
  EXPECT_EQ(j["b"], j["points"][0]["b"]);
  EXPECT_EQ(j["at"], j["points"][0]["at"]);
  for (const auto& p : j["points"]) {
    ASSERT_EQ(p["mu0"].size(), 2u);
    ASSERT_EQ(p["beta"].size(), 2u);
    ASSERT_EQ(p["beta_from_divergence"].size(), 2u);
    // lem:b: b = μ0^{-1} β, and β by both routes (e:beta1 = e:beta2).
    for (int i = 0; i < 2; ++i) {
      double mb = 0;
      for (int k = 0; k < 2; ++k) mb += p["mu0"][i][k].get<double>() * p["b"][k].get<double>();
      EXPECT_NEAR(mb, p["beta"][i].get<double>(), 1e-10);
      EXPECT_NEAR(p["beta"][i].get<double>(), p["beta_from_divergence"][i].get<double>(), 1e-8);
    }
  }
  EXPECT_NE(j["points"][0]["b"], j["points"][1]["b"]);
}

TEST(CliNumbers, TextOutputHasFullPrecision) {
  // measure printed log N to 6 significant digits.
  const RunResult r = run("measure particle --at x=0.3 --at y=0.7");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto at = r.out.find("log N at");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
  const std::string value = line.substr(line.rfind(' ') + 1);
  int digits = 0;
  for (char c : value) digits += (c >= '0' && c <= '9');
  EXPECT_GE(digits, 15) << line;
  EXPECT_TRUE(has(line, "x=0.3 y=0.7")) << line;  // inputs echoed as given, not 0.29999…
  const RunResult d = run("drift robot --at psi1=0.3 --at psi2=0.7");
  ASSERT_EQ(d.status, 0);
  const auto b = d.out.find("b[psi1] = ");
  ASSERT_NE(b, std::string::npos) << d.out;
  const std::string bv = d.out.substr(b + 10, d.out.find(' ', b + 10) - b - 10);
  digits = 0;
  for (char c : bv) digits += (c >= '0' && c <= '9');
  EXPECT_GE(digits, 15) << bv;
}
