#include "station/canvas_codec.hpp"

#include <array>
#include <charconv>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "station/protocol.hpp"

namespace tiltops::station {
namespace {

bool SameRow(const console::Canvas& a, const console::Canvas& b, int y) {
  for (int x = 0; x < a.width(); ++x) {
    if (!(a.at(x, y) == b.at(x, y))) return false;
  }
  return true;
}

// A code point as JSON string text: UTF-8 except the quote, the backslash and control
// characters; what is not a Unicode scalar value (a surrogate, past U+10FFFF) is U+FFFD.
void AppendJsonChar(std::string& out, char32_t c) {
  if (c == U'"' || c == U'\\') {
    out += '\\';
    out += static_cast<char>(c);
  } else if (c < 0x20 || c == 0x7f) {
    out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
  } else if ((c >= 0xd800 && c <= 0xdfff) || c > 0x10ffff) {
    console::AppendUtf8(out, U'\ufffd');
  } else {
    console::AppendUtf8(out, c);
  }
}

// [y,[[style,"text"],...]]: a row as runs of one style.
void AppendInt(std::string& out, int v) {
  std::array<char, 16> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), r.ptr);
}

void AppendRow(std::string& out, const console::Canvas& c, int y) {
  out += '[';
  AppendInt(out, y);
  out += ",[";
  int x = 0;
  while (x < c.width()) {
    const console::Style style = c.at(x, y).style;
    if (x > 0) out += ',';
    out += '[';
    AppendInt(out, static_cast<int>(style));
    out += ",\"";
    for (; x < c.width() && c.at(x, y).style == style; ++x) AppendJsonChar(out, c.at(x, y).ch);
    out += "\"]";
  }
  out += "]]";
}

}  // namespace

// Written as text, not built as a JSON value and dumped: every station's screen goes through
// it (issue 29's eight stations), and the value's allocations were a third of a station's
// frame. tests/station/protocol_test.cpp reads it back with the JSON parser.
std::string EncodeFrameText(const console::Canvas& now, const console::Canvas* before, int* rows) {
  const bool full = before == nullptr || before->width() != now.width() || before->height() != now.height();
  std::string out = fmt::format(R"({{"type":"frame","width":{},"height":{},"full":{},"rows":[)", now.width(), now.height(),
                                full ? "true" : "false");
  int n = 0;
  for (int y = 0; y < now.height(); ++y) {
    if (!full && SameRow(now, *before, y)) continue;
    if (n++ > 0) out += ',';
    AppendRow(out, now, y);
  }
  out += "]}";
  if (rows != nullptr) *rows = n;
  return out;
}

nlohmann::json EncodeFrame(const console::Canvas& now, const console::Canvas* before) {
  return nlohmann::json::parse(EncodeFrameText(now, before));
}

void ApplyFrame(const nlohmann::json& frame, console::Canvas& canvas) {
  const int w = IntField(frame, "width", 1, kMaxScreenWidth), h = IntField(frame, "height", 1, kMaxScreenHeight);
  const auto full = frame.find("full");
  const auto rows = frame.find("rows");
  if (full == frame.end() || !full->is_boolean()) throw std::invalid_argument("station frame: \"full\" must be true or false");
  if (rows == frame.end() || !rows->is_array()) throw std::invalid_argument("station frame: \"rows\" must be an array");
  if (*full || canvas.width() != w || canvas.height() != h) canvas = console::Canvas(w, h);
  for (const nlohmann::json& row : *rows) {
    if (!row.is_array() || row.size() != 2 || !row[0].is_number_integer() || !row[1].is_array()) {
      throw std::invalid_argument("station frame: a row must be [y, [[style, text], ...]]");
    }
    const auto y = row[0].get<long long>();
    if (y < 0 || y >= h) throw std::invalid_argument(fmt::format("station frame: row {} is outside 0..{}", y, h - 1));
    canvas.Fill({0, static_cast<int>(y), w, 1});
    int x = 0;
    for (const nlohmann::json& run : row[1]) {
      if (!run.is_array() || run.size() != 2 || !run[0].is_number_integer() || !run[1].is_string()) {
        throw std::invalid_argument("station frame: a run must be [style, text]");
      }
      const auto style = run[0].get<long long>();
      if (style < 0 || style >= static_cast<long long>(console::Style::kCount)) {
        throw std::invalid_argument(fmt::format("station frame: style {} is not one of 0..{}", style,
                                                static_cast<int>(console::Style::kCount) - 1));
      }
      x += canvas.Put(x, static_cast<int>(y), run[1].get_ref<const std::string&>(), static_cast<console::Style>(style));
    }
  }
}

}  // namespace tiltops::station
