// A character grid the views draw into: one styled code point per cell. It knows nothing
// of curses (terminal.cpp draws it), so every view is testable as text. Every glyph the
// views use is one column wide (box drawing, braille, Greek letters, arrows).
#pragma once

#include <climits>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tiltops::console {

enum class Style : std::uint8_t {
  kNormal,
  kDim,
  kBold,
  kTitle,       // a panel's title line
  kTitleFocus,  // the focused panel's title line
  kHeader,      // the top bar
  kGood,
  kWarn,
  kAlarm,       // a red alarm, a value beyond its red limit
  kCaution,     // a yellow alarm, a value beyond its yellow limit
  kEst,         // the estimate (EKF)
  kRef,         // the reference
  kTruth,       // instructor-only truth
  kOperator,    // operator actions and commands
  kSelected,    // the current line (procedure source) or selection
  kInput,       // the command line
  kError,
  kKey,         // a key name in hints and help
  kCount
};

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
  bool empty() const { return w <= 0 || h <= 0; }
  int right() const { return x + w; }
  int bottom() const { return y + h; }
  // The part below the first n rows.
  Rect Below(int n) const { return {x, y + n, w, h - n}; }
};

struct Cell {
  char32_t ch = U' ';
  Style style = Style::kNormal;
  bool operator==(const Cell&) const = default;
};

class Canvas {
 public:
  Canvas(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }

  void Clear();
  // Writes UTF-8 text from (x, y), clipped to the canvas and to max_width columns.
  // Returns the number of columns written (clipped ones included).
  int Put(int x, int y, std::string_view utf8, Style style = Style::kNormal, int max_width = INT_MAX);
  void PutChar(int x, int y, char32_t ch, Style style = Style::kNormal);
  void Fill(const Rect& r, char32_t ch = U' ', Style style = Style::kNormal);
  void Restyle(const Rect& r, Style style);
  const Cell& at(int x, int y) const { return cells_[static_cast<size_t>(y * width_ + x)]; }

  std::string RowText(int y) const;  // UTF-8, trailing blanks removed
  std::string Text() const;          // all rows, '\n'-separated, trailing blanks removed

 private:
  int width_, height_;
  std::vector<Cell> cells_;
};

std::u32string DecodeUtf8(std::string_view s);
// The code point at s[i] (i < s.size()), i moved past it; an invalid byte is '?', one byte.
char32_t NextUtf8(std::string_view s, size_t& i);
void AppendUtf8(std::string& out, char32_t c);
// Columns a UTF-8 string takes (one per code point: the views use single-width glyphs).
int Columns(std::string_view s);
// Exactly `width` columns: truncated with an ellipsis mark or padded with blanks.
std::string Fit(std::string_view s, int width, bool utf8 = true);
// The first `width` columns (no padding, no mark).
std::string Clip(std::string_view s, int width);

// Glyphs with an ASCII fallback for terminals whose locale is not UTF-8.
struct Glyphs {
  bool utf8;
  const char* deg;        // "°" / "deg"
  const char* hline;      // "─" / "-"
  const char* vline;      // "│" / "|"
  const char* run;        // "▶" / ">"
  const char* pause;      // "‖" / "||"
  const char* next;       // "⇥" / ">|"
  const char* pass;       // "✓" / "ok"
  const char* fail;       // "✗" / "X"
  const char* current;    // "▸" / ">"
  const char* pending;    // "·" / "."
  const char* arrow;      // "→" / "->"
  const char* ellipsis;   // "…" / "~"
  const char* minus;      // "−" / "-"
  const char* pm;         // "±" / "+/-"
  const char* sigma;      // "σ" / "sd"
  const char* times;      // "×" / "x"
  const char* marker;     // "●" / "o"
  const char* gauge;      // "━" / "="
  const char* gauge_empty;// "─" / "-"
  const char* center;     // "┼" / "+"
  const char* left_end;   // "├" / "["
  const char* right_end;  // "┤" / "]"
  const char* nms;        // "N·m·s" / "Nms"
};
const Glyphs& GlyphsFor(bool utf8);

}  // namespace tiltops::console
