// Checkpointed and resumed ensembles (EnsembleOptions::checkpoint/resume):
// a run interrupted at any block and resumed ends with bitwise the numbers
// of an uninterrupted run, for any thread count; a checkpoint made with
// other arguments is refused; checkpoints are written by atomic rename,
// carry a checksum (an edited or truncated file is refused), and a run
// holds a lock on its checkpoint (a second run on it is refused).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "nhdiff/stochastic/ensemble.hpp"
#include "test_systems.hpp"

using namespace nhdiff;
using namespace nhdiff::stochastic;

namespace {
bool bitwise_equal(const MatX& a, const MatX& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}
void expect_same(const EnsembleResult& a, const EnsembleResult& b) {
  EXPECT_TRUE(bitwise_equal(a.mean, b.mean));
  EXPECT_TRUE(bitwise_equal(a.stderr_, b.stderr_));
  ASSERT_EQ(a.cov.size(), b.cov.size());
  for (std::size_t i = 0; i < a.cov.size(); ++i) EXPECT_TRUE(bitwise_equal(a.cov[i], b.cov[i]));
  EXPECT_EQ(a.survivors, b.survivors);
}
EnsembleOptions options() {
  EnsembleOptions o;
  o.paths = 3001;  // 3001 / 16 → 188 blocks, the last one short
  o.steps = 20;
  o.t_end = 1.0;
  o.times = {0.5, 1.0};
  o.seed = 11;
  o.batch = 16;
  return o;
}
/// The system, scheme and start every test here runs.
struct Trig2Run {
  System sys = erase(test_systems::trig2(), "trig2");
  std::unique_ptr<Scheme> heun = make_scheme("euler-heun");
  VecX x0 = (VecX(2) << 0.4, -0.2).finished();
};
std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("nhdiff_ckpt_test_" + name)).string();
}
}  // namespace

TEST(Checkpoint, CheckpointingDoesNotChangeTheNumbers) {
  const Trig2Run run;
  const System& sys = run.sys;
  const Scheme* heun = run.heun.get();
  const VecX& x0 = run.x0;
  EnsembleOptions o = options();
  const EnsembleResult plain = run_ensemble(sys, *heun, x0, o);
  const std::string f = temp_file("plain");
  std::remove(f.c_str());
  o.checkpoint = f;
  o.checkpoint_key = "trig2 test";
  o.checkpoint_group = 7;
  o.threads = 2;
  const EnsembleResult ck = run_ensemble(sys, *heun, x0, o);
  expect_same(plain, ck);
  EXPECT_TRUE(std::filesystem::exists(f));
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(f).parent_path()))
    EXPECT_NE(e.path().string().rfind(f + ".tmp", 0), 0u)
        << "written by rename, no temp left: " << e.path();
  // Resuming a finished run runs nothing and gives the same numbers.
  o.resume = true;
  expect_same(plain, run_ensemble(sys, *heun, x0, o));
  std::remove(f.c_str());
}

TEST(Checkpoint, InterruptedRunResumesToTheSameNumbers) {
  // The interruption is deterministic: a copy of the system whose drift
  // fails after a given number of calls (a run that dies mid-way keeps its
  // finished blocks in the checkpoint, as a killed one keeps the last
  // group).  The resume runs the intact system.
  const Trig2Run run;
  const System& sys = run.sys;
  const Scheme* heun = run.heun.get();
  const VecX& x0 = run.x0;
  EnsembleOptions o = options();
  const EnsembleResult plain = run_ensemble(sys, *heun, x0, o);
  // Euler–Heun calls the drift twice per step: 2 × 20 × 16 calls per block.
  const long per_block = 2L * 20 * 16;
  for (int threads : {1, 2}) {
    for (long cut_block : {0L, 9L, 130L}) {
      const std::string f =
          temp_file("cut" + std::to_string(threads) + "_" + std::to_string(cut_block));
      std::remove(f.c_str());
      System dying = sys;
      auto calls = std::make_shared<std::atomic<long>>(0);
      const long limit = cut_block * per_block + per_block / 2;
      dying.drift = [inner = sys.drift, calls, limit](double t, const VecX& x, VecX& out) {
        if (calls->fetch_add(1) >= limit) throw std::runtime_error("drift gave up");
        inner(t, x, out);
      };
      EnsembleOptions c = o;
      c.checkpoint = f;
      c.checkpoint_key = "trig2 test";
      c.checkpoint_group = 5;
      c.threads = threads;
      EXPECT_THROW((void)run_ensemble(dying, *heun, x0, c), std::runtime_error);
      ASSERT_TRUE(std::filesystem::exists(f));
      // Resume with the intact system and another thread count.
      EnsembleOptions r = c;
      r.resume = true;
      r.threads = 3 - threads;
      const EnsembleResult res = run_ensemble(sys, *heun, x0, r);
      expect_same(plain, res);
      std::remove(f.c_str());
    }
  }
}

TEST(Checkpoint, CancelledRunKeepsItsBlocks) {
  // Cancellation (Ctrl-C from the command line) also leaves a checkpoint.
  const Trig2Run run;
  const System& sys = run.sys;
  const Scheme* heun = run.heun.get();
  const VecX& x0 = run.x0;
  EnsembleOptions o = options();
  const std::string f = temp_file("cancel");
  std::remove(f.c_str());
  EnsembleOptions c = o;
  c.checkpoint = f;
  c.checkpoint_key = "trig2 test";
  c.cancel = [] { return true; };
  try {
    (void)run_ensemble(sys, *heun, x0, c);
  } catch (const Cancelled&) {
  }
  ASSERT_TRUE(std::filesystem::exists(f));
  EnsembleOptions r = c;
  r.cancel = nullptr;
  r.resume = true;
  expect_same(run_ensemble(sys, *heun, x0, o), run_ensemble(sys, *heun, x0, r));
  std::remove(f.c_str());
}

TEST(Checkpoint, ResumeRefusesAnotherRunsCheckpoint) {
  const Trig2Run run;
  const System& sys = run.sys;
  const Scheme* heun = run.heun.get();
  const VecX& x0 = run.x0;
  EnsembleOptions o = options();
  const std::string f = temp_file("other");
  std::remove(f.c_str());
  o.checkpoint = f;
  o.checkpoint_key = "seed 11";
  (void)run_ensemble(sys, *heun, x0, o);
  EnsembleOptions r = o;
  r.resume = true;
  r.checkpoint_key = "seed 12";
  try {
    (void)run_ensemble(sys, *heun, x0, r);
    FAIL() << "resumed from another run's checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other arguments"), std::string::npos) << e.what();
  }
  // Another number of paths (blocks): refused too, even with the same key.
  r.checkpoint_key = "seed 11";
  r.paths = 5000;
  EXPECT_THROW((void)run_ensemble(sys, *heun, x0, r), InputError);
  // A corrupted file: refused with the file named.
  {
    std::ofstream bad(f, std::ios::trunc);
    bad << "not a checkpoint\n";
  }
  r.paths = o.paths;
  try {
    (void)run_ensemble(sys, *heun, x0, r);
    FAIL() << "read a corrupted checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
  std::remove(f.c_str());
  // record_paths cannot be checkpointed.
  EnsembleOptions k = o;
  k.record_paths = 3;
  EXPECT_THROW((void)run_ensemble(sys, *heun, x0, k), InputError);
}

TEST(Parts, SplitOverProcessesMergesToTheSameNumbers) {
  // What `mpirun -np K` does, in one process: parts 1..K−1 run their
  // blocks and hand over their nodes; part 0 receives all and reports.
  const Trig2Run run;
  const System& sys = run.sys;
  const Scheme* heun = run.heun.get();
  const VecX& x0 = run.x0;
  EnsembleOptions o = options();
  const EnsembleResult one = run_ensemble(sys, *heun, x0, o);
  for (int K : {2, 3, 7}) {
    std::vector<std::string> blobs(K);
    for (int part = K - 1; part >= 0; --part) {
      EnsembleOptions p = o;
      p.parts = K;
      p.part = part;
      p.threads = 1 + part % 2;
      p.gather = [&, part](const std::string& mine) {
        blobs[part] = mine;
        return part == 0 ? blobs : std::vector<std::string>{};
      };
      const EnsembleResult r = run_ensemble(sys, *heun, x0, p);
      if (part == 0) {
        expect_same(one, r);
      } else {
        EXPECT_EQ(r.paths, 0) << "a non-reporting part returns no statistics";
      }
    }
  }
  EnsembleOptions bad = o;
  bad.parts = 2;
  bad.part = 2;
  EXPECT_THROW((void)run_ensemble(sys, *heun, x0, bad), InputError);
  bad.part = 1;  // no gather
  EXPECT_THROW((void)run_ensemble(sys, *heun, x0, bad), InputError);
}

// Integrity and ownership: a checkpoint whose contents were changed after
// it was written (one digit of a count), a truncated one, and one of the
// old format are refused with the reason; while another holder has the
// lock on FILE.lock a run on FILE is refused at start, and once the lock
// is released (as the kernel does for a killed run) the run proceeds.
TEST(Checkpoint, EditedTruncatedAndLockedCheckpointsAreRefused) {
  const Trig2Run run;
  EnsembleOptions o = options();
  const std::string f = temp_file("integrity");
  std::remove(f.c_str());
  o.checkpoint = f;
  o.checkpoint_key = "trig2 integrity";
  const EnsembleResult plain = run_ensemble(run.sys, *run.heun, run.x0, o);
  std::string text;
  {
    std::ifstream in(f);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_NE(text.find("\ncrc32 "), std::string::npos);
  auto refused_with = [&](const std::string& contents, const std::string& why) {
    {
      std::ofstream out(f, std::ios::trunc);
      out << contents;
    }
    EnsembleOptions r = o;
    r.resume = true;
    try {
      (void)run_ensemble(run.sys, *run.heun, run.x0, r);
      ADD_FAILURE() << "accepted a checkpoint that should be refused for: " << why;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << why << ": " << e.what();
    }
  };
  // One digit of the first node's first count line, changed.
  std::string edited = text;
  const std::size_t node = edited.find("\nnode ");
  ASSERT_NE(node, std::string::npos);
  const std::size_t line = edited.find('\n', node + 1) + 1;
  ASSERT_TRUE(edited[line] >= '0' && edited[line] <= '9');
  edited[line] = edited[line] == '9' ? '8' : static_cast<char>(edited[line] + 1);
  refused_with(edited, "is corrupt");
  refused_with(text.substr(0, text.size() / 2), "is truncated");
  std::string v1 = text;
  v1.replace(v1.find(" 2\n"), 3, " 1\n");
  refused_with(v1, "format 1");
  // The intact file still resumes to the same numbers.
  {
    std::ofstream out(f, std::ios::trunc);
    out << text;
  }
  EnsembleOptions r = o;
  r.resume = true;
  expect_same(plain, run_ensemble(run.sys, *run.heun, run.x0, r));
  // Another holder of the lock: refused at start, without touching the file.
  const int fd = ::open((f + ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  try {
    (void)run_ensemble(run.sys, *run.heun, run.x0, r);
    ADD_FAILURE() << "a second run on a locked checkpoint was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is in use by another run"), std::string::npos)
        << e.what();
  }
  ::close(fd);  // what the kernel does when the holder dies
  expect_same(plain, run_ensemble(run.sys, *run.heun, run.x0, r));
  std::remove(f.c_str());
  std::remove((f + ".lock").c_str());
}
