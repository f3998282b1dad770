#include "debrief/markdown.hpp"

#include <cmath>

#include <fmt/format.h>

#include "util/time_grammar.hpp"

namespace tiltops::debrief {

std::string Md(std::string_view text, std::size_t max_chars) {
  std::string out;
  std::size_t taken = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c & 0xC0) != 0x80) {  // a character's first byte: count it, or cut before it
      if (taken == max_chars) {
        out += "…";
        break;
      }
      ++taken;
    }
    if (c < 0x20 || c == 0x7F) {
      out += ' ';
    } else if (std::string_view("\\`*_{}[]<>#!|~$").find(static_cast<char>(c)) != std::string_view::npos) {
      out += '\\';
      out += static_cast<char>(c);
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

std::string MdCode(std::string_view text, std::size_t max_chars) {
  std::string out;
  std::size_t taken = 0;
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if ((c & 0xC0) != 0x80) {  // a character's first byte: count it, or cut before it
      if (taken == max_chars) {
        out += "…";
        break;
      }
      ++taken;
    }
    out += c < 0x20 || c == 0x7F ? ' ' : ch == '`' ? '\'' : ch;
  }
  return out;
}

std::string Clock(double t_s) { return std::isfinite(t_s) ? util::FormatClock(t_s) : "—"; }

std::string Span(double s) {
  if (!std::isfinite(s)) return "—";
  if (std::abs(s) < 600.0) return fmt::format("{:.0f} s", s);
  if (std::abs(s) < 7200.0) return fmt::format("{:.1f} min", s / 60.0);
  return fmt::format("{:.2f} h", s / 3600.0);
}

std::string Num(double v, int decimals) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "—"; }

}  // namespace tiltops::debrief
