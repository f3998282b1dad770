#include "util/number.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "util/time_grammar.hpp"

namespace tiltops::util {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(auto&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

const Field kDays{"--days", "d", 0.0, 3650.0, "ephemeris", /*min_open=*/true};

TEST(ParseNumber, PlainDecimalsAreNumbers) {
  EXPECT_EQ(ParseNumber("7", kDays), 7.0);
  EXPECT_EQ(ParseNumber("+7", kDays), 7.0);
  EXPECT_EQ(ParseNumber(" 1.5 ", kDays), 1.5);
  EXPECT_EQ(ParseNumber(".5", kDays), 0.5);
  EXPECT_EQ(ParseNumber("5.", kDays), 5.0);
  EXPECT_EQ(ParseNumber("1e3", kDays), 1000.0);
  EXPECT_EQ(ParseNumber("2.5E-1", kDays), 0.25);
}

TEST(ParseNumber, WhatIsNotADecimalIsRefusedWithTheFieldAndTheRange) {
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "infinity", "0x1p3", "0x10", "12abc", "", "  ", "1,5", "1e",
                          "1e+", "--1", "+-1", ".", "e5", "1.2.3", "7 d"}) {
    const std::string e = ErrorOf([&] { ParseNumber(bad, kDays); });
    EXPECT_THAT(e, HasSubstr("ephemeris: --days")) << bad;
    EXPECT_THAT(e, HasSubstr("must be a number in (0, 3650] d, got")) << bad;
  }
  EXPECT_THAT(ErrorOf([] { ParseNumber("12abc", kDays); }), HasSubstr("got \"12abc\": \"abc\" after the number"));
  EXPECT_THAT(ErrorOf([] { ParseNumber("", kDays); }), HasSubstr(": empty"));
  EXPECT_THAT(ErrorOf([] { ParseNumber("1e400", kDays); }), HasSubstr("out of range for a double"));
}

TEST(ParseNumber, BoundsAndOneUlpBeyondThem) {
  EXPECT_EQ(ParseNumber("3650", kDays), 3650.0);
  const double above = std::nextafter(3650.0, 1e9);
  EXPECT_THAT(ErrorOf([&] { CheckNumber(above, kDays); }), HasSubstr("out of range"));
  EXPECT_THAT(ErrorOf([&] { ParseNumber(fmt::format("{}", above), kDays); }), HasSubstr("out of range"));
  EXPECT_EQ(CheckNumber(std::nextafter(3650.0, 0.0), kDays), std::nextafter(3650.0, 0.0));
  // An open minimum: 0 is refused, the smallest double above it is a number of the range.
  EXPECT_THAT(ErrorOf([] { ParseNumber("0", kDays); }), HasSubstr("out of range"));
  EXPECT_EQ(CheckNumber(std::nextafter(0.0, 1.0), kDays), std::nextafter(0.0, 1.0));
  const Field closed{"x", "", -1.0, 1.0};
  EXPECT_EQ(CheckNumber(-1.0, closed), -1.0);
  EXPECT_EQ(CheckNumber(1.0, closed), 1.0);
  EXPECT_THROW(CheckNumber(std::nextafter(-1.0, -2.0), closed), std::invalid_argument);
  EXPECT_THROW(CheckNumber(std::nextafter(1.0, 2.0), closed), std::invalid_argument);
  EXPECT_THAT(ErrorOf([] { ParseNumber("1e300", kDays); }), HasSubstr("got \"1e300\": out of range"));
}

TEST(CheckNumber, NonFiniteValuesAreRefused) {
  for (const double v : {std::nan(""), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    EXPECT_THAT(ErrorOf([&] { CheckNumber(v, Field{"x", "m"}); }), HasSubstr("not a finite number"));
  }
  EXPECT_EQ(CheckNumber(1e300, Field{"x", "m"}), 1e300);  // an unbounded field takes any finite value
}

TEST(CheckNumber, MinusZeroIsZero) {
  const Field nonneg{"x", "s", 0.0, 10.0};
  const double z = CheckNumber(-0.0, nonneg);
  EXPECT_EQ(z, 0.0);
  EXPECT_FALSE(std::signbit(z));
  EXPECT_FALSE(std::signbit(ParseNumber("-0", nonneg)));
  EXPECT_FALSE(std::signbit(ParseNumber("-0.0e0", nonneg)));
  EXPECT_THROW(ParseNumber("-0", Field{"x", "s", 0.0, 10.0, "", true}), std::invalid_argument);  // (0, 10]
}

TEST(NumberError, EchoesAtMostAHundredCharactersOfAHostileValue) {
  const std::string huge(10 << 20, '7');
  const std::string e = ErrorOf([&] { ParseNumber(huge + "x", kDays); });
  EXPECT_LT(e.size(), 300u);
  EXPECT_THAT(e, HasSubstr("10485761 bytes"));
}

TEST(ParseInteger, WholeNumbersOnly) {
  const Field runs{"runs", "", 1.0, 100000.0, "campaign c.json"};
  EXPECT_EQ(ParseInteger("12", runs), 12);
  EXPECT_EQ(ParseInteger("+12", runs), 12);
  for (const char* bad : {"1.5", "1e3", "0x10", "12abc", "", "nan", "0", "100001", "99999999999999999999999", "+-1"}) {
    EXPECT_THAT(ErrorOf([&] { ParseInteger(bad, runs); }), HasSubstr("campaign c.json: runs")) << bad;
  }
}

TEST(ParseUnsigned64, AllSeedsAndNothingElse) {
  EXPECT_EQ(ParseUnsigned64("0", "--seed", "run"), 0u);
  EXPECT_EQ(ParseUnsigned64("18446744073709551615", "--seed", "run"), std::numeric_limits<std::uint64_t>::max());
  for (const char* bad : {"18446744073709551616", "-1", "1e3", "0x10", "", "12abc", "nan"}) {
    EXPECT_THAT(ErrorOf([&] { ParseUnsigned64(bad, "--seed", "run"); }), HasSubstr("run: --seed")) << bad;
  }
}

TEST(CheckRowCount, TablesAboveTheLimitAreRefusedBeforeAnyRow) {
  EXPECT_EQ(CheckRowCount(7 * 86400.0, 600.0, "--days 7 at --step 600 s", "ephemeris"), 1009u);
  EXPECT_EQ(CheckRowCount(kMaxTableRows - 1.0, 1.0, "t", ""), kMaxTableRows);
  EXPECT_THAT(ErrorOf([] { CheckRowCount(static_cast<double>(kMaxTableRows), 1.0, "t", "x"); }),
              HasSubstr("at most 1000000 rows"));
  EXPECT_THAT(ErrorOf([] { CheckRowCount(3650 * 86400.0, 1e-300, "--days 3650 at --step 1e-300 s", "ephemeris"); }),
              HasSubstr("ephemeris: --days 3650 at --step 1e-300 s is"));
  EXPECT_THROW(CheckRowCount(1.0, 0.0, "t", ""), std::invalid_argument);
  EXPECT_THROW(CheckRowCount(std::nan(""), 1.0, "t", ""), std::invalid_argument);
}

TEST(Duration, TheNumberOfADurationFollowsTheDecimalGrammar) {
  EXPECT_EQ(ParseDuration("1e3"), 1000.0);
  EXPECT_EQ(ParseDuration("1.5h"), 5400.0);
  for (const char* bad : {"nan", "inf", "infs", "0x10", "0x1p3s", "1e400", "nanh"}) {
    EXPECT_THROW(ParseDuration(bad), std::invalid_argument) << bad;
  }
  EXPECT_THAT(ErrorOf([] { ParseDuration("1e300"); }), HasSubstr("longer than 3650 days"));
}

TEST(Duration, ANumberOfSecondsHasTheSameRangeAsTheText) {
  std::string why;
  EXPECT_EQ(TryCheckDuration(kMaxDuration_s, why), kMaxDuration_s);
  EXPECT_FALSE(TryCheckDuration(std::nextafter(kMaxDuration_s, 1e300), why));
  EXPECT_FALSE(TryCheckDuration(1e300, why));
  EXPECT_FALSE(TryCheckDuration(std::nan(""), why));
  EXPECT_FALSE(TryCheckDuration(-std::numeric_limits<double>::infinity(), why));
  EXPECT_FALSE(TryCheckDuration(std::nextafter(0.0, -1.0), why));
  const auto z = TryCheckDuration(-0.0, why);
  ASSERT_TRUE(z);
  EXPECT_FALSE(std::signbit(*z));
}

TEST(Duration, AFieldBoundsADurationInSeconds) {
  const Field step{"--step", "s", 1.0, 86400.0, "ephemeris"};
  EXPECT_EQ(ParseDuration("10m", step), 600.0);
  EXPECT_EQ(ParseDuration("1d", step), 86400.0);
  EXPECT_THAT(ErrorOf([&] { ParseDuration("1e-300", step); }), HasSubstr("ephemeris: --step must be a number in [1, 86400] s, got \"1e-300\""));
  EXPECT_THAT(ErrorOf([&] { ParseDuration("0.5", step); }), HasSubstr("must be a number in [1, 86400] s"));
  EXPECT_THROW(ParseDuration("2d", step), std::invalid_argument);
  EXPECT_THROW(ParseDuration("nan", step), std::invalid_argument);
}

}  // namespace
}  // namespace tiltops::util
