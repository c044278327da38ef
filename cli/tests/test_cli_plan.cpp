// `nhdiff plan wheels` (DESIGN.md: plan --json): shape, numbers, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_test_util.hpp"

namespace {
using nhdiff_cli_test::lines;
using nhdiff_cli_test::run;
using nhdiff_cli_test::RunResult;
}  // namespace

TEST(CliPlan, WheelsJsonContractAndNumbers) {
  // A small Monte Carlo (2000 paths, 240 steps) keeps the run near a second.
  RunResult r = run("plan wheels --paths 2000 --steps 240 --seed 3 --json");
  ASSERT_EQ(r.status, 0);
  ASSERT_EQ(lines(r.out), 1);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"system", "params", "controls", "rms_before", "rms_after", "monte_carlo"})
    ASSERT_TRUE(j.contains(k)) << k;
  for (const char* k : {"paths", "rms", "stderr"}) ASSERT_TRUE(j["monte_carlo"].contains(k)) << k;
  EXPECT_EQ(j["system"], "wheels");
  // The system's parameters and the plan-only max_speed with its default.
  for (const char* k : {"rho", "D1", "D2", "R", "c", "max_speed"})
    EXPECT_TRUE(j["params"].contains(k)) << k;
  EXPECT_EQ(j["params"]["max_speed"], 20.0);
  EXPECT_EQ(j["monte_carlo"]["paths"], 2000);
  const auto& c = j["controls"];
  const size_t n = c["t"].size();
  ASSERT_GE(n, 2u);
  for (const char* k : {"u1", "u2", "lambda", "steering"}) {
    ASSERT_EQ(c[k].size(), n) << k;
    for (const auto& v : c[k]) ASSERT_TRUE(v.is_number()) << k;  // NaN would dump as null
  }
  for (const char* k : {"u1", "u2"})
    for (const auto& v : c[k]) EXPECT_LE(std::abs(v.get<double>()), 20.0) << k;
  const double before = j["rms_before"], after = j["rms_after"];
  const double mc = j["monte_carlo"]["rms"], se = j["monte_carlo"]["stderr"];
  EXPECT_TRUE(std::isfinite(before) && std::isfinite(after) && std::isfinite(mc) && se > 0);
  // The planned control beats the paper's by far more than the MC error
  // (≈ 0.25 against a standard error ≈ 0.01 at 2000 paths).
  EXPECT_GT(before - mc, 5 * se);
  EXPECT_LT(after, before);
  // A looser bound costs less (reported for the cost of the bound).
  EXPECT_EQ(j["max_speed_loose"], 40.0);
  EXPECT_LT(j["rms_after_loose"].get<double>(), before);
}

TEST(CliPlan, SystemsListsThePlanOnlyParameter) {
  RunResult r = run("systems --json");
  ASSERT_EQ(r.status, 0);
  // The document outlives the loop (a range over a member of the temporary
  // parse() result would read freed memory: AddressSanitizer found it).
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  for (const auto& s : doc["systems"]) {
    ASSERT_TRUE(s.contains("plan_params")) << s["name"];
    if (s["name"] == "wheels") {
      ASSERT_EQ(s["plan_params"].size(), 1u);
      EXPECT_EQ(s["plan_params"][0]["name"], "max_speed");
      EXPECT_EQ(s["plan_params"][0]["default"], 20.0);
    } else {
      EXPECT_TRUE(s["plan_params"].empty()) << s["name"];
    }
  }
}

TEST(CliPlan, HumanReadableOutput) {
  RunResult r = run("plan wheels --paths 200 --steps 60 --param max_speed=15");
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("max_speed = 15"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RMS"), std::string::npos);
}

TEST(CliPlan, BadInputIsOneLineNamingTheParameter) {
  struct Case {
    const char* args;
    const char* names;
  } cases[] = {{"plan wheels --param max_speed=-2", "max_speed"},
               {"plan wheels --param max_speed=abc", "max_speed"},
               {"plan wheels --param R=0", "R"},
               {"plan wheels --param speed=3", "speed"},
               {"plan wheels --paths 0", "--paths"},
               {"plan no_such_system", "no_such_system"}};
  for (const auto& k : cases) {
    RunResult r = run(k.args, true);
    EXPECT_EQ(r.status, 2) << k.args;
    EXPECT_EQ(lines(r.out), 1) << k.args << ": " << r.out;
    EXPECT_NE(r.out.find(k.names), std::string::npos) << k.args << ": " << r.out;
  }
  // simulate does not take the plan-only parameter.
  RunResult r = run("simulate wheels --param max_speed=3 --paths 2 --steps 1", true);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("max_speed"), std::string::npos) << r.out;
}
