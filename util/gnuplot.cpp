// gnuplot quoting (see gnuplot.hpp).
#include "util/gnuplot.hpp"

#include <cstdio>
#include <stdexcept>

namespace tiltops::util {
namespace {

bool IsControl(char ch) {
  const auto u = static_cast<unsigned char>(ch);
  return u < 0x20 || u == 0x7f;
}

// At most ~100 characters of a value for a message, with its length when cut.
std::string Shown(std::string_view s) {
  std::string out;
  for (char ch : s.substr(0, 100)) {
    if (IsControl(ch)) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(ch)));
      out += buf;
    } else {
      out += ch;
    }
  }
  if (s.size() > 100) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}

}  // namespace

std::string GnuplotString(std::string_view text) {
  if (text.find('\0') != std::string_view::npos) {
    throw std::invalid_argument("gnuplot text \"" + Shown(text) + "\": holds a NUL byte");
  }
  std::string out;
  std::string piece;  // the current single-quoted piece, without its quotes
  bool open = false;
  const auto close = [&] {
    if (!open) return;
    if (!out.empty()) out += '.';
    out += "'" + piece + "'";
    piece.clear();
    open = false;
  };
  for (char ch : text) {
    if (IsControl(ch) || std::string_view("'\"`@#\\").find(ch) != std::string_view::npos) {
      // gnuplot scans a line for `command`, @macro and # comments before it parses it, and
      // its scanner loses track of quotes around a doubled '' or a "'" piece (then a later
      // @x or `...` is outside quotes to it). So none of these characters is ever written
      // as itself: each is an octal escape piece "\ooo", like a control character, and a
      // single-quoted piece holds nothing that scanner acts on.
      close();
      char buf[8];
      std::snprintf(buf, sizeof buf, "\"\\%03o\"", static_cast<unsigned>(static_cast<unsigned char>(ch)));
      if (!out.empty()) out += '.';
      out += buf;
      continue;
    }
    open = true;
    piece += ch;
  }
  close();
  return out.empty() ? "''" : out;
}

std::string GnuplotPath(std::string_view path, std::string_view what) {
  for (char ch : path) {
    if (IsControl(ch) || ch == '\0') {
      throw std::invalid_argument(std::string(what) + " \"" + Shown(path) +
                                  "\": a file name for gnuplot must not hold control characters (newline, tab, NUL)");
    }
  }
  return GnuplotString(path);
}

std::string GnuplotComment(std::string_view text) {
  std::string out;
  for (char ch : text) out += IsControl(ch) ? '?' : ch;
  if (!out.empty() && out.back() == '\\') out += ' ';
  return out;
}

ChildResult RunGnuplot(const std::string& script, const std::string& cwd) {
  // A script named "-x.gp" is a file, not an option.
  return RunCaptured({"gnuplot", !script.empty() && script.front() == '-' ? "./" + script : script}, cwd);
}

}  // namespace tiltops::util
