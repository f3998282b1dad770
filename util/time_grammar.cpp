#include "util/time_grammar.hpp"

#include "util/echo_value.hpp"
#include "util/number.hpp"
#include "util/text_scan.hpp"
#include <erfa.h>
#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace tiltops::util {
namespace {

// A run of digits at `s` from `i` on as an integer (at most 9 digits); advances `i`.
std::optional<long long> Digits(std::string_view s, std::size_t& i, std::size_t max_digits) {
  const std::size_t start = i;
  long long v = 0;
  while (i < s.size() && IsDigit(s[i]) && i - start < max_digits) v = v * 10 + (s[i++] - '0');
  if (i == start || (i < s.size() && IsDigit(s[i]))) return std::nullopt;
  return v;
}

// [DAYSd]HH:MM:SS[.frac]
std::optional<double> ParseClock(std::string_view s, std::string& why) {
  why = "expected [DAYSd]HH:MM:SS with minutes and seconds below 60, e.g. 01:30:00 or 1d01:00:00";
  std::size_t i = 0;
  long long days = 0;
  if (const std::size_t d = s.find('d'); d != std::string_view::npos) {
    const auto n = Digits(s, i, 6);
    if (!n || i != d) return std::nullopt;
    days = *n;
    ++i;
  }
  const auto h = Digits(s, i, 6);
  if (!h || i >= s.size() || s[i] != ':') return std::nullopt;
  ++i;
  const auto m = Digits(s, i, 2);
  if (!m || *m >= 60 || i >= s.size() || s[i] != ':') return std::nullopt;
  ++i;
  // Seconds: two digits, then an optional fraction.
  if (i + 2 > s.size() || !IsDigit(s[i]) || !IsDigit(s[i + 1])) return std::nullopt;
  double sec = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data() + i, s.data() + s.size(), sec, std::chars_format::fixed);
  if (ec != std::errc() || ptr != s.data() + s.size() || !(sec < 60.0)) return std::nullopt;
  return static_cast<double>(days) * 86400.0 + static_cast<double>(*h) * 3600.0 + static_cast<double>(*m) * 60.0 + sec;
}

std::optional<double> InRange(double seconds, std::string& why) {
  if (seconds > kMaxDuration_s) {
    why = "it is longer than 3650 days";
    return std::nullopt;
  }
  return seconds;
}

}  // namespace

std::string QuoteForMessage(std::string_view text) {
  return EchoValue(text, '"', 64);  // issue 26: the one echo of a user's value (util/echo_value.hpp)
}

std::optional<double> TryParseDuration(std::string_view text, std::string& why) {
  text = TrimBlanks(text);
  if (text.empty()) {
    why = "it is empty";
    return std::nullopt;
  }
  if (text.front() == '-') {
    why = "it is negative";
    return std::nullopt;
  }
  if (text.find(':') != std::string_view::npos) {
    const auto seconds = ParseClock(text, why);
    return seconds ? InRange(*seconds, why) : std::nullopt;
  }
  // The number by the one decimal grammar (util/number.hpp): no "inf", "nan", hex floats.
  const std::size_t n = DecimalPrefixLength(text);
  if (n == 0) {
    const auto lower = [&](std::size_t k) { return k < text.size() ? static_cast<char>(text[k] | 0x20) : '\0'; };
    const bool non_finite = (lower(0) == 'n' && lower(1) == 'a' && lower(2) == 'n') ||
                            (lower(0) == 'i' && lower(1) == 'n' && lower(2) == 'f');
    why = non_finite ? "it is not a finite number" : "it does not start with a number";
    return std::nullopt;
  }
  std::string number_why;
  const auto parsed = TryParseDecimal(text.substr(0, n), number_why);
  if (!parsed) {
    why = "the number " + number_why;
    return std::nullopt;
  }
  const double value = *parsed;
  const char* const end = text.data() + text.size();
  const char* const ptr = text.data() + n;
  std::string_view unit(ptr, static_cast<std::size_t>(end - ptr));
  unit = TrimBlanks(unit);  // "90 s" is fine too
  double scale = 0.0;
  if (unit.empty() || unit == "s") {
    scale = 1.0;
  } else if (unit == "m") {
    scale = 60.0;
  } else if (unit == "h") {
    scale = 3600.0;
  } else if (unit == "d") {
    scale = 86400.0;
  } else if (unit == "y") {
    scale = 365.25 * 86400.0;  // a Julian year
  } else {
    why = "unknown unit " + QuoteForMessage(unit) + " (use s, m, h, d, y or none for seconds)";
    return std::nullopt;
  }
  return InRange(value * scale, why);
}

std::string DurationError(std::string_view text, std::string_view why) {
  return "duration " + QuoteForMessage(text) + ": " + std::string(why) +
         " (expected e.g. \"90\", \"90s\", \"15m\", \"6h\", \"1.5d\")";
}

double ParseDuration(std::string_view text) {
  std::string why;
  if (const auto seconds = TryParseDuration(text, why)) return *seconds;
  throw std::invalid_argument(DurationError(text, why));
}

std::optional<double> TryCheckDuration(double seconds, std::string& why) {
  if (!std::isfinite(seconds)) {
    why = "it is not a finite number";
    return std::nullopt;
  }
  if (seconds < 0.0) {
    why = "it is negative";
    return std::nullopt;
  }
  return InRange(seconds == 0.0 ? 0.0 : seconds, why);
}

double ParseDuration(std::string_view text, const Field& field) {
  std::string why;
  const auto parsed = TryParseDuration(text, why);
  if (!parsed) {  // the grammar's own words, prefixed with where and which field
    throw std::invalid_argument((field.where.empty() ? std::string() : std::string(field.where) + ": ") +
                                std::string(field.name) + ": " + DurationError(text, why));
  }
  const double seconds = *parsed;
  if (const auto v = TryCheckNumber(seconds, field, why)) return *v;
  throw std::invalid_argument(NumberError(field, fmt::format("{} ({} s)", QuoteForMessage(TrimBlanks(text)), seconds), why));
}

double ParseTimeTag(std::string_view text, double now_s) {
  const std::string_view t = TrimBlanks(text);
  if (!t.empty() && t.front() == '-') {
    throw std::invalid_argument("negative time " + QuoteForMessage(t) +
                                " (time tags count from the run start; \"+00:30:00\" is from now)");
  }
  if (!t.empty() && t.front() == '+') {
    const double at = now_s + ParseDuration(t.substr(1));
    if (at > kMaxDuration_s) {
      throw std::invalid_argument("time " + QuoteForMessage(t) + " is later than 3650 days after the run start");
    }
    return at;
  }
  return ParseDuration(t);
}

std::string FormatClock(double seconds) {
  if (!std::isfinite(seconds)) return "--:--:--";
  if (seconds < 0.0) return "-" + FormatClock(-seconds);
  const auto s = static_cast<long long>(std::floor(seconds));
  const long long d = s / 86400, h = (s / 3600) % 24, m = (s / 60) % 60, sec = s % 60;
  // By hand, not fmt: every row of every screen shows a clock (issue 29's stations).
  std::string out = d > 0 ? std::to_string(d) + "d" : std::string();
  const std::array<long long, 3> parts{h, m, sec};
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += ':';
    out += static_cast<char>('0' + parts[i] / 10);
    out += static_cast<char>('0' + parts[i] % 10);
  }
  return out;
}

std::string FormatDurationShort(double s) {
  if (s < 120.0) return fmt::format("{:.0f} s", s);
  if (s < 7200.0) return fmt::format("{:.0f} min", s / 60.0);
  if (s < 2 * 86400.0) return fmt::format("{:.1f} h", s / 3600.0);
  return fmt::format("{:.1f} d", s / 86400.0);
}

// Days since 1970-01-01 of a proleptic Gregorian date and back (H. Hinnant's
// days_from_civil / civil_from_days).
long long DaysFromCivil(long long y, long long m, long long d) {
  y -= m <= 2 ? 1 : 0;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const long long yoe = y - era * 400;
  const long long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

CivilDate CivilFromDays(long long z) {
  z += 719468;
  const long long era = (z >= 0 ? z : z - 146096) / 146097;
  const long long doe = z - era * 146097;
  const long long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long long mp = (5 * doy + 2) / 153;
  CivilDate c;
  c.day = doy - (153 * mp + 2) / 5 + 1;
  c.month = mp < 10 ? mp + 3 : mp - 9;
  c.year = yoe + era * 400 + (c.month <= 2 ? 1 : 0);
  return c;
}

namespace {

bool IsLeap(long long y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

// Whether the UTC day ends in a leap second: ΔAT (ERFA's table, eraDat) steps by 1 s after it.
bool EndsWithLeapSecond(long long y, long long mo, long long d) {
  const CivilDate n = CivilFromDays(DaysFromCivil(y, mo, d) + 1);
  double before = 0.0, after = 0.0;
  if (eraDat(static_cast<int>(y), static_cast<int>(mo), static_cast<int>(d), 0.0, &before) < 0) return false;
  if (eraDat(static_cast<int>(n.year), static_cast<int>(n.month), static_cast<int>(n.day), 0.0, &after) < 0) return false;
  return after - before == 1.0;
}

}  // namespace

std::optional<double> TryParseUtc(std::string_view text, std::string& why) {
  const std::string_view s = TrimBlanks(text);
  constexpr const char* kForm = "it is not of the ISO 8601 form YYYY-MM-DDTHH:MM:SSZ";
  std::size_t i = 0;
  bool form_ok = true;
  const auto field = [&](std::size_t digits, char sep) -> long long {
    if (!form_ok) return 0;
    const std::size_t start = i;
    const auto v = Digits(s, i, digits);
    if (!v || i - start != digits || (sep != '\0' && (i >= s.size() || s[i] != sep))) {
      form_ok = false;
      return 0;
    }
    if (sep != '\0') ++i;
    return *v;
  };
  const long long y = field(4, '-'), mo = field(2, '-'), d = field(2, 'T'), h = field(2, ':'), mi = field(2, ':');
  const long long sec = field(2, '\0');
  if (!form_ok) {
    why = kForm;
    return std::nullopt;
  }
  double frac = 0.0;
  if (i < s.size() && s[i] == '.') {
    const std::size_t start = i;
    ++i;
    while (i < s.size() && IsDigit(s[i])) ++i;
    if (i == start + 1) {
      why = "the fraction of a second has no digits";
      return std::nullopt;
    }
    std::from_chars(s.data() + start, s.data() + i, frac, std::chars_format::fixed);
  }
  if (i + 1 != s.size() || s[i] != 'Z') {
    why = "it must end in Z (UTC)";
    return std::nullopt;
  }
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (mo < 1 || mo > 12) {
    why = fmt::format("month {} does not exist", mo);
    return std::nullopt;
  }
  const long long days_in_month = kDays[mo - 1] + (mo == 2 && IsLeap(y) ? 1 : 0);
  if (d < 1 || d > days_in_month) {
    why = fmt::format("day {} does not exist in month {} (no such day in {})", d, mo, y);
    return std::nullopt;
  }
  if (h > 23 || mi > 59 || sec > 60 || (sec == 60 && !(h == 23 && mi == 59 && EndsWithLeapSecond(y, mo, d)))) {
    why = sec == 60 && h == 23 && mi == 59
              ? fmt::format("{:04}-{:02}-{:02} does not end in a leap second (23:59:60 exists only on the days of "
                            "IERS Bulletin C, e.g. 2016-12-31)", y, mo, d)
              : "the time of day is out of range (00:00:00 to 23:59:59, or 23:59:60 in a leap second)";
    return std::nullopt;
  }
  // 23:59:60 (a leap second) has no Unix number of its own: it reads as the next day's 00:00:00
  // (POSIX); sim/earth_orientation converts the ISO text itself to TT exactly.
  return static_cast<double>(DaysFromCivil(y, mo, d) * 86400 + h * 3600 + mi * 60 + sec) + frac;
}

double ParseUtc(std::string_view text) {
  std::string why;
  if (const auto t = TryParseUtc(text, why)) return *t;
  throw std::invalid_argument("UTC time " + QuoteForMessage(TrimBlanks(text)) + ": " + why +
                              " (expected YYYY-MM-DDTHH:MM:SSZ, e.g. 2026-03-20T12:00:00Z)");
}

std::string FormatUtc(double unix_s) {
  if (!std::isfinite(unix_s)) return "----------T--:--:--Z";
  const auto t = static_cast<long long>(std::floor(unix_s));
  const long long days = t >= 0 ? t / 86400 : (t - 86399) / 86400;
  const long long sod = t - days * 86400;
  const CivilDate c = CivilFromDays(days);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z", c.year, c.month, c.day, sod / 3600, (sod / 60) % 60,
                     sod % 60);
}

}  // namespace tiltops::util
