#pragma once
// Strict numbers (issue 24 item 3): the one rule by which every numeric
// option of the command line and every number the Python module passes on
// is read and range-checked.
//
//   * A number is the whole text: no leading or trailing blanks, no trailing
//     characters ("3x", "1 0").
//   * Integers are decimal, optionally signed; a value outside the option's
//     range is refused, never wrapped or clamped ("--seed -1" and
//     "--seed 18446744073709551616" are errors, not 2^64 − 1).
//   * Reals are finite: "nan", "inf" and values that overflow a double are
//     refused wherever a number must be finite (every option nhdiff has).
//   * Each error is one InputError line naming the option, the text and the
//     rule, e.g. "--threads: '0' is out of range [1, 1024]".
//
// The check_* functions apply the same range rules to values that are
// already numbers (Python's ints and floats, SimulateRequest fields).
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "nhdiff/geometry/types.hpp"

namespace nhdiff {

/// Largest --threads / --jobs: more workers than this only cost memory.
inline constexpr int kMaxThreads = 1024;

/// `text` as a signed decimal integer in [lo, hi], or an InputError naming `what`.
std::int64_t parse_integer(std::string_view text, std::string_view what,
                           std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
                           std::int64_t hi = std::numeric_limits<std::int64_t>::max());
/// `text` as an unsigned decimal integer in [0, hi] (a sign is refused).
std::uint64_t parse_unsigned(std::string_view text, std::string_view what,
                             std::uint64_t hi = std::numeric_limits<std::uint64_t>::max());
/// `text` as a finite double (strtod syntax, whole text, no nan/inf, no
/// overflow) in [lo, hi].
double parse_real(std::string_view text, std::string_view what,
                  double lo = -std::numeric_limits<double>::max(),
                  double hi = std::numeric_limits<double>::max());
/// Like parse_real with the rule value > 0.
double parse_positive_real(std::string_view text, std::string_view what);

/// `v` in [lo, hi], or an InputError "<what>: <v> is out of range [lo, hi]".
std::int64_t check_integer(std::string_view what, std::int64_t v, std::int64_t lo, std::int64_t hi);
/// `v` finite and in [lo, hi].
double check_real(std::string_view what, double v, double lo = -std::numeric_limits<double>::max(),
                  double hi = std::numeric_limits<double>::max());
/// `v` finite and > 0.
double check_positive_real(std::string_view what, double v);

}  // namespace nhdiff
