// What every panel shares: a title line "─ Title ─── extra ─" (highlighted when the panel
// has the focus) and a clamp of the operator's scroll to the rows there are.
#pragma once

#include <string>

#include "console/canvas.hpp"

namespace tiltops::console {

void DrawPanelTitle(Canvas& canvas, const Rect& r, const std::string& title, bool focused, const Glyphs& g,
                    const std::string& extra = {}, Style extra_style = Style::kTitle);
// First row to show of `rows` rows in `visible` lines, scrolled by `scroll` (clamped).
int ClampScroll(int scroll, int rows, int visible);

// Writes fixed-width columns left to right on one row.
class RowWriter {
 public:
  RowWriter(Canvas& canvas, int x, int y, int right) : canvas_(canvas), x_(x), y_(y), right_(right) {}
  // A column `width` wide (clipped at the panel's right edge) plus one blank.
  RowWriter& Col(const std::string& text, int width, Style style = Style::kNormal, bool utf8 = true);
  // The rest of the row.
  RowWriter& Rest(const std::string& text, Style style = Style::kNormal, bool utf8 = true);
  int x() const { return x_; }

 private:
  Canvas& canvas_;
  int x_, y_, right_;
};

}  // namespace tiltops::console
