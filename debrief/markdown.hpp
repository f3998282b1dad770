// Text from a journal into Markdown (issue 29): the journal is hostile input, so every text
// taken from it (an alarm, an operator's line, a procedure's name) goes through Md(), which
// escapes what Markdown or HTML would read as markup and what would break a table.
#pragma once

#include <string>
#include <string_view>

namespace tiltops::debrief {

// `text` as literal Markdown text, safe in a table cell: \ ` * _ { } [ ] < > # ! | ~ and $
// escaped, control characters (a newline, a tab, ESC) shown as a blank, at most `max_chars`
// characters (UTF-8; cut before a character, "…" appended).
std::string Md(std::string_view text, std::size_t max_chars = 400);
// `text` for inside a code span (`...`, outside tables): backquotes shown as ', control
// characters as a blank, cut as Md; nothing else is markup there.
std::string MdCode(std::string_view text, std::size_t max_chars = 200);
// A simulated time: "06:00:06" (util::FormatClock; "—" for NaN).
std::string Clock(double t_s);
// A length of time: "6 s", "120 s", "12.5 min", "3.25 h" (seconds below 10 min) ("—" for NaN).
std::string Span(double s);
// A number with `decimals`, "—" for NaN.
std::string Num(double v, int decimals);

}  // namespace tiltops::debrief
