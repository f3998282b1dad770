#include "console/panel_view.hpp"

#include <algorithm>

namespace tiltops::console {

void DrawPanelTitle(Canvas& canvas, const Rect& r, const std::string& title, bool focused, const Glyphs& g,
                    const std::string& extra, Style extra_style) {
  if (r.empty()) return;
  const Style style = focused ? Style::kTitleFocus : Style::kTitle;
  for (int x = r.x; x < r.right(); ++x) canvas.Put(x, r.y, g.hline, Style::kTitle, 1);
  int x = r.x;
  x += canvas.Put(x, r.y, g.hline, Style::kTitle, 1);
  // The rule's last dash stays (issue 28): a title is never run into the panel beside it.
  x += canvas.Put(x, r.y, " " + title + " ", style, std::max(0, r.right() - 1 - x));
  if (!extra.empty() && x + 4 < r.right()) {
    x += canvas.Put(x, r.y, g.hline, Style::kTitle, 1);
    const int room = r.right() - 1 - x;
    const std::string e = " " + extra + " ";
    canvas.Put(x, r.y, Columns(e) <= room ? e : Fit(e, room, g.utf8), extra_style, room);
  }
}

int ClampScroll(int scroll, int rows, int visible) { return std::clamp(scroll, 0, std::max(0, rows - visible)); }

RowWriter& RowWriter::Col(const std::string& text, int width, Style style, bool utf8) {
  const int w = std::min(width, right_ - x_);
  if (w > 0) canvas_.Put(x_, y_, Fit(text, w, utf8), style, w);
  x_ += width + 1;
  return *this;
}

RowWriter& RowWriter::Rest(const std::string& text, Style style, bool utf8) {
  const int w = right_ - x_;
  if (w > 0) canvas_.Put(x_, y_, Fit(text, w, utf8), style, w);
  x_ = right_;
  return *this;
}

}  // namespace tiltops::console
