#pragma once
// NaN-safe aggregation of the samples a claim check computes.
//
// Every worst residual, smallest guard value and Monte Carlo sum a check
// keeps over its samples goes through one of the sample streams below
// instead of a hand-written std::max / std::min / running sum:
//
//   Extremum::max(label)   running maximum (feed it |residual| / scale);
//   Extremum::min(label)   running minimum (a guard such as the smallest
//                          singular value, or the smallest miss of a power
//                          test);
//   Welford(label)         running mean and variance (Welford's update);
//   Moments(label)         raw sums Σx, Σx² (for checks that form the mean
//                          and standard error from them);
//   FiniteCheck(label)     counts only, for samples that go into an
//                          accumulator of another layer.
//
// Why: std::max(0.0, NaN) is 0.0 and std::min(1e300, NaN) is 1e300, so a
// hand-kept extremum silently drops a NaN sample, and the next finite
// sample overwrites a NaN that did get in.  A stream here counts the
// non-finite samples (NaN, ±inf) it is given and remembers the index of the
// first one; its value() is then NaN, so whatever is computed from it fails
// its comparison with a tolerance.  In addition, while a claim runs under
// Registry::run, every stream reports its non-finite samples to that run,
// and the run turns the claim's verdict into `failed` with a detail such as
//   "2 of 400 samples of 'Christoffel residual' non-finite (first at sample 17)"
// whatever the check does with the value afterwards.  Sample indices are
// 0-based and count the add() calls of that stream unless the caller passes
// its own index.
//
// Fault injection (for tests): with the environment variable
//   NHDIFF_INJECT_NAN=<regex>
// set (ECMAScript syntax, std::regex_search on the claim id), or after
// testing::inject_nan(<regex>), every stream used while a matching claim
// runs replaces one of its samples by NaN: the sample with 0-based index
// NHDIFF_INJECT_NAN_AT (default 0), counted per stream.  The hook is
// compiled into the normal build and does nothing unless armed; it acts
// only on streams fed inside Registry::run (the registry marks the claim
// running on the current thread, and each stream consults that mark).
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "nhdiff/stochastic/welford.hpp"

namespace nhdiff::verify {

namespace detail {

/// What every stream shares: a label, the sample count, the non-finite
/// count and the index of the first non-finite sample, and the link to the
/// claim run of the current thread (for reporting and fault injection).
class SampleStream {
 public:
  const std::string& label() const { return label_; }
  long count() const { return n_; }
  long nonfinite() const { return bad_; }
  /// Index of the first non-finite sample, −1 when there was none.
  long first_nonfinite() const { return first_bad_; }
  bool all_finite() const { return bad_ == 0; }
  /// "" when all samples were finite, else "k of n samples of 'label'
  /// non-finite (first at sample i)".
  std::string note() const;

 protected:
  explicit SampleStream(std::string label) : label_(std::move(label)) {}
  /// Count one sample (with index `index`, or the running count when
  /// index < 0), apply fault injection, report a non-finite sample to the
  /// running claim; returns the sample as it is to be used.
  double admit(double x, long index);

 private:
  std::string label_;
  long n_ = 0, bad_ = 0, first_bad_ = -1;
  std::uint64_t run_ = 0;  // claim run this stream reported to (0: none)
  int slot_ = -1;          // its entry in that run's list
};

/// One stream's report to the claim run of the current thread.
struct NonFiniteEntry {
  std::string label;
  long count = 0, nonfinite = 0, first = -1;
};

/// Marks the claim running on this thread for the lifetime of the object
/// (Registry::run creates one around each check).  Not nestable in the
/// sense that an inner scope hides the outer one until it ends.
class ClaimScope {
 public:
  explicit ClaimScope(const std::string& claim_id);
  ~ClaimScope();
  ClaimScope(const ClaimScope&) = delete;
  ClaimScope& operator=(const ClaimScope&) = delete;
  /// Streams that saw non-finite samples during this scope.
  const std::vector<NonFiniteEntry>& nonfinite() const { return entries_; }
  /// One line naming each of them ("" when none).
  std::string nonfinite_note() const;
  bool injecting() const { return inject_; }

 private:
  friend class SampleStream;
  std::uint64_t id_;
  bool inject_ = false;
  long inject_at_ = 0;
  std::vector<NonFiniteEntry> entries_;
  ClaimScope* outer_;
};

}  // namespace detail

/// Running maximum or minimum of a stream of samples.  value() is the
/// extremum (NaN once any sample was non-finite; the initial value while
/// there were no samples).  Converts implicitly to value(), so it can
/// stand where the hand-kept double stood.
class Extremum : public detail::SampleStream {
 public:
  /// Largest sample; `init` is the value before any sample (0 suits
  /// non-negative residuals).
  static Extremum max(std::string label, double init = 0.0) {
    return Extremum(std::move(label), true, init);
  }
  /// Smallest sample; `init` is the value before any sample.
  static Extremum min(std::string label, double init = std::numeric_limits<double>::infinity()) {
    return Extremum(std::move(label), false, init);
  }
  /// Add one sample; strict improvement only, so the first of equal
  /// extremes is kept.
  void add(double x, long index = -1);
  double value() const { return all_finite() ? best_ : std::numeric_limits<double>::quiet_NaN(); }
  operator double() const { return value(); }
  /// The extremum over the finite samples only (init if none).
  double finite_value() const { return best_; }
  /// Index of the extremum: of the first non-finite sample if there was
  /// one, else of the extreme finite sample; −1 if `init` was never beaten.
  long where() const { return all_finite() ? at_ : first_nonfinite(); }

 private:
  Extremum(std::string label, bool largest, double init)
      : SampleStream(std::move(label)), largest_(largest), best_(init) {}
  bool largest_;
  double best_;
  long at_ = -1;
};

/// Running mean and variance by Welford's update (stochastic/welford.hpp,
/// the library's one implementation, with m = 1), with the fields of the
/// former sg::Running (n, mean, m2).  A non-finite sample enters the update
/// (so mean and m2 become non-finite and stay so) and is reported.
class Welford : public detail::SampleStream {
 public:
  explicit Welford(std::string label = "Monte Carlo mean") : SampleStream(std::move(label)) {}
  std::int64_t n = 0;
  double mean = 0, m2 = 0;
  void add(double x, long index = -1) {
    x = admit(x, index);
    double d;
    stochastic::welford::add(n, &mean, &m2, &x, 1, &d);
  }
  double var() const;
  double se() const;
};

/// Raw sums s1 = Σx, s2 = Σx² (for checks that form mean and standard
/// error from them); non-finite samples are summed and reported.
class Moments : public detail::SampleStream {
 public:
  explicit Moments(std::string label = "Monte Carlo sum") : SampleStream(std::move(label)) {}
  double s1 = 0, s2 = 0;
  void add(double x, long index = -1) {
    x = admit(x, index);
    s1 += x;
    s2 += x * x;
  }
  /// Mean s1/paths and standard error sqrt(max(0, (s2 − paths·m²)/(paths − 1))/paths),
  /// where the clamp at 0 keeps NaN (unlike std::max(0.0, ·)).
  void mean_se(long paths, double& m, double& se) const;
};

/// A stream that only counts: pass() each sample on its way into an
/// accumulator kept elsewhere (e.g. stochastic::RunningStats), so that
/// non-finite samples are reported and the fault injection reaches it.
class FiniteCheck : public detail::SampleStream {
 public:
  explicit FiniteCheck(std::string label) : SampleStream(std::move(label)) {}
  double pass(double x, long index = -1) { return admit(x, index); }
};

/// max(0, x) that keeps NaN (std::max(0.0, NaN) is 0).
double clamp_nonneg(double x);
/// Largest / smallest of a few values, NaN if any is NaN.
double max_of(std::initializer_list<double> xs);
double min_of(std::initializer_list<double> xs);

namespace testing {
/// Arm the fault injection for claims whose id matches `claim_regex` (it
/// overrides NHDIFF_INJECT_NAN); sample `at` of every stream becomes NaN.
void inject_nan(const std::string& claim_regex, long at = 0);
/// Disarm (NHDIFF_INJECT_NAN, if set, applies again).
void clear_injection();
/// Whether the injection is armed for `claim_id` now.
bool injection_armed_for(const std::string& claim_id);
}  // namespace testing

}  // namespace nhdiff::verify
