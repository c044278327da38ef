// The instrumented build's mutant switch (mutation.hpp); compiled only when
// NHDIFF_MUTANTS=ON.
#include "nhdiff/mutation.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace nhdiff::mutation {

namespace {

std::atomic<long long> g_hits{0};

const char* read_env() noexcept {
  const char* v = std::getenv("NHDIFF_MUTANT");
  return (v && *v) ? v : nullptr;
}

const char* env_name() noexcept {
  static const char* const name = read_env();  // read once
  return name;
}

void report_hits() {
  std::fprintf(stderr, "nhdiff: instrumented build: mutant '%s' hook reached %lld times\n",
               env_name() ? env_name() : "", g_hits.load());
}

}  // namespace

bool active(const char* name) noexcept {
  const char* m = env_name();
  if (!m || std::strcmp(m, name) != 0) return false;
  g_hits.fetch_add(1, std::memory_order_relaxed);
  return true;
}

const char* active_name() noexcept { return env_name() ? env_name() : ""; }

long long hits() noexcept { return g_hits.load(); }

void announce() noexcept {
  std::fprintf(stderr, "nhdiff: INSTRUMENTED BUILD (NHDIFF_MUTANTS, not for use): mutant %s\n",
               env_name() ? env_name() : "none active");
  std::atexit(report_hits);
}

}  // namespace nhdiff::mutation
