// Strict numbers (numbers.hpp).
#include "nhdiff/geometry/numbers.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace nhdiff {
namespace {

std::string quoted(std::string_view what, std::string_view text) {
  return std::string(what) + ": '" + std::string(text) + "'";
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

[[noreturn]] void out_of_range(std::string_view what, std::string_view shown, const std::string& lo,
                               const std::string& hi) {
  throw InputError(std::string(what) + ": " + std::string(shown) + " is out of range [" + lo +
                   ", " + hi + "]");
}

}  // namespace

std::int64_t parse_integer(std::string_view text, std::string_view what, std::int64_t lo,
                           std::int64_t hi) {
  std::string_view t = text;
  if (!t.empty() && t.front() == '+') {
    t.remove_prefix(1);
    if (!t.empty() && t.front() == '-') t = {};  // "+-1"
  }
  if (t.empty() || t.front() == '+' || t.front() == ' ')
    throw InputError(quoted(what, text) + " is not an integer");
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range)
    out_of_range(what, "'" + std::string(text) + "'", std::to_string(lo), std::to_string(hi));
  if (ec != std::errc() || end != t.data() + t.size())
    throw InputError(quoted(what, text) + " is not an integer");
  if (v < lo || v > hi)
    out_of_range(what, "'" + std::string(text) + "'", std::to_string(lo), std::to_string(hi));
  return v;
}

std::uint64_t parse_unsigned(std::string_view text, std::string_view what, std::uint64_t hi) {
  std::string_view t = text;
  if (!t.empty() && t.front() == '-') {
    // A negative number is out of range (never wrapped to 2^64 − |v|); other
    // text after the sign is not a number at all.
    std::int64_t dummy = 0;
    const auto [e, ec] = std::from_chars(t.data() + 1, t.data() + t.size(), dummy);
    if (t.size() > 1 && ec != std::errc::invalid_argument && e == t.data() + t.size())
      out_of_range(what, "'" + std::string(text) + "'", "0", std::to_string(hi));
    throw InputError(quoted(what, text) + " is not a non-negative integer");
  }
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty() || t.front() == '+' || t.front() == ' ')
    throw InputError(quoted(what, text) + " is not a non-negative integer");
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range)
    out_of_range(what, "'" + std::string(text) + "'", "0", std::to_string(hi));
  if (ec != std::errc() || end != t.data() + t.size())
    throw InputError(quoted(what, text) + " is not a non-negative integer");
  if (v > hi) out_of_range(what, "'" + std::string(text) + "'", "0", std::to_string(hi));
  return v;
}

double parse_real(std::string_view text, std::string_view what, double lo, double hi) {
  const std::string s(text);
  if (s.empty() || std::isspace(static_cast<unsigned char>(s.front())))
    throw InputError(quoted(what, text) + " is not a number");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') throw InputError(quoted(what, text) + " is not a number");
  if (!std::isfinite(v))
    throw InputError(quoted(what, text) + " is not a finite number" +
                     (errno == ERANGE ? " (it overflows a double)" : ""));
  if (v < lo || v > hi) out_of_range(what, "'" + s + "'", num(lo), num(hi));
  return v;
}

double parse_positive_real(std::string_view text, std::string_view what) {
  const double v = parse_real(text, what);
  if (!(v > 0)) throw InputError(quoted(what, text) + " must be positive");
  return v;
}

std::int64_t check_integer(std::string_view what, std::int64_t v, std::int64_t lo,
                           std::int64_t hi) {
  if (v < lo || v > hi)
    out_of_range(what, std::to_string(v), std::to_string(lo), std::to_string(hi));
  return v;
}

double check_real(std::string_view what, double v, double lo, double hi) {
  if (!std::isfinite(v))
    throw InputError(std::string(what) + ": " + num(v) + " is not a finite number");
  if (v < lo || v > hi) out_of_range(what, num(v), num(lo), num(hi));
  return v;
}

double check_positive_real(std::string_view what, double v) {
  check_real(what, v);
  if (!(v > 0)) throw InputError(std::string(what) + ": " + num(v) + " must be positive");
  return v;
}

}  // namespace nhdiff
