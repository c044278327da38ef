// The command-line contract: help, one-line usage errors with exit status 2,
// the JSON shape of `verify --list --json`.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_test_util.hpp"

namespace {
using nhdiff_cli_test::lines;
using nhdiff_cli_test::run;
using nhdiff_cli_test::RunResult;
}  // namespace

TEST(Cli, HelpExitsZero) {
  RunResult r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("verify"), std::string::npos);
  EXPECT_EQ(run("verify --help").status, 0);
  EXPECT_EQ(run("report --help").status, 0);
}

TEST(Cli, UnknownSubcommandIsOneLineExit2) {
  RunResult r = run("frobnicate", true);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.out), 1);
  EXPECT_NE(r.out.find("frobnicate"), std::string::npos);
}

TEST(Cli, UnknownOptionIsOneLineExit2) {
  RunResult r = run("verify --bogus-option", true);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.out), 1);
  EXPECT_NE(r.out.find("--bogus-option"), std::string::npos);
}

TEST(Cli, BadValuesExit2) {
  EXPECT_EQ(run("verify --seed notanumber").status, 2);
  EXPECT_EQ(run("verify --filter 'no-such-claim-id-xyz'").status, 2);
  EXPECT_EQ(run("verify --filter '('").status, 2);
}

TEST(Cli, ListJsonHasTheDesignShape) {
  RunResult r = run("verify --list --json");
  ASSERT_EQ(r.status, 0);
  auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["claims"].is_array());
  ASSERT_GE(j["claims"].size(), 50u);
  for (const auto& c : j["claims"]) {
    for (const char* f :
         {"id", "ref", "kind", "verdict", "residual", "tolerance", "stderr", "detail"})
      EXPECT_TRUE(c.contains(f)) << f;
    EXPECT_TRUE(c["residual"].is_null());
    EXPECT_TRUE(c["tolerance"].is_null());
    EXPECT_TRUE(c["stderr"].is_null());
    EXPECT_TRUE(c["verdict"].is_null() || c["verdict"] == "pending");
  }
  for (const char* f : {"confirmed", "corrected", "failed", "pending"})
    EXPECT_TRUE(j["summary"].contains(f)) << f;
}

// verify --system NAME (issue 23 item 4): the general claims run on NAME's
// model (their details name it), the others are listed as not applying with
// a reason, a check outside its hypotheses says so (e:JK on the robot: its
// group is not abelian), and bad uses are one-line errors with exit 2.
TEST(Cli, VerifySystemRunsTheGeneralClaimsOnTheSystem) {
  RunResult r =
      run("verify --system particle --param a=0.8 --quick --json --filter "
          "'^(lem:b|e:beta2|e:JK|e:Z|thm:main)$'");
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["system"], "particle");
  std::map<std::string, nlohmann::json> rows;
  for (const auto& c : j["claims"]) rows[c["id"].get<std::string>()] = c;
  for (const char* id : {"lem:b", "e:beta2", "e:JK"}) {
    EXPECT_EQ(rows[id]["verdict"], "confirmed") << id;
    EXPECT_EQ(rows[id]["applies"], true) << id;
    EXPECT_NE(rows[id]["detail"].get<std::string>().find("1 system (particle)"), std::string::npos)
        << id;
  }
  EXPECT_EQ(rows["e:Z"]["applies"], false);
  EXPECT_TRUE(rows["e:Z"]["verdict"].is_null());
  EXPECT_FALSE(rows["e:Z"]["reason"].get<std::string>().empty());
  // thm:main needs the base T^2; the particle's is R^2.
  EXPECT_EQ(rows["thm:main"]["applies"], false);
  EXPECT_NE(rows["thm:main"]["reason"].get<std::string>().find("T^2"), std::string::npos);
  EXPECT_EQ(j["summary"]["not_applicable"], 2);
  RunResult rob = run("verify --system robot --quick --json --filter '^e:JK$'");
  ASSERT_EQ(rob.status, 0);
  auto jr = nlohmann::json::parse(rob.out);
  EXPECT_EQ(jr["claims"][0]["applies"], false);
  EXPECT_NE(jr["claims"][0]["reason"].get<std::string>().find("is not abelian"), std::string::npos);
  for (const auto& [args, word] : std::vector<std::pair<std::string, std::string>>{
           {"verify --system wheels --quick", "no Chaplygin model"},
           {"verify --param a=1 --quick", "--param is for --system"},
           {"verify --system particle --param nope=1 --quick", "nope"},
           {"verify --system nothing --quick", "nothing"}}) {
    RunResult e = run(args, true);
    EXPECT_EQ(e.status, 2) << args << ": " << e.out;
    EXPECT_NE(e.out.find(word), std::string::npos) << args << ": " << e.out;
    EXPECT_EQ(lines(e.out), 1) << args << ": " << e.out;
  }
}

// `report --figures-only --quick`: the figures' files in OUT/figures (about a
// second), and without gnuplot (NHDIFF_GNUPLOT names no program) the data and
// scripts still, a clear message, no images, exit status 0 (README).
TEST(Cli, ReportFiguresOnlyQuick) {
  const std::string dir = "/tmp/nhdiff_cli_report_" + std::to_string(::getpid());
  auto nonempty = [](const std::string& p) {
    std::FILE* f = std::fopen(p.c_str(), "rb");
    if (!f) return false;
    const bool ok = std::fgetc(f) != EOF;
    std::fclose(f);
    return ok;
  };
  RunResult r = run("report --quick --figures-only --threads 1 --out " + dir, true);
  EXPECT_EQ(r.status, 0) << r.out;
  for (const char* stem : {"fig1_noisy_wheels", "fig3_robot"}) {
    EXPECT_TRUE(nonempty(dir + "/figures/" + stem + ".dat")) << stem;
    EXPECT_TRUE(nonempty(dir + "/figures/" + stem + ".gp")) << stem;
  }
  const std::string dir2 = dir + "_nognuplot";
  r = run("report --quick --figures-only --threads 1 --out " + dir2, true);
  ::setenv("NHDIFF_GNUPLOT", "/nonexistent/gnuplot", 1);
  r = run("report --quick --figures-only --threads 1 --out " + dir2, true);
  ::unsetenv("NHDIFF_GNUPLOT");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("gnuplot not found"), std::string::npos) << r.out;
  EXPECT_TRUE(nonempty(dir2 + "/figures/fig3_robot.dat"));
  EXPECT_FALSE(nonempty(dir2 + "/figures/fig3_robot.png"));  // stale images removed too
  EXPECT_EQ(run("report --figures-only --no-figures --out " + dir, true).status, 2);
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(dir2);
}

// Issue 24 item 1: the report's figure data are written by checked atomic
// rename.  Under a file-size limit (ulimit -f 1: 512 bytes; SIGXFSZ ignored,
// so the write fails with EFBIG) the report fails with a one-line error
// naming the file, the previous .dat stays intact and no temp file is left.
TEST(Cli, ReportFigureWriteFailureKeepsThePreviousData) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("nhdiff_report_full_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "figures");
  const fs::path dat = dir / "figures" / "fig1_noisy_wheels.dat";
  { std::ofstream(dat) << "previous\n"; }
  const RunResult r = nhdiff_cli_test::run_file_size_limited(
      "report --quick --figures-only --threads 1 --out " + dir.string(),
      "NHDIFF_GNUPLOT=/nonexistent");
  const std::string& msg = r.out;
  EXPECT_GT(r.status, 0) << msg;
  EXPECT_NE(msg.find("fig1_noisy_wheels.dat' failed"), std::string::npos) << msg;
  std::string kept;
  { std::getline(std::ifstream(dat), kept); }
  EXPECT_EQ(kept, "previous");
  for (const auto& e : fs::directory_iterator(dir / "figures"))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "left behind: " << e.path();
  fs::remove_all(dir);
}
