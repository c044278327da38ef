#include "nhdiff/verify/aggregate.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>

namespace nhdiff::verify {

namespace {

thread_local detail::ClaimScope* t_scope = nullptr;

// Run ids start at 1 (0 means "no run") and never repeat, so a stream that
// outlives a run cannot write into the next run's list.
std::uint64_t next_run_id() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1);
}

struct Injection {
  std::string pattern;
  long at = 0;
};

std::mutex g_inject_mu;
std::optional<Injection> g_inject_override;  // set by testing::inject_nan

// The armed injection (override first, then the environment), if any.
std::optional<Injection> current_injection() {
  {
    std::lock_guard<std::mutex> lock(g_inject_mu);
    if (g_inject_override) return g_inject_override;
  }
  const char* pat = std::getenv("NHDIFF_INJECT_NAN");
  if (!pat || !*pat) return std::nullopt;
  Injection inj;
  inj.pattern = pat;
  if (const char* at = std::getenv("NHDIFF_INJECT_NAN_AT"); at && *at)
    inj.at = std::strtol(at, nullptr, 10);
  return inj;
}

bool matches(const Injection& inj, const std::string& id) {
  try {
    return std::regex_search(id, std::regex(inj.pattern));
  } catch (const std::regex_error&) {
    return false;  // an unusable pattern arms nothing
  }
}

std::string entry_note(const std::string& label, long n, long bad, long first) {
  std::ostringstream os;
  os << bad << " of " << n << " samples of '" << label << "' non-finite (first at sample " << first
     << ")";
  return os.str();
}

}  // namespace

namespace detail {

std::string SampleStream::note() const {
  return bad_ == 0 ? std::string() : entry_note(label_, n_, bad_, first_bad_);
}

double SampleStream::admit(double x, long index) {
  const long idx = index >= 0 ? index : n_;
  ClaimScope* s = t_scope;
  if (s && s->inject_ && n_ == s->inject_at_) x = std::numeric_limits<double>::quiet_NaN();
  ++n_;
  if (!std::isfinite(x)) {
    if (bad_++ == 0) first_bad_ = idx;
  }
  if (s && bad_ > 0) {
    if (run_ != s->id_ || slot_ < 0) {
      run_ = s->id_;
      slot_ = static_cast<int>(s->entries_.size());
      s->entries_.push_back({});
    }
    NonFiniteEntry& e = s->entries_[static_cast<size_t>(slot_)];
    e.label = label_;
    e.count = n_;
    e.nonfinite = bad_;
    e.first = first_bad_;
  }
  return x;
}

ClaimScope::ClaimScope(const std::string& claim_id) : id_(next_run_id()), outer_(t_scope) {
  if (auto inj = current_injection(); inj && matches(*inj, claim_id)) {
    inject_ = true;
    inject_at_ = inj->at;
  }
  t_scope = this;
}

ClaimScope::~ClaimScope() { t_scope = outer_; }

std::string ClaimScope::nonfinite_note() const {
  std::string s;
  for (const auto& e : entries_) {
    if (!s.empty()) s += "; ";
    s += entry_note(e.label, e.count, e.nonfinite, e.first);
  }
  return s;
}

}  // namespace detail

void Extremum::add(double x, long index) {
  const long idx = index >= 0 ? index : count();
  x = admit(x, index);
  if (!std::isfinite(x)) return;
  if (largest_ ? x > best_ : x < best_) {
    best_ = x;
    at_ = idx;
  }
}

double Welford::var() const { return n > 1 ? m2 / double(n - 1) : 0.0; }
double Welford::se() const { return n > 0 ? std::sqrt(var() / double(n)) : 0.0; }

void Moments::mean_se(long paths, double& m, double& se) const {
  m = s1 / double(paths);
  se = std::sqrt(clamp_nonneg((s2 - double(paths) * m * m) / double(paths - 1)) / double(paths));
}

double clamp_nonneg(double x) { return std::isnan(x) ? x : (x < 0.0 ? 0.0 : x); }

double max_of(std::initializer_list<double> xs) {
  double r = -std::numeric_limits<double>::infinity();
  for (double x : xs) {
    if (std::isnan(x)) return x;
    if (x > r) r = x;
  }
  return r;
}

double min_of(std::initializer_list<double> xs) {
  double r = std::numeric_limits<double>::infinity();
  for (double x : xs) {
    if (std::isnan(x)) return x;
    if (x < r) r = x;
  }
  return r;
}

namespace testing {

void inject_nan(const std::string& claim_regex, long at) {
  std::lock_guard<std::mutex> lock(g_inject_mu);
  g_inject_override = Injection{claim_regex, at};
}

void clear_injection() {
  std::lock_guard<std::mutex> lock(g_inject_mu);
  g_inject_override.reset();
}

bool injection_armed_for(const std::string& claim_id) {
  auto inj = current_injection();
  return inj && matches(*inj, claim_id);
}

}  // namespace testing

}  // namespace nhdiff::verify
