// The one strict rule for numbers (numbers.hpp): whole text, no wrap-around,
// finite reals, the option and the range in every message.
#include "nhdiff/geometry/numbers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace {
std::string message_of(auto&& f) {
  try {
    f();
  } catch (const nhdiff::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Numbers, IntegersAreWholeAndInRange) {
  using nhdiff::parse_integer;
  EXPECT_EQ(parse_integer("42", "--n"), 42);
  EXPECT_EQ(parse_integer("+7", "--n"), 7);
  EXPECT_EQ(parse_integer("-9223372036854775808", "--n"), std::numeric_limits<std::int64_t>::min());
  for (const char* bad : {"", " 1", "1 ", "1x", "0x10", "1e3", "1.0", "++1", "+-1", "--1"})
    EXPECT_NE(message_of([&] { parse_integer(bad, "--n"); }).find("--n: '"), std::string::npos)
        << bad;
  const std::string m = message_of([] { parse_integer("0", "--threads", 1, 1024); });
  EXPECT_EQ(m, "--threads: '0' is out of range [1, 1024]");
  EXPECT_NE(
      message_of([] { parse_integer("9223372036854775808", "--paths"); }).find("out of range"),
      std::string::npos);
}

TEST(Numbers, UnsignedNeverWraps) {
  using nhdiff::parse_unsigned;
  EXPECT_EQ(parse_unsigned("18446744073709551615", "--seed"), 18446744073709551615ull);
  EXPECT_EQ(parse_unsigned("0", "--seed"), 0u);
  EXPECT_EQ(message_of([] { parse_unsigned("-1", "--seed"); }),
            "--seed: '-1' is out of range [0, 18446744073709551615]");
  EXPECT_NE(
      message_of([] { parse_unsigned("18446744073709551616", "--seed"); }).find("out of range"),
      std::string::npos);
  EXPECT_NE(message_of([] { parse_unsigned("-x", "--seed"); }).find("not a non-negative integer"),
            std::string::npos);
  EXPECT_NE(message_of([] { parse_unsigned("abc", "--seed"); }).find("not a non-negative integer"),
            std::string::npos);
}

TEST(Numbers, RealsAreFinite) {
  using nhdiff::parse_real;
  EXPECT_EQ(parse_real("1e-3", "--t-end"), 1e-3);
  EXPECT_EQ(parse_real("-2.5", "--x"), -2.5);
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "infinity", "1e400"})
    EXPECT_NE(message_of([&] { parse_real(bad, "--t-end"); }).find("not a finite number"),
              std::string::npos)
        << bad;
  EXPECT_NE(message_of([] { parse_real("1e400", "--t-end"); }).find("overflows"),
            std::string::npos);
  for (const char* bad : {"", " 1", "1 ", "1,5", "abc"})
    EXPECT_NE(message_of([&] { parse_real(bad, "--t-end"); }).find("not a number"),
              std::string::npos)
        << bad;
  EXPECT_NE(
      message_of([] { nhdiff::parse_positive_real("0", "--t-end"); }).find("must be positive"),
      std::string::npos);
  EXPECT_NE(message_of([] { parse_real("2", "--p", 0, 1); }).find("out of range [0, 1]"),
            std::string::npos);
}

TEST(Numbers, ChecksOnValuesFollowTheSameRule) {
  EXPECT_EQ(nhdiff::check_integer("--steps", 5, 1, 10), 5);
  EXPECT_EQ(message_of([] { nhdiff::check_integer("--steps", 0, 1, 10); }),
            "--steps: 0 is out of range [1, 10]");
  EXPECT_NE(message_of([] { nhdiff::check_real("--param c", std::nan("")); }).find("--param c"),
            std::string::npos);
  EXPECT_NE(message_of([] { nhdiff::check_positive_real("--t-end", -1.0); }).find("positive"),
            std::string::npos);
}
