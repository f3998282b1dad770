#include "util/echo_value.hpp"

#include <fmt/format.h>

namespace tiltops::util {
namespace {

// Appends `c` as itself or as an escape: control characters (C0 and DEL) and the backslash
// are escaped; bytes >= 0x80 pass (UTF-8 text).
void AppendEscaped(std::string& out, unsigned char c) {
  switch (c) {
    case '\n': out += "\\n"; return;
    case '\r': out += "\\r"; return;
    case '\t': out += "\\t"; return;
    case '\\': out += "\\\\"; return;
    default: break;
  }
  if (c < 0x20 || c == 0x7f) {
    out += fmt::format("\\x{:02x}", static_cast<unsigned>(c));
  } else {
    out += static_cast<char>(c);
  }
}

// The first `max_chars` bytes of `value` escaped (never ending inside a UTF-8 character),
// and whether it was cut.
std::string Escape(std::string_view value, std::size_t max_chars, bool& cut) {
  std::size_t end = value.size();
  cut = value.size() > max_chars;
  if (cut) {
    end = max_chars;
    while (end > 0 && (static_cast<unsigned char>(value[end]) & 0xC0u) == 0x80u) --end;
  }
  std::string out;
  out.reserve(end + 16);
  for (std::size_t i = 0; i < end; ++i) AppendEscaped(out, static_cast<unsigned char>(value[i]));
  return out;
}

}  // namespace

std::string EchoValue(std::string_view value, char quote, std::size_t max_chars) {
  bool cut = false;
  std::string out(1, quote);
  out += Escape(value, max_chars, cut);
  if (cut) return out + fmt::format("…{} ({} bytes)", quote, value.size());
  return out + quote;
}

std::string EscapeText(std::string_view text) {
  bool cut = false;
  return Escape(text, text.size(), cut);
}

std::string EchoValue(std::string_view value) { return EchoValue(value, '\'', kEchoMaxChars); }

std::string EchoPath(std::string_view path) {
  bool cut = false;
  std::string out = Escape(path, kEchoMaxChars, cut);
  if (cut) out += fmt::format("… ({} bytes)", path.size());
  return out;
}

std::string BoundMessage(std::string_view message, std::size_t max_bytes) {
  if (message.size() <= max_bytes) return std::string(message);
  std::size_t end = max_bytes;
  while (end > 0 && (static_cast<unsigned char>(message[end]) & 0xC0u) == 0x80u) --end;
  return fmt::format("{} … (message cut: {} bytes)", message.substr(0, end), message.size());
}

}  // namespace tiltops::util
