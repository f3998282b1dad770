// The one grammar for durations and time tags, shared by the command line (`--duration`),
// scenarios (`duration = "3d"`), the operator language (`insert +00:30:00 ...`, `at 1.5h`)
// and procedures (`wait_until("1d06:00:00")`), so that none of them can accept what another
// refuses.
//
//   DURATION  = NUMBER [blanks] [UNIT]        "90", "90s", "90 s", "15m", "1.5h", "2d", "1e3"
//             | [DAYSd]HH:MM:SS[.frac]        "01:30:00", "1d01:00:00", "25:00:00"
//   UNIT      = s | m | h | d                 (none: seconds)
//   TIME TAG  = DURATION                      seconds since the run start
//             | "+" DURATION                  relative to now
//   UTC       = YYYY-MM-DDTHH:MM:SS[.frac]Z   an ISO 8601 instant (scenario epochs)
//
// The range rule: a duration is a finite number of seconds in [0, 3650 d] (ten years of
// 2-s frames is already 160 million rows: beyond that it is a typo); a time tag is ≥ 0
// and at most 3650 d after the run start. Every refusal is a std::invalid_argument whose
// text comes from the functions below, so the same input gets the same words everywhere.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace tiltops::util {

struct Field;  // util/number.hpp

inline constexpr double kMaxDuration_s = 3650.0 * 86400.0;

// Seconds, or nullopt with `why` set to the reason in words ("it is negative", "it is
// longer than 3650 days", "unknown unit \"x\" (...)").
std::optional<double> TryParseDuration(std::string_view text, std::string& why);
// Seconds; throws std::invalid_argument
//   duration "1e300d": it is longer than 3650 days (expected e.g. "90", "90s", "15m", "6h", "1.5d")
double ParseDuration(std::string_view text);
// A duration given as a number of seconds (a scenario's `at = 3600`): the same range rule
// as the text form (finite, >= 0, at most 3650 d; -0 is 0), nullopt with `why` set.
std::optional<double> TryCheckDuration(double seconds, std::string& why);
// ParseDuration, then the field's own range in seconds (a step: Field{"--step", "s", 1,
// 86400, "ephemeris"}); throws std::invalid_argument with NumberError's words.
double ParseDuration(std::string_view text, const Field& field);
// The message ParseDuration throws for `text` refused because of `why`.
std::string DurationError(std::string_view text, std::string_view why);

// Seconds since the run start; `now_s` anchors the "+" form. Throws std::invalid_argument:
// a relative tag with ParseDuration's message for what follows the '+', a negative one with
//   negative time "-1d01:00:00" (time tags count from the run start; "+00:30:00" is from now)
double ParseTimeTag(std::string_view text, double now_s);

// "00:00:00", "01:30:00", "1d01:02:03", "-00:05:00" (whole seconds, rounded down; "--:--:--"
// for a non-finite value). ParseTimeTag(FormatClock(t), 0) == floor(t) for t >= 0.
std::string FormatClock(double seconds);
// Short human text: "45 s", "15 min", "1.5 h", "2.0 d".
std::string FormatDurationShort(double seconds);

// "2026-03-20T12:00:00Z" or "...:00.25Z" -> seconds since 1970-01-01T00:00:00Z (proleptic
// Gregorian, no leap seconds): the one UTC reader (scenario epochs, OEM/OPM files, the CLI).
// TryParseUtc sets `why` ("day 30 does not exist in month 2 (no such day in 2026)", "month 13
// does not exist", "it must end in Z (UTC)", ...); ParseUtc throws std::invalid_argument
//   UTC time "2026-13-01T00:00:00Z": month 13 does not exist (expected YYYY-MM-DDTHH:MM:SSZ, ...)
std::optional<double> TryParseUtc(std::string_view text, std::string& why);
double ParseUtc(std::string_view text);
// Whole seconds (rounded down): "2026-03-20T12:00:00Z".
std::string FormatUtc(double unix_s);

// Days since 1970-01-01 of a proleptic Gregorian date, and back.
struct CivilDate {
  long long year = 1970, month = 1, day = 1;
};
long long DaysFromCivil(long long year, long long month, long long day);
CivilDate CivilFromDays(long long days);

// `text` in double quotes for a message, cut after 64 characters ("…" marks the cut) and
// with control characters shown as \xNN, so a hostile value never floods the terminal.
std::string QuoteForMessage(std::string_view text);

}  // namespace tiltops::util
