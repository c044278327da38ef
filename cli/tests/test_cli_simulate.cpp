// `nhdiff simulate` on every system with a stochastic model, `--start`, and
// the capabilities of `systems --json` (DESIGN.md, second wave).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_test_util.hpp"

namespace {
using nhdiff_cli_test::lines;
using nhdiff_cli_test::run;
using nhdiff_cli_test::RunResult;
nlohmann::json systems_json() {
  RunResult r = run("systems --json");
  EXPECT_EQ(r.status, 0);
  return nlohmann::json::parse(r.out);
}
nlohmann::json system_entry(const std::string& name) {
  const nlohmann::json all = systems_json();  // keep alive across the loop
  for (const auto& s : all["systems"])
    if (s["name"] == name) return s;
  ADD_FAILURE() << "no system " << name;
  return {};
}
bool has(const nlohmann::json& arr, const std::string& v) {
  for (const auto& x : arr)
    if (x == v) return true;
  return false;
}
}  // namespace

TEST(CliSimulate, ChaplyginSystemsShapesAndFiniteValues) {
  for (const char* sys : {"robot", "rolling_disk", "random_chaplygin"}) {
    const nlohmann::json entry = system_entry(sys);
    RunResult r = run(std::string("simulate ") + sys +
                      " --paths 300 --steps 20 --t-end 0.5 --times 0.25,0.5 --json");
    ASSERT_EQ(r.status, 0) << sys;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["system"], sys);
    // All Q coordinates (base and fibre), named as `systems` names them.
    ASSERT_EQ(j["coords"], entry["coords"]) << sys;
    const size_t n = entry["coords"].size();
    ASSERT_EQ(j["mean"].size(), 2u);
    ASSERT_EQ(j["stderr"].size(), 2u);
    for (int i = 0; i < 2; ++i) {
      ASSERT_EQ(j["mean"][i].size(), n);
      ASSERT_EQ(j["stderr"][i].size(), n);
      for (size_t c = 0; c < n; ++c) {
        ASSERT_TRUE(j["mean"][i][c].is_number()) << sys;  // NaN would dump as null
        EXPECT_TRUE(std::isfinite(j["mean"][i][c].get<double>())) << sys;
        EXPECT_TRUE(std::isfinite(j["stderr"][i][c].get<double>())) << sys;
        EXPECT_GT(j["stderr"][i][c].get<double>(), 0.0)
            << sys << " " << c;  // every coordinate moves
      }
    }
    // Default start: q0 = 0, echoed under every coordinate name.
    ASSERT_TRUE(j["start"].is_object());
    EXPECT_EQ(j["start"].size(), n);
    for (const auto& c : entry["coords"]) EXPECT_EQ(j["start"][c.get<std::string>()], 0.0) << sys;
    EXPECT_EQ(j["exploded"][1], 0.0) << sys;
  }
}

TEST(CliSimulate, RobotContractRunWorks) {
  // The run named in issue #10.
  RunResult r = run("simulate robot --paths 2000 --steps 100 --t-end 1 --json");
  ASSERT_EQ(r.status, 0);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["paths"], 2000);
  EXPECT_EQ(j["coords"].size(), 5u);
  EXPECT_EQ(j["mean"].size(), 1u);
}

TEST(CliSimulate, ResultsDoNotDependOnThreads) {
  for (const char* sys : {"robot", "random_chaplygin"}) {
    const std::string base = std::string("simulate ") + sys +
                             " --paths 500 --steps 10 --t-end 0.4 --seed 9 --json --threads ";
    RunResult a = run(base + "1"), b = run(base + "3");
    ASSERT_EQ(a.status, 0);
    ASSERT_EQ(b.status, 0);
    auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
    // Bitwise: the JSON numbers are printed round-trip exact.
    EXPECT_EQ(ja["mean"].dump(), jb["mean"].dump()) << sys;
    EXPECT_EQ(ja["stderr"].dump(), jb["stderr"].dump()) << sys;
  }
}

TEST(CliSimulate, StartSetsNamedCoordinatesAndEchoes) {
  RunResult r = run(
      "simulate robot --start x=1.5 --start theta=0.3 --paths 200 --steps 5 --t-end 0.01 --json");
  ASSERT_EQ(r.status, 0);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["start"]["x"], 1.5);
  EXPECT_EQ(j["start"]["theta"], 0.3);
  EXPECT_EQ(j["start"]["psi1"], 0.0);
  EXPECT_EQ(j["start"]["y"], 0.0);
  // At t = 0.01 the mean is the start up to O(√t/√paths + t): well within 0.05.
  EXPECT_NEAR(j["mean"][0][2].get<double>(), 1.5, 0.05);
  EXPECT_NEAR(j["mean"][0][4].get<double>(), 0.3, 0.05);

  // Several values in one --start work too.
  r = run("simulate rolling_disk --start theta=1 phi=2 --paths 10 --steps 2 --json");
  ASSERT_EQ(r.status, 0);
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["start"]["theta"], 1.0);
  EXPECT_EQ(j["start"]["phi"], 2.0);

  // wheels: the default start (0, 0, rho, 0, pi/2) is echoed, and overridable.
  r = run("simulate wheels --start x=2 --paths 10 --steps 4 --t-end 0.1 --json");
  ASSERT_EQ(r.status, 0);
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["start"]["x"], 2.0);
  EXPECT_NEAR(j["start"]["theta"].get<double>(), M_PI / 2, 1e-15);
  // ... on its compiled batch kernels (euler-maruyama too, on the converted
  // drift); --engine ensemble takes the type-erased engine, and --engine
  // batch is refused, with the reason, for a system without kernels.
  EXPECT_EQ(j["engine"], "batch");
  r = run("simulate wheels --paths 10 --steps 4 --t-end 0.1 --engine ensemble --json");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["engine"], "ensemble");
  r = run("simulate wheels --paths 10 --steps 4 --scheme euler-maruyama --engine batch --json");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["engine"], "batch");
  r = run("simulate sphere --paths 10 --steps 4 --engine batch --json", true);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("has no batch kernels"), std::string::npos) << r.out;

  // sphere: x y z are aliases of the parameters x0 y0 z0.
  r = run("simulate sphere --start x=0.6 z=0.8 --paths 10 --steps 4 --t-end 0.1 --json");
  ASSERT_EQ(r.status, 0);
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["start"]["x"], 0.6);
  EXPECT_EQ(j["start"]["y"], 0.0);
  EXPECT_EQ(j["start"]["z"], 0.8);
  RunResult rp =
      run("simulate sphere --param x0=0.6 --param z0=0.8 --paths 10 --steps 4 --t-end 0.1 --json");
  ASSERT_EQ(rp.status, 0);
  EXPECT_EQ(nlohmann::json::parse(rp.out)["mean"], j["mean"]);
}

TEST(CliSimulate, StartErrorsAreOneLineExit2) {
  struct Case {
    const char* args;
    const char* must_name;
  };
  for (const Case& c :
       {Case{"simulate robot --start foo=1", "foo"}, Case{"simulate robot --start x=abc", "abc"},
        Case{"simulate robot --start x", "--start"},
        Case{"simulate robot --start x=1 x=2", "twice"},
        Case{"simulate robot --start x=nan", "finite"}, Case{"simulate sphere --start w=1", "w"},
        Case{"simulate sphere --start x=1", "unit"},
        Case{"simulate snakeboard --start phi=1.5707963267948966", "phi"},
        Case{"simulate snakeboard --param delta=2", "delta"}}) {
    RunResult r = run(std::string(c.args) + " --paths 2 --steps 1", true);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(lines(r.out), 1) << c.args << ": " << r.out;
    EXPECT_NE(r.out.find(c.must_name), std::string::npos) << c.args << ": " << r.out;
  }
}

TEST(CliSimulate, ChaplyginBallOnTheGroup) {
  // q = (0.8, 0.6, 0, 0): rotation about e1 by θ with sinθ = 0.96,
  // cosθ = 0.28, so γ = Rᵀe3 = (0, 0.96, 0.28).
  RunResult r = run(
      "simulate chaplygin_ball --start w=0.8 x=0.6 a=1 --paths 200 --steps 10 --t-end 0.01 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scheme"], "rkmk");
  EXPECT_EQ(j["coords"], nlohmann::json::parse(R"(["gamma1","gamma2","gamma3","a","b"])"));
  EXPECT_EQ(j["start"].size(), 6u);
  EXPECT_NEAR(j["start"]["w"].get<double>(), 0.8, 1e-15);
  EXPECT_NEAR(j["start"]["x"].get<double>(), 0.6, 1e-15);
  EXPECT_EQ(j["start"]["y"], 0.0);
  EXPECT_EQ(j["start"]["a"], 1.0);
  EXPECT_EQ(j["start"]["b"], 0.0);
  // At t = 0.01 the mean is the start up to O(√t/√paths + t) (≲ 0.02).
  const double expect[5] = {0.0, 0.96, 0.28, 1.0, 0.0};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(j["mean"][0][i].get<double>(), expect[i], 0.05) << i;
  // lie-euler runs too; embedding schemes and bad starts are one-line errors.
  EXPECT_EQ(run("simulate chaplygin_ball --scheme lie-euler --paths 2 --steps 2 --json").status, 0);
  struct Case {
    const char* cmd;
    const char* needle;
  };
  for (const Case& c :
       {Case{"simulate chaplygin_ball --scheme euler-heun --paths 2 --steps 1", "Lie group"},
        Case{"simulate chaplygin_ball --scheme milstein --paths 2 --steps 1", "Lie group"},
        Case{"simulate chaplygin_ball --start w=2 --paths 2 --steps 1", "unit"},
        Case{"simulate chaplygin_ball --start w=0 --paths 2 --steps 1", "unit"},
        Case{"simulate chaplygin_ball --start phi1=0 --paths 2 --steps 1", "phi1"}}) {
    r = run(c.cmd, true);
    EXPECT_EQ(r.status, 2) << c.cmd;
    EXPECT_EQ(lines(r.out), 1) << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << r.out;
  }
}

TEST(CliSimulate, UnknownSystemIsOneLine) {
  RunResult r = run("simulate no_such_system", true);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.out), 1);
  EXPECT_NE(r.out.find("no_such_system"), std::string::npos);
}

TEST(CliSimulate, CapabilitiesFollowWhatTheSystemProvides) {
  const nlohmann::json sys = systems_json()["systems"];
  ASSERT_GE(sys.size(), 7u);
  for (const auto& s : sys) {
    ASSERT_TRUE(s.contains("capabilities")) << s["name"];
    const auto& cap = s["capabilities"];
    for (const auto& c : cap)
      EXPECT_TRUE(c == "drift" || c == "measure" || c == "simulate" || c == "plan") << c;
    // Consistent with the older boolean fields and with what simulate does.
    EXPECT_EQ(has(cap, "drift"), s["drift"].get<bool>()) << s["name"];
    EXPECT_EQ(has(cap, "measure"), s["measure"].get<bool>()) << s["name"];
    const std::string name = s["name"];
    RunResult r = run("simulate " + name + " --paths 2 --steps 1 --t-end 0.01 --json");
    EXPECT_EQ(r.status == 0, has(cap, "simulate")) << name << " exit " << r.status;
    // plan refuses every system without a plan hook (one line, exit 2);
    // wheels' plan is run by test_cli_plan.cpp.
    if (!has(cap, "plan")) {
      r = run("plan " + name + " --json", true);
      EXPECT_EQ(r.status, 2) << name;
      EXPECT_EQ(lines(r.out), 1) << r.out;
      EXPECT_NE(r.out.find("no planning model"), std::string::npos) << r.out;
    }
  }
  EXPECT_EQ(system_entry("robot")["capabilities"],
            nlohmann::json::parse(R"(["drift","measure","simulate"])"));
  EXPECT_EQ(system_entry("wheels")["capabilities"],
            nlohmann::json::parse(R"(["simulate","plan"])"));
  EXPECT_EQ(system_entry("chaplygin_ball")["capabilities"],
            nlohmann::json::parse(R"(["drift","measure","simulate"])"));
}

// Nothing lost, nothing silent (issue #24 item 1): a result that cannot be
// written is a one-line error with a non-zero exit, never a success.
//   - --out on a full device: exit 2 naming the path, and no checkpoint
//     files beside a device;
//   - --out '': exit 2;
//   - stdout on a full device (systems, simulate --json): exit 1;
//   - a file-size limit (ulimit -f, EFBIG) while writing --out: exit ≠ 0
//     and the previous file intact, no temp file left.
TEST(CliSimulate, FailedWritesAreErrorsAndLeaveThePreviousFile) {
  using nhdiff_cli_test::run;
  auto full = run("simulate robot --paths 10 --steps 10 --out /dev/full", true);
  EXPECT_EQ(full.status, 2) << full.out;
  EXPECT_NE(full.out.find("writing '/dev/full' failed"), std::string::npos) << full.out;
  EXPECT_FALSE(std::filesystem::exists("/dev/full.ckpt"));
  auto empty = run("simulate robot --paths 10 --steps 10 --out ''", true);
  EXPECT_EQ(empty.status, 2) << empty.out;
  EXPECT_NE(empty.out.find("--out: the path is empty"), std::string::npos) << empty.out;
  EXPECT_EQ(run("systems > /dev/full").status, 1);
  EXPECT_EQ(run("simulate robot --paths 10 --steps 10 --json > /dev/full").status, 1);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "nhdiff_write_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "r.json").string();
  { std::ofstream(out) << "previous\n"; }
  // 512 bytes: less than the checkpoint and the result.
  const auto r = nhdiff_cli_test::run_file_size_limited(
      "simulate wheels --paths 100 --steps 10 --times 1,2,3,4 --out " + out);
  const std::string& msg = r.out;
  EXPECT_GT(r.status, 0) << msg;
  EXPECT_NE(msg.find("failed"), std::string::npos) << msg;
  std::string kept;
  { std::getline(std::ifstream(out), kept); }
  EXPECT_EQ(kept, "previous");
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();
  std::filesystem::remove_all(dir);
}
