// The command-line contract: help, one-line usage errors with exit status 2,
// the JSON shape of `verify --list --json`.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {
struct RunResult {
  int status;
  std::string out;
};
RunResult run(const std::string& args, bool merge_stderr = false) {
  std::string cmd = std::string(NHDIFF_BINARY) + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}
int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}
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
    for (const char* f : {"id", "ref", "kind", "verdict", "residual", "tolerance", "stderr", "detail"})
      EXPECT_TRUE(c.contains(f)) << f;
    EXPECT_TRUE(c["residual"].is_null());
    EXPECT_TRUE(c["tolerance"].is_null());
    EXPECT_TRUE(c["stderr"].is_null());
    EXPECT_TRUE(c["verdict"].is_null() || c["verdict"] == "pending");
  }
  for (const char* f : {"confirmed", "corrected", "failed", "pending"})
    EXPECT_TRUE(j["summary"].contains(f)) << f;
}
