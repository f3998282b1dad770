#include "console/canvas.hpp"

#include <algorithm>

namespace tiltops::console {

Canvas::Canvas(int width, int height)
    : width_(std::max(0, width)), height_(std::max(0, height)),
      cells_(static_cast<size_t>(width_) * static_cast<size_t>(height_)) {}

void Canvas::Clear() { std::fill(cells_.begin(), cells_.end(), Cell{}); }

void Canvas::PutChar(int x, int y, char32_t ch, Style style) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  cells_[static_cast<size_t>(y * width_ + x)] = {ch, style};
}

int Canvas::Put(int x, int y, std::string_view utf8, Style style, int max_width) {
  int n = 0;
  for (size_t i = 0; i < utf8.size();) {  // decoded as it goes: no string per Put
    if (n >= max_width) break;
    char32_t c = NextUtf8(utf8, i);
    if (c == U'\t' || c == U'\n' || c < 0x20) c = U' ';
    PutChar(x + n, y, c, style);
    ++n;
  }
  return n;
}

void Canvas::Fill(const Rect& r, char32_t ch, Style style) {
  for (int y = r.y; y < r.bottom(); ++y) {
    for (int x = r.x; x < r.right(); ++x) PutChar(x, y, ch, style);
  }
}

void Canvas::Restyle(const Rect& r, Style style) {
  for (int y = std::max(0, r.y); y < std::min(height_, r.bottom()); ++y) {
    for (int x = std::max(0, r.x); x < std::min(width_, r.right()); ++x) {
      cells_[static_cast<size_t>(y * width_ + x)].style = style;
    }
  }
}

std::string Canvas::RowText(int y) const {
  std::string s;
  if (y < 0 || y >= height_) return s;
  for (int x = 0; x < width_; ++x) AppendUtf8(s, at(x, y).ch);
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::string Canvas::Text() const {
  std::string s;
  for (int y = 0; y < height_; ++y) {
    s += RowText(y);
    s += '\n';
  }
  return s;
}

char32_t NextUtf8(std::string_view s, size_t& i) {
  const auto b = static_cast<unsigned char>(s[i]);
  const int len = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xe ? 3 : (b >> 3) == 0x1e ? 4 : 0;
  if (len == 0 || i + static_cast<size_t>(len) > s.size()) {
    ++i;
    return U'?';  // invalid byte: show it, do not stop
  }
  char32_t c = len == 1 ? b : len == 2 ? (b & 0x1f) : len == 3 ? (b & 0x0f) : (b & 0x07);
  for (int k = 1; k < len; ++k) {
    const auto cb = static_cast<unsigned char>(s[i + static_cast<size_t>(k)]);
    if ((cb & 0xc0) != 0x80) {
      ++i;
      return U'?';
    }
    c = (c << 6) | (cb & 0x3f);
  }
  i += static_cast<size_t>(len);
  return c;
}

std::u32string DecodeUtf8(std::string_view s) {
  std::u32string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size();) out += NextUtf8(s, i);
  return out;
}

void AppendUtf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xc0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3f));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xe0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (c & 0x3f));
  } else {
    out += static_cast<char>(0xf0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3f));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (c & 0x3f));
  }
}

int Columns(std::string_view s) {
  int n = 0;
  for (char c : s) {
    if ((static_cast<unsigned char>(c) & 0xc0) != 0x80) ++n;
  }
  return n;
}

std::string Clip(std::string_view s, int width) {
  if (width <= 0) return {};
  int n = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    if ((static_cast<unsigned char>(s[i]) & 0xc0) != 0x80) {
      if (n == width) return std::string(s.substr(0, i));
      ++n;
    }
  }
  return std::string(s);
}

std::string Fit(std::string_view s, int width, bool utf8) {
  if (width <= 0) return {};
  const int cols = Columns(s);
  if (cols <= width) return std::string(s) + std::string(static_cast<size_t>(width - cols), ' ');
  return Clip(s, width - 1) + (utf8 ? "…" : "~");
}

const Glyphs& GlyphsFor(bool utf8) {
  static const Glyphs kUnicode{true, "°", "─", "│", "▶", "‖", "⇥", "✓", "✗", "▸", "·", "→", "…", "−", "±", "σ",
                               "×", "●", "━", "─", "┼", "├", "┤", "N·m·s"};
  static const Glyphs kAscii{false, "deg", "-", "|", ">", "||", ">|", "ok", "X", ">", ".", "->", "~", "-", "+/-",
                             "sd", "x", "o", "=", "-", "+", "[", "]", "Nms"};
  return utf8 ? kUnicode : kAscii;
}

}  // namespace tiltops::console
