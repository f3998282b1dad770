// The one parse-and-bound path for numbers from every source (issue 26): command-line
// options, scenario fields, OPM/OEM values, operator and instructor lines, procedure
// arguments and campaign files. A number is taken only when it is finite and inside the
// range its field documents, so that `1e300`, `nan`, `inf` or a step of 1e-300 s is refused
// where it comes in, with the same words whatever the source:
//
//   ephemeris: --days must be a number in (0, 3650] d, got "1e300": out of range
//   ops.txt:3: pivot step must be a number in [-90, 90] deg, got "nan": not a number
//
// The text grammar (ParseNumber) is plain decimal: [+|-]digits[.digits][e[+|-]digits], with
// surrounding blanks ignored. Not numbers: "", "12abc", "0x1p3" (hex floats), "inf", "nan",
// "1,5". `-0` reads as 0 (a field whose minimum is 0 takes it, and it prints as 0).
//
// Outputs sized by two numbers (a span over a step) are bounded before the first byte is
// written: CheckRowCount refuses a table of more than kMaxTableRows rows, naming the limit.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace tiltops::util {

// A field's name, unit and documented range, and where the value came from (the message's
// prefix: a command "ephemeris", a "file:line", a "scenario FILE"; empty: no prefix).
struct Field {
  std::string_view name;   // "--days", "faults[2].at", "pivot step"
  std::string_view unit;   // "d", "s", "deg", "" (dimensionless)
  double min = -std::numeric_limits<double>::max();
  double max = std::numeric_limits<double>::max();
  std::string_view where;  // "ephemeris", "ops.txt:3", "" (no prefix)
  bool min_open = false;   // (min, ...: min itself is refused (a step, a period: > 0)
  bool max_open = false;   // ..., max): max itself is refused

  // Any finite value.
  constexpr Field(std::string_view name_, std::string_view unit_) : name(name_), unit(unit_) {}
  constexpr Field(std::string_view name_, std::string_view unit_, double min_, double max_,
                  std::string_view where_ = {}, bool min_open_ = false, bool max_open_ = false)
      : name(name_), unit(unit_), min(min_), max(max_), where(where_), min_open(min_open_), max_open(max_open_) {}
};

// "[0, 3650] d", "(0, 1e+06]", "[-360, 360] deg".
std::string FormatRange(const Field& field);

// The value, or nullopt with `why` set ("not a finite number", "out of range").
// -0 becomes +0.
std::optional<double> TryCheckNumber(double value, const Field& field, std::string& why);
// The value (-0 as +0); throws std::invalid_argument
//   WHERE: NAME must be a number in [min, max] UNIT, got VALUE: out of range
double CheckNumber(double value, const Field& field);

// Text -> a finite double by the grammar above, no range: nullopt with `why` set.
std::optional<double> TryParseDecimal(std::string_view text, std::string& why);
// How many leading characters of `text` are a number of the grammar above (0: none), so a
// reader of "NUMBER UNIT" (the time grammar) takes numbers by the same rule.
std::size_t DecimalPrefixLength(std::string_view text);
// Text -> a number of the field's range; throws std::invalid_argument
//   WHERE: NAME must be a number in [min, max] UNIT, got "12abc": "abc" after the number
double ParseNumber(std::string_view text, const Field& field);
// A whole number of the field's range (no fraction, no exponent: "12", "-3", "+7").
long long ParseInteger(std::string_view text, const Field& field);
// An unsigned 64-bit whole number (a seed): all of 0 .. 2^64-1, nothing else.
std::uint64_t ParseUnsigned64(std::string_view text, std::string_view name, std::string_view where);

// The message CheckNumber/ParseNumber throw, for a value shown as `shown` (already quoted
// or formatted) and refused because `why`.
std::string NumberError(const Field& field, std::string_view shown, std::string_view why);

// The most rows a generated table may have (ephemeris, reference, forecast, an OEM, a
// telemetry table): a million rows is already ~100 MB of CSV.
inline constexpr std::uint64_t kMaxTableRows = 1'000'000;

// The number of rows floor(span / step) + 1 of a table sampled every `step` over `span`
// (both in the step field's unit), refused (std::invalid_argument) when above max_rows:
//   ephemeris: --days 3650 at --step 1 s is 315360001 rows; at most 1000000 rows are
//   written (a longer step or a shorter span)
std::uint64_t CheckRowCount(double span, double step, std::string_view what, std::string_view where,
                            std::uint64_t max_rows = kMaxTableRows);

}  // namespace tiltops::util
