// The characters the number and time grammars skip or read (util/number.cpp,
// util/time_grammar.cpp): one definition of a blank and a digit, and the trim both use.
#pragma once

#include <string_view>

namespace tiltops::util {

inline bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
inline bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// `s` without leading and trailing blanks.
inline std::string_view TrimBlanks(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace tiltops::util
