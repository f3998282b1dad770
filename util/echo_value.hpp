// How a refusal shows a value the user gave (issue 26): at most kEchoMaxChars characters,
// control characters and bytes that are not printable escaped (\n, \t, \0, \x1b), and,
// when the value was cut, its length: `'AAAA…' (10485760 bytes)`. A 10-MiB token in a
// scenario is reported in a line, not echoed as 10 MB of stderr.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace tiltops::util {

inline constexpr std::size_t kEchoMaxChars = 100;

// The value quoted in single quotes, escaped and cut as above.
std::string EchoValue(std::string_view value);
// The same with another quote character and limit (QuoteForMessage: '"', 64).
std::string EchoValue(std::string_view value, char quote, std::size_t max_chars);
// `text` with control characters and the backslash escaped, not cut (for a caller's own cut).
std::string EscapeText(std::string_view text);
// The same without the quotes (for paths at the head of a message: "PATH: ...").
std::string EchoPath(std::string_view path);

// A whole error message bounded for stderr: at most `max_bytes` (default 64 KiB), cut with
// a note of the full length. The last guard in main; values should already be echoed.
std::string BoundMessage(std::string_view message, std::size_t max_bytes = 64 * 1024);

}  // namespace tiltops::util
