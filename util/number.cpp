#include "util/number.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "util/time_grammar.hpp"
#include "util/text_scan.hpp"

namespace tiltops::util {
namespace {

constexpr double kLowest = -std::numeric_limits<double>::max();
constexpr double kHighest = std::numeric_limits<double>::max();

std::string Shortest(double v) { return fmt::format("{}", v); }

// The plain decimal grammar, checked by hand (std::from_chars alone also takes "inf",
// "nan" and "infinity"; strtod also hex floats and the locale's decimal point):
// [+|-] (digits [. digits*] | . digits) [(e|E) [+|-] digits]. Returns the length matched.
std::size_t DecimalLength(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t mantissa_digits = 0;
  while (i < s.size() && IsDigit(s[i])) ++i, ++mantissa_digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && IsDigit(s[i])) ++i, ++mantissa_digits;
  }
  if (mantissa_digits == 0) return 0;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    const std::size_t start = j;
    while (j < s.size() && IsDigit(s[j])) ++j;
    if (j == start) return 0;  // "1e", "1e+": no exponent digits
    i = j;
  }
  return i;
}

}  // namespace

std::size_t DecimalPrefixLength(std::string_view text) { return DecimalLength(text); }

std::string FormatRange(const Field& f) {
  std::string unit = f.unit.empty() ? std::string() : " " + std::string(f.unit);
  if (f.min == kLowest && f.max == kHighest) return "any finite value" + unit;
  if (f.max == kHighest) return (f.min_open ? "> " : ">= ") + Shortest(f.min) + unit;
  if (f.min == kLowest) return (f.max_open ? "< " : "<= ") + Shortest(f.max) + unit;
  return std::string(f.min_open ? "(" : "[") + Shortest(f.min) + ", " + Shortest(f.max) + (f.max_open ? ")" : "]") +
         unit;
}

std::string NumberError(const Field& f, std::string_view shown, std::string_view why) {
  const bool two_sided = f.min != kLowest && f.max != kHighest;
  const bool unbounded = f.min == kLowest && f.max == kHighest;
  return (f.where.empty() ? std::string() : std::string(f.where) + ": ") + std::string(f.name) + " must be " +
         (unbounded ? "a finite number" : std::string(two_sided ? "a number in " : "a number ") + FormatRange(f)) +
         ", got " + std::string(shown) + ": " + std::string(why);
}

std::optional<double> TryCheckNumber(double value, const Field& f, std::string& why) {
  if (!std::isfinite(value)) {
    why = "not a finite number";
    return std::nullopt;
  }
  const bool above = f.min_open ? value > f.min : value >= f.min;
  const bool below = f.max_open ? value < f.max : value <= f.max;
  if (!above || !below) {
    why = "out of range";
    return std::nullopt;
  }
  return value == 0.0 ? 0.0 : value;  // -0 -> +0: "-0" never reaches a CSV or a message
}

double CheckNumber(double value, const Field& f) {
  std::string why;
  if (const auto v = TryCheckNumber(value, f, why)) return *v;
  throw std::invalid_argument(NumberError(f, Shortest(value), why));
}

std::optional<double> TryParseDecimal(std::string_view text, std::string& why) {
  const std::string_view s = TrimBlanks(text);
  if (s.empty()) {
    why = "empty";
    return std::nullopt;
  }
  const std::size_t n = DecimalLength(s);
  if (n == 0) {
    why = "not a number";
    return std::nullopt;
  }
  if (n != s.size()) {
    why = QuoteForMessage(s.substr(n)) + " after the number";
    return std::nullopt;
  }
  // from_chars takes no '+': skip it (the grammar above has already vetted the rest).
  const std::size_t skip = s.front() == '+' ? 1 : 0;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data() + skip, s.data() + s.size(), v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) {
    why = "out of range for a double";  // 1e400 or 1e-400
    return std::nullopt;
  }
  if (ec != std::errc() || ptr != s.data() + s.size()) {
    why = "not a number";
    return std::nullopt;
  }
  return v;
}

double ParseNumber(std::string_view text, const Field& f) {
  std::string why;
  const auto v = TryParseDecimal(text, why);
  if (!v) throw std::invalid_argument(NumberError(f, QuoteForMessage(TrimBlanks(text)), why));
  if (const auto checked = TryCheckNumber(*v, f, why)) return *checked;
  throw std::invalid_argument(NumberError(f, QuoteForMessage(TrimBlanks(text)), why));
}

long long ParseInteger(std::string_view text, const Field& f) {
  const std::string_view s = TrimBlanks(text);
  const auto fail = [&](std::string_view why) {
    return std::invalid_argument(NumberError(f, QuoteForMessage(s), why));
  };
  if (s.empty()) throw fail("empty");
  const std::size_t skip = s.front() == '+' ? 1 : 0;
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(s.data() + skip, s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) throw fail("out of range");
  if (ec != std::errc() || ptr != s.data() + s.size() || (skip == 1 && s.size() > 1 && s[1] == '-')) {
    throw fail("not a whole number");
  }
  const auto d = static_cast<double>(v);
  std::string why;
  if (!TryCheckNumber(d, f, why)) throw fail(why);
  return v;
}

std::uint64_t ParseUnsigned64(std::string_view text, std::string_view name, std::string_view where) {
  const std::string_view s = TrimBlanks(text);
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
    throw std::invalid_argument((where.empty() ? std::string() : std::string(where) + ": ") + std::string(name) +
                                " must be a whole number from 0 to 18446744073709551615, got " + QuoteForMessage(s));
  }
  return v;
}

std::uint64_t CheckRowCount(double span, double step, std::string_view what, std::string_view where,
                            std::uint64_t max_rows) {
  const std::string prefix = where.empty() ? std::string() : std::string(where) + ": ";
  if (!(std::isfinite(span) && span >= 0.0 && std::isfinite(step) && step > 0.0)) {
    throw std::invalid_argument(prefix + std::string(what) + ": the span must be finite and >= 0 and the step > 0");
  }
  const double rows = std::floor(span / step + 1e-9) + 1.0;
  if (rows > static_cast<double>(max_rows)) {
    throw std::invalid_argument(fmt::format("{}{} is {:.0f} rows; at most {} rows are written (a longer step or a "
                                            "shorter span)",
                                            prefix, what, rows, max_rows));
  }
  return static_cast<std::uint64_t>(rows);
}

}  // namespace tiltops::util
