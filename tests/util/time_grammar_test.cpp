#include "util/time_grammar.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace tiltops::util {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string ErrorOf(auto&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Duration, EveryFormOfTheGrammar) {
  EXPECT_EQ(ParseDuration("90"), 90.0);
  EXPECT_EQ(ParseDuration("90s"), 90.0);
  EXPECT_EQ(ParseDuration(" 90 s "), 90.0);
  EXPECT_EQ(ParseDuration("15m"), 900.0);
  EXPECT_EQ(ParseDuration("1.5h"), 5400.0);
  EXPECT_EQ(ParseDuration("2d"), 172800.0);
  EXPECT_EQ(ParseDuration("1e3"), 1000.0);
  EXPECT_EQ(ParseDuration("01:30:00"), 5400.0);
  EXPECT_EQ(ParseDuration("25:00:00"), 90000.0);
  EXPECT_EQ(ParseDuration("1d01:00:00"), 90000.0);
  EXPECT_EQ(ParseDuration("00:00:01.5"), 1.5);
  EXPECT_EQ(ParseDuration("2y"), 2.0 * 365.25 * 86400.0);  // Julian years
  EXPECT_EQ(ParseDuration("3650d"), kMaxDuration_s);
}

TEST(Duration, RefusalsSayWhy) {
  EXPECT_EQ(ErrorOf([] { ParseDuration("1e300d"); }),
            "duration \"1e300d\": it is longer than 3650 days (expected e.g. \"90\", \"90s\", \"15m\", \"6h\", \"1.5d\")");
  EXPECT_THAT(ErrorOf([] { ParseDuration("3651d"); }), HasSubstr("longer than 3650 days"));
  EXPECT_THAT(ErrorOf([] { ParseDuration("87601:00:00"); }), HasSubstr("longer than 3650 days"));
  EXPECT_THAT(ErrorOf([] { ParseDuration("-5m"); }), HasSubstr("it is negative"));
  EXPECT_THAT(ErrorOf([] { ParseDuration(""); }), HasSubstr("it is empty"));
  EXPECT_THAT(ErrorOf([] { ParseDuration("5x"); }), HasSubstr("unknown unit \"x\""));
  EXPECT_THAT(ErrorOf([] { ParseDuration("nan"); }), HasSubstr("not a finite number"));
  EXPECT_THAT(ErrorOf([] { ParseDuration("1e999"); }), HasSubstr("out of range"));
  for (const char* bad : {"01:60:00", "01:00:60", "1:2", "01:30", "1.5d01:00:00", "d01:00:00", "01:30:00x",
                          "01::00", "1d1d01:00:00", "01:30:0"}) {
    EXPECT_THAT(ErrorOf([&] { ParseDuration(bad); }), HasSubstr("expected [DAYSd]HH:MM:SS")) << bad;
  }
}

TEST(Duration, EchoIsBoundedAndPrintable) {
  const std::string huge(10'000'000, '7');
  const std::string message = ErrorOf([&] { ParseDuration(huge + "x"); });
  EXPECT_LT(message.size(), 300u);
  EXPECT_THAT(message, HasSubstr("(10000001 bytes)"));
  EXPECT_THAT(ErrorOf([] { ParseDuration(std::string("5\0x", 3)); }), HasSubstr("\\x00"));
}

TEST(TimeTag, AbsoluteRelativeAndNegative) {
  EXPECT_EQ(ParseTimeTag("5400", 100.0), 5400.0);
  EXPECT_EQ(ParseTimeTag("1d02:00:00", 0.0), 93600.0);
  EXPECT_EQ(ParseTimeTag("+90m", 100.0), 5500.0);
  EXPECT_EQ(ParseTimeTag("+00:30:00", 100.0), 1900.0);
  const std::string negative = ErrorOf([] { ParseTimeTag("-1d01:00:00", 0.0); });
  EXPECT_THAT(negative, HasSubstr("negative time \"-1d01:00:00\""));
  // The relative form refuses what the command line refuses, in the same words.
  EXPECT_EQ(ErrorOf([] { ParseTimeTag("+1e300d", 0.0); }), ErrorOf([] { ParseDuration("1e300d"); }));
  EXPECT_THAT(ErrorOf([] { ParseTimeTag("+3650d", 10.0); }), HasSubstr("later than 3650 days"));
}

TEST(Clock, FormatReadsBack) {
  EXPECT_EQ(FormatClock(0.0), "00:00:00");
  EXPECT_EQ(FormatClock(5400.9), "01:30:00");
  EXPECT_EQ(FormatClock(86400.0 + 3723.0), "1d01:02:03");
  EXPECT_EQ(FormatClock(-300.0), "-00:05:00");
  EXPECT_EQ(FormatClock(NAN), "--:--:--");
  EXPECT_EQ(FormatClock(3661.0), "01:01:01");  // equal fields keep their colons
  // Written by hand (it is on every screen row): fmt's format is the reference.
  for (double t = -90000.0; t < 45 * 86400.0; t += 997.25) {
    const auto s = static_cast<long long>(std::floor(std::abs(t)));
    const long long d = s / 86400, h = (s / 3600) % 24, m = (s / 60) % 60, sec = s % 60;
    const std::string want = (t < 0 ? "-" : "") + (d > 0 ? fmt::format("{}d{:02}:{:02}:{:02}", d, h, m, sec)
                                                         : fmt::format("{:02}:{:02}:{:02}", h, m, sec));
    ASSERT_EQ(FormatClock(t), want) << t;
  }
  for (double t : {0.0, 59.0, 5400.0, 86399.0, 2 * 86400.0 + 61.0, 3649 * 86400.0 + 86399.0}) {
    EXPECT_EQ(ParseTimeTag(FormatClock(t), 0.0), t) << FormatClock(t);
  }
  EXPECT_EQ(FormatDurationShort(45.0), "45 s");
  EXPECT_EQ(FormatDurationShort(900.0), "15 min");
  EXPECT_EQ(FormatDurationShort(5400.0), "90 min");
  EXPECT_EQ(FormatDurationShort(9000.0), "2.5 h");
  EXPECT_EQ(FormatDurationShort(172800.0), "2.0 d");
}

TEST(Utc, KnownInstantsBothWays) {
  EXPECT_EQ(ParseUtc("1970-01-01T00:00:00Z"), 0.0);
  EXPECT_EQ(ParseUtc("2000-01-01T12:00:00Z"), 946728000.0);  // J2000.0 in UTC labels
  EXPECT_EQ(ParseUtc("2026-03-20T12:00:00Z"), 1774008000.0);
  EXPECT_EQ(ParseUtc("2024-02-29T23:59:59.5Z"), 1709251199.5);
  EXPECT_EQ(FormatUtc(1774008000.0), "2026-03-20T12:00:00Z");
  EXPECT_EQ(FormatUtc(-1.0), "1969-12-31T23:59:59Z");
  for (double t = -86400.0 * 800; t < 86400.0 * 40000; t += 86400.0 * 37.3 + 4321.0) {
    EXPECT_EQ(ParseUtc(FormatUtc(t)), std::floor(t)) << FormatUtc(t);
  }
  EXPECT_THAT(ErrorOf([] { ParseUtc("2025-02-29T00:00:00Z"); }), HasSubstr("no such day"));
  EXPECT_THAT(ErrorOf([] { ParseUtc("2026-13-01T00:00:00Z"); }), HasSubstr("month"));
  EXPECT_THAT(ErrorOf([] { ParseUtc("2026-03-20T24:00:00Z"); }), HasSubstr("time of day"));
  EXPECT_THAT(ErrorOf([] { ParseUtc("2026-03-20T12:00:00"); }), HasSubstr("end in Z"));
  EXPECT_THAT(ErrorOf([] { ParseUtc("2026-3-20T12:00:00Z"); }), HasSubstr("ISO 8601"));
  EXPECT_THAT(ErrorOf([] { ParseUtc("2026-03-20T12:00:00.Z"); }), HasSubstr("no digits"));
}

}  // namespace
}  // namespace tiltops::util
