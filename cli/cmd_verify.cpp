// nhdiff verify — run the claim checks and print the verdict table.
#include <nlohmann/json.hpp>

#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "nhdiff/geometry/numbers.hpp"
#include "nhdiff/mechanics/chaplygin_model.hpp"
#include "nhdiff/stochastic/ensemble.hpp"
#include "nhdiff/verify/registry.hpp"

namespace nhdiff::cli {
namespace {

struct VerifyOptions {
  std::string filter;
  bool list = false;
  bool quick = false;
  bool json = false;
  bool ctest = false;
  int jobs = 0;  ///< claims run at once; ≤ 0: hardware concurrency
  std::uint64_t seed = 20260101;
  std::string system;               ///< --system NAME: the general claims on NAME
  std::vector<std::string> params;  ///< --param k=v for --system
};

nlohmann::json number_or_null(double x) {
  if (std::isfinite(x)) return x;
  return nullptr;
}

/// Regex matching exactly `id` (for ctest's per-claim filter).
std::string exact_regex(const std::string& id) {
  std::string out = "^";
  for (char ch : id) {
    if (std::string("\\^$.|?*+()[]{}").find(ch) != std::string::npos) out += '\\';
    out += ch;
  }
  return out + "$";
}

std::string fmt_num(double x) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream os;
  os << std::setprecision(3) << std::scientific << x;
  return os.str();
}

std::string clip(const std::string& s, size_t n) {
  // Clip on a UTF-8 character boundary.
  if (s.size() <= n) return s;
  size_t k = n;
  while (k > 0 && (static_cast<unsigned char>(s[k]) & 0xC0) == 0x80) --k;
  return s.substr(0, k) + "…";
}

int run_verify(const VerifyOptions& o) {
  using namespace nhdiff::verify;
  const Registry& reg = Registry::instance();
  std::regex re;
  try {
    re = std::regex(o.filter.empty() ? std::string(".*") : o.filter);
  } catch (const std::regex_error& e) {
    return usage_error("verify: --filter '" + o.filter + "' is not a valid regular expression");
  }
  std::vector<const Claim*> selected;
  for (const auto& c : reg.claims())
    if (o.filter.empty() || std::regex_search(c.id, re)) selected.push_back(&c);
  if (!o.filter.empty() && selected.empty())
    return usage_error("verify: --filter '" + o.filter + "' matches no claim id");

  // --system NAME: the general claims run on NAME's Chaplygin model at the
  // given parameters (issue 23 item 4); the others are listed as not
  // applying, with the reason.
  std::unique_ptr<SystemUnderTest> sut;
  if (!o.system.empty()) {
    if (o.list) return usage_error("verify: --system and --list cannot be combined");
    const mechanics::SystemInfo& info = registry().at(o.system);
    SystemModelSource src{o.system, nullptr, info.base_topology.periods, info.base_topology.box};
    if (info.model) src.model = info.model(mechanics::resolve_params(info, o.params));
    if (info.nh_model) src.nh_model = info.nh_model(mechanics::resolve_params(info, o.params));
    sut = std::make_unique<SystemUnderTest>(system_under_test(src));
  } else if (!o.params.empty()) {
    return usage_error("verify: --param is for --system NAME");
  }
  // Why a claim is not run on the system under test (empty: it is run).
  auto not_run_reason = [&](const Claim& c) -> std::string {
    return sut ? not_run_on_system_reason(c) : std::string();
  };

  if (o.ctest) {  // machine list for cmake/discover_claims.cmake.in
    for (const Claim* c : selected)
      if (c->check) std::cout << c->id << '\t' << exact_regex(c->id) << '\n';
    return 0;
  }

  nlohmann::json out;
  out["claims"] = nlohmann::json::array();
  int counts[4] = {0, 0, 0, 0};
  int not_applicable = 0;
  const bool tty = !o.json && isatty(STDOUT_FILENO);
  if (!o.json) {
    std::cout << std::left << std::setw(28) << "id" << std::setw(30) << "reference" << std::setw(12)
              << "kind" << std::setw(11) << "residual" << std::setw(11) << "tolerance"
              << std::setw(11) << "stderr"
              << "verdict\n";
    std::cout.flush();
  }
  // Claims run on `jobs` worker threads, taken in catalogue order; rows are
  // printed in that order as soon as a claim and all before it are done.
  // Each claim's numbers do not depend on this (its seed derives from the
  // global seed and its id; ensembles are thread-count independent; the
  // NaN accounting of verify/aggregate.hpp is per thread).
  const std::size_t n_sel = selected.size();
  std::vector<Result> results(n_sel);
  std::vector<double> seconds(n_sel, 0.0);
  std::vector<char> done(n_sel, 0), emitted(n_sel, 0);
  std::mutex mu;      // results, seconds, done
  std::mutex out_mu;  // out, counts, emitted, stdout
  std::condition_variable cv;
  std::vector<std::thread> pool;

  // One row: into the JSON document and, in text mode, onto stdout.
  auto emit = [&](std::size_t idx, const Result& r, double secs) {
    const Claim* c = selected[idx];
    emitted[idx] = 1;
    nlohmann::json j;
    j["id"] = c->id;
    j["ref"] = c->ref;
    j["kind"] = to_string(c->kind);
    j["statement"] = c->statement;
    if (o.list) {
      j["verdict"] = c->check ? nlohmann::json(nullptr) : nlohmann::json("pending");
      j["residual"] = nullptr;
      j["tolerance"] = nullptr;
      j["stderr"] = nullptr;
      j["detail"] = c->check ? ("check in " + c->where) : "no check yet";
      if (!c->check) ++counts[static_cast<int>(Verdict::pending)];
    } else if (const std::string why = not_run_reason(*c); !why.empty()) {
      j["verdict"] = c->general ? nlohmann::json("pending") : nlohmann::json(nullptr);
      j["residual"] = nullptr;
      j["tolerance"] = nullptr;
      j["stderr"] = nullptr;
      j["detail"] = why;
      j["applies"] = c->general;
      j["reason"] = why;
      if (c->general)
        ++counts[static_cast<int>(Verdict::pending)];
      else
        ++not_applicable;
    } else if (!r.not_applicable.empty()) {  // decided by the check: outside its hypotheses
      j["verdict"] = nullptr;
      j["residual"] = nullptr;
      j["tolerance"] = nullptr;
      j["stderr"] = nullptr;
      j["detail"] = r.detail;
      j["applies"] = false;
      j["reason"] = r.not_applicable;
      j["seconds"] = secs;
      ++not_applicable;
    } else {
      if (sut) {
        j["applies"] = true;
        j["reason"] = nullptr;
      }
      j["verdict"] = to_string(r.verdict);
      j["residual"] = number_or_null(r.residual);
      j["tolerance"] = number_or_null(r.tolerance);
      j["stderr"] = number_or_null(r.stderr_);
      j["detail"] = r.detail;
      j["carried_by"] =
          r.carried_by.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.carried_by);
      j["subchecks"] = nlohmann::json::array();
      for (const auto& s : r.subchecks)
        j["subchecks"].push_back(
            {{"name", s.name},
             {"basis", to_string(s.basis)},
             {"method", s.basis == Basis::evidence ? nlohmann::json(to_string(s.method))
                                                   : nlohmann::json(nullptr)},
             {"residual", number_or_null(s.residual)},
             {"tolerance", number_or_null(s.tolerance)},
             {"stderr", number_or_null(s.stderr_)},
             {"ok", s.ok},
             // printed sub-checks (the paper's form as printed): the
             // rejection threshold and what the run decided of it.
             {"reject",
              s.basis == Basis::printed ? number_or_null(s.reject) : nlohmann::json(nullptr)},
             {"outcome", s.basis == Basis::printed ? nlohmann::json(s.rejected ? "rejected"
                                                                    : s.ok     ? "accepted"
                                                                               : "inconclusive")
                                                   : nlohmann::json(nullptr)}});
      j["seconds"] = secs;
      j["seed"] = c->check ? Registry::claim_seed(o.seed, c->id) : 0;
      ++counts[static_cast<int>(r.verdict)];
    }
    if (c->erratum) {
      j["erratum"] = {{"printed", c->erratum->printed},
                      {"correct", c->erratum->correct},
                      {"evidence", c->erratum->evidence}};
    }
    out["claims"].push_back(j);
    if (!o.json) {
      const std::string why = o.list ? std::string() : not_run_reason(*c);
      std::string verdict = o.list                      ? (c->check ? "has check" : "pending")
                            : !why.empty()              ? (c->general ? "pending" : "n/a")
                            : !r.not_applicable.empty() ? "n/a"
                                                        : to_string(r.verdict);
      if (tty && !o.list) {
        const char* col = r.verdict == Verdict::failed      ? "\033[31m"
                          : r.verdict == Verdict::pending   ? "\033[33m"
                          : r.verdict == Verdict::corrected ? "\033[36m"
                                                            : "\033[32m";
        verdict = std::string(col) + verdict + "\033[0m";
      }
      std::cout << std::left << std::setw(28) << c->id << std::setw(30) << clip(c->ref, 28)
                << std::setw(12) << to_string(c->kind) << std::setw(11)
                << (o.list ? "-" : fmt_num(r.residual)) << std::setw(11)
                << (o.list ? "-" : fmt_num(r.tolerance)) << std::setw(11)
                << (o.list ? "-" : fmt_num(r.stderr_)) << verdict << "\n";
      if (!why.empty()) {
        if (c->general) std::cout << "    " << why << "\n";
      } else if (!r.not_applicable.empty()) {
        std::cout << "    does not apply: " << r.not_applicable << "\n";
      } else if (!o.list && (r.verdict == Verdict::failed || !o.quick) && !r.detail.empty()) {
        std::cout << "    " << r.detail << "\n";
      }
      std::cout.flush();
    }
  };
  // The summary; `signal_name` non-empty: the run was interrupted.
  auto summary = [&](const std::string& signal_name) {
    std::size_t finished = 0;
    for (char e : emitted) finished += e ? 1 : 0;
    out["summary"] = {{"confirmed", counts[0]},
                      {"corrected", counts[1]},
                      {"failed", counts[2]},
                      {"pending", counts[3]}};
    if (sut) {
      out["summary"]["not_applicable"] = not_applicable;
      out["system"] = sut->name;
    }
    out["seed"] = o.seed;
    out["mode"] = o.quick ? "quick" : "full";
    out["interrupted"] = !signal_name.empty();
    if (!signal_name.empty()) {
      out["signal"] = signal_name;
      out["claims_selected"] = n_sel;
      out["claims_finished"] = finished;
    }
    if (o.json) {
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << "\nsummary";
      if (!signal_name.empty())
        std::cout << " (interrupted by " << signal_name << " after " << finished << " of " << n_sel
                  << " claims)";
      std::cout << ": " << counts[0] << " confirmed, " << counts[1] << " corrected, " << counts[2]
                << " failed, " << counts[3] << " pending"
                << (sut ? ", " + std::to_string(not_applicable) + " not applicable to " + sut->name
                        : std::string())
                << (o.list ? "" : (o.quick ? "  (quick mode)" : "  (full mode)")) << "  seed "
                << o.seed << "\n";
    }
    std::cout.flush();
  };

  // SIGINT / SIGTERM (issue 24 item 5): a watcher thread takes them with
  // sigwait (they are blocked in every other thread of the run), prints the
  // rows that finished, in catalogue order first, and the summary so far —
  // with --json a complete document with "interrupted": true — and exits
  // with 128 + the signal (130, 143).  A normal end wakes it with SIGUSR2.
  sigset_t wait_set, old_set;
  sigemptyset(&wait_set);
  sigaddset(&wait_set, SIGINT);
  sigaddset(&wait_set, SIGTERM);
  sigaddset(&wait_set, SIGUSR2);
  std::thread watcher;
  if (!o.list) {
    pthread_sigmask(SIG_BLOCK, &wait_set, &old_set);
    watcher = std::thread([&] {
      int sig = 0;
      do {
        if (sigwait(&wait_set, &sig) != 0 || sig == SIGUSR2) return;  // error or normal end
      } while (sig != SIGINT && sig != SIGTERM);
      std::lock_guard<std::mutex> g(out_mu);
      std::lock_guard<std::mutex> lk(mu);
      for (std::size_t i = 0; i < n_sel; ++i)
        if (done[i] && !emitted[i]) emit(i, results[i], seconds[i]);
      summary(sig == SIGINT ? "SIGINT" : "SIGTERM");
      std::fflush(stdout);
      ::_exit(128 + sig);
    });
    int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency());
    jobs = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(n_sel, 1))));
    auto next = std::make_shared<std::atomic<std::size_t>>(0);
    for (int w = 0; w < jobs; ++w)
      pool.emplace_back([&, next] {
        for (std::size_t i; (i = next->fetch_add(1)) < n_sel;) {
          const auto t0 = std::chrono::steady_clock::now();
          Result r;
          if (not_run_reason(*selected[i]).empty())
            r = reg.run(*selected[i], o.seed, o.quick, sut.get());
          const double secs =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          std::lock_guard<std::mutex> lk(mu);
          results[i] = std::move(r);
          seconds[i] = secs;
          done[i] = 1;
          cv.notify_all();
        }
      });
  }
  for (std::size_t idx = 0; idx < n_sel; ++idx) {
    if (o.list) {
      Result r;
      r.verdict = selected[idx]->check ? Verdict::confirmed : Verdict::pending;  // placeholder
      emit(idx, r, 0.0);
      continue;
    }
    {
      std::unique_lock<std::mutex> lk(mu);
      cv.wait(lk, [&] { return done[idx] != 0; });
    }
    // The row is taken and printed under out_mu, so an interrupt sees it
    // either printed or still in `results`.
    std::lock_guard<std::mutex> g(out_mu);
    std::unique_lock<std::mutex> lk(mu);
    const Result r = std::move(results[idx]);
    const double secs = seconds[idx];
    lk.unlock();
    emit(idx, r, secs);
  }
  for (auto& t : pool) t.join();
  if (watcher.joinable()) {
    pthread_kill(watcher.native_handle(), SIGUSR2);
    watcher.join();
    pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  }
  {
    std::lock_guard<std::mutex> g(out_mu);
    summary("");
  }
  return counts[static_cast<int>(Verdict::failed)] > 0 ? 1 : 0;
}

}  // namespace

void add_verify_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<VerifyOptions>();
  CLI::App* sub = app.add_subcommand(
      "verify", "Run the numerical check of every claim of the paper and print the verdicts");
  sub->add_option("--filter", opts->filter, "Only claims whose id matches this regular expression");
  sub->add_flag("--list", opts->list, "List the claim ids (pending ones too) without running them");
  sub->add_flag("--quick", opts->quick, "Path and sample counts sized for CI (what ctest runs)");
  add_seed_option(sub, "--seed", opts->seed,
                  "Global seed; each claim's seed derives from it and the claim id");
  sub->add_flag("--json", opts->json, "Machine-readable output on stdout");
  add_integer_option(sub, "--jobs", opts->jobs, 1, kMaxThreads,
                     "Claims run at once; the verdicts and numbers do not depend on it",
                     "the hardware threads");
  sub->add_option("--system", opts->system,
                  "Run the claims that hold for every Chaplygin system on this system (its model "
                  "at --param values); the others are listed as not applying");
  sub->add_option("--param", opts->params, "parameter k=v of the --system (repeatable)");
  sub->add_flag("--ctest", opts->ctest, "With --list: id<TAB>exact-regex per checked claim")
      ->group("");  // hidden: used by the ctest discovery script
  sub->callback([opts, &exit_code] { exit_code = run_verify(*opts); });
}

}  // namespace nhdiff::cli
