// nhdiff::cli::run with a program's own systems (cli/run.hpp): extra entries
// join the built-in ones for that run only, capabilities follow the hooks,
// and a name that is already taken is a usage error.
#include <gtest/gtest.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "nhdiff/cli/run.hpp"

namespace {

struct Captured {
  int status = 0;
  std::string out, err;
};

Captured call(std::vector<std::string> args, std::vector<nhdiff::mechanics::SystemInfo> extra) {
  args.insert(args.begin(), "nhdiff_test");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  auto* old_out = std::cout.rdbuf(out.rdbuf());
  auto* old_err = std::cerr.rdbuf(err.rdbuf());
  Captured c;
  c.status = nhdiff::cli::run(static_cast<int>(argv.size()), argv.data(), std::move(extra));
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  c.out = out.str();
  c.err = err.str();
  return c;
}

nhdiff::mechanics::SystemInfo toy(const std::string& name) {
  nhdiff::mechanics::SystemInfo s;
  s.name = name;
  s.description = "test entry";
  s.coords = {"u", "v"};
  s.base_coords = {"u"};
  s.at_coords = {"u"};
  s.drift = [](const nhdiff::mechanics::ParamMap&, const nhdiff::mechanics::ParamMap& at) {
    nhdiff::mechanics::DriftResult d;
    d.coords = {"u"};
    d.b = nhdiff::VecX::Constant(1, 2.0 * at.at("u"));
    d.b_from_beta = d.b;
    return d;
  };
  return s;
}

const nlohmann::json* entry(const nlohmann::json& systems, const std::string& name) {
  for (const auto& s : systems["systems"])
    if (s["name"] == name) return &s;
  return nullptr;
}

}  // namespace

TEST(CliRun, ExtraSystemIsListedWithTheCapabilitiesOfItsHooks) {
  Captured c = call({"systems", "--json"}, {toy("toy")});
  ASSERT_EQ(c.status, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  const auto* t = entry(j, "toy");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ((*t)["capabilities"], nlohmann::json::array({"drift"}));
  EXPECT_NE(entry(j, "robot"), nullptr);  // the built-in ones stay
  // The entry belongs to that run only.
  Captured plain = call({"systems", "--json"}, {});
  ASSERT_EQ(plain.status, 0);
  EXPECT_EQ(entry(nlohmann::json::parse(plain.out), "toy"), nullptr);
}

TEST(CliRun, ExtraSystemRunsThroughItsHooks) {
  Captured c = call({"drift", "toy", "--at", "u=1.5", "--json"}, {toy("toy")});
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(c.out)["b"][0].get<double>(), 3.0);
  // No measure / simulate hook: a one-line usage error naming the system.
  for (const char* cmd : {"measure", "simulate"}) {
    Captured m = call({cmd, "toy"}, {toy("toy")});
    EXPECT_EQ(m.status, 2) << cmd;
    EXPECT_NE(m.err.find("toy"), std::string::npos) << m.err;
  }
}

TEST(CliRun, TakenNameIsAUsageError) {
  Captured c = call({"systems"}, {toy("robot")});
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.err.find("'robot'"), std::string::npos) << c.err;
  EXPECT_EQ(call({"systems"}, {toy("toy"), toy("toy")}).status, 2);
}

// Issue 23 item 3: --help in a cli::run program lists that program's systems
// with their parameters, defaults and default t_end, marks its own ones as
// such and never calls them built-in.
TEST(CliRun, HelpListsThisProgramsSystems) {
  for (const char* cmd : {"simulate", "drift", "systems"}) {
    Captured c = call({cmd, "--help"}, {toy("toy")});
    ASSERT_EQ(c.status, 0) << c.err;
    EXPECT_NE(c.out.find("toy (this program's own): test entry"), std::string::npos) << c.out;
    EXPECT_EQ(c.out.find("built-in"), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("wheels: "), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("simulate t_end default"), std::string::npos) << c.out;
  }
  Captured top = call({"--help"}, {toy("toy")});
  EXPECT_NE(top.out.find("toy (this program's own)"), std::string::npos) << top.out;
  // The plain program marks nothing as its own.
  Captured plain = call({"simulate", "--help"}, {});
  EXPECT_EQ(plain.out.find("this program's own"), std::string::npos);
}
