#include "console/chart_view.hpp"

#include <algorithm>
#include <cstdint>

#include <fmt/format.h>

#include "console/panel_view.hpp"

namespace tiltops::console {
namespace {

// Braille dot bits by (column 0/1, row 0..3) within a cell (Unicode U+2800 block).
constexpr std::uint8_t kBrailleBit[2][4] = {{0x01, 0x02, 0x04, 0x40}, {0x08, 0x10, 0x20, 0x80}};

int Priority(Style s) {
  switch (s) {
    case Style::kEst: return 3;
    case Style::kTruth: return 2;
    case Style::kRef: return 1;
    default: return 0;
  }
}

char AsciiMark(Style s) {
  switch (s) {
    case Style::kRef: return '.';
    case Style::kTruth: return '+';
    default: return '*';
  }
}

std::string Label(double v) {
  const double a = std::abs(v);
  return fmt::format("{:+.{}f}", v, a >= 10 ? 1 : a >= 1 ? 2 : 3);
}

}  // namespace

int ChartDataColumns(const Rect& charts, bool utf8) {
  return std::max(1, (charts.w - kChartGutter) * (utf8 ? 2 : 1));
}

void DrawCharts(Canvas& canvas, const Rect& r, const std::vector<ChartModel>& charts, double window_s,
                const Glyphs& g) {
  if (r.empty()) return;
  const std::string title = (r.w >= 50 ? "Charts, last " : "last ") + WindowName(window_s) + (r.w >= 50 ? " ([ ])" : "");
  DrawPanelTitle(canvas, r, title, false, g);
  // Legend after the title, each mark in its series' style.
  bool truth = false;
  for (const ChartModel& c : charts) {
    for (const SeriesModel& s : c.series) truth = truth || s.style == Style::kTruth;
  }
  int x = r.x + 1 + Columns(title) + 3;
  const std::string mark = g.utf8 ? "⣀⣀" : "";
  const std::pair<const char*, Style> items[] = {{"ref", Style::kRef}, {"est", Style::kEst}, {"truth", Style::kTruth}};
  bool legend = false;
  for (const auto& [name, st] : items) {
    if (st == Style::kTruth && !truth) continue;
    if (x + 8 >= r.right()) break;
    x += canvas.Put(x, r.y, std::string(" ") + name + " ", Style::kDim);
    x += canvas.Put(x, r.y, g.utf8 ? mark : std::string(2, AsciiMark(st)), st);
    legend = true;
  }
  if (legend && x < r.right()) canvas.PutChar(x, r.y, U' ', Style::kTitle);
  const Rect area = r.Below(1);
  if (area.empty() || charts.empty()) return;
  const int n = static_cast<int>(charts.size());
  int y = area.y;
  for (int i = 0; i < n; ++i) {
    const int h = area.h / n + (i < area.h % n ? 1 : 0);
    DrawChart(canvas, {area.x, y, area.w, h}, charts[static_cast<size_t>(i)], g);
    y += h;
  }
}

void DrawChart(Canvas& canvas, const Rect& r, const ChartModel& chart, const Glyphs& g) {
  if (r.empty()) return;
  const int pw = r.w - kChartGutter;  // plot columns (cells)
  const int ph = r.h;
  double lo = kNoValue, hi = kNoValue;
  for (const SeriesModel& s : chart.series) {
    for (size_t i = 0; i < s.lo.size(); ++i) {
      if (std::isnan(s.lo[i])) continue;
      lo = std::isnan(lo) ? s.lo[i] : std::min(lo, s.lo[i]);
      hi = std::isnan(hi) ? s.hi[i] : std::max(hi, s.hi[i]);
    }
  }
  // Name and last value in the gutter.
  const int mid = r.y + (ph - 1) / 2;
  canvas.Put(r.x, mid, chart.title, Style::kBold, kChartGutter - 1);
  if (std::isnan(lo) || pw < 2) {
    if (pw >= 12) canvas.Put(r.x + kChartGutter, mid, "no data yet", Style::kDim, pw);
    return;
  }
  // Scale with a floor on the span so that noise of a few millidegrees is not blown up.
  const double min_span = 0.02;
  if (hi - lo < min_span) {
    const double c = 0.5 * (hi + lo);
    lo = c - 0.5 * min_span;
    hi = c + 0.5 * min_span;
  }
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  if (ph >= 3) {
    canvas.Put(r.x, r.y, Label(hi), Style::kDim, kChartGutter - 1);
    canvas.Put(r.x, r.bottom() - 1, Label(lo), Style::kDim, kChartGutter - 1);
  } else if (ph == 2) {  // the name on top, the span below
    canvas.Put(r.x, r.y, Fit(chart.title, kChartGutter - 1), Style::kBold, kChartGutter - 1);
    const std::string span = fmt::format("{}{:.2g}", g.utf8 ? "Δ" : "d", hi - lo);
    canvas.Put(r.x, r.y + 1, Fit(span, kChartGutter - 1), Style::kDim, kChartGutter - 1);
  }

  const int dots_x = g.utf8 ? 2 : 1, dots_y = g.utf8 ? 4 : 1;
  const int W = pw * dots_x, H = ph * dots_y;
  std::vector<std::uint8_t> bits(static_cast<size_t>(pw * ph), 0);
  std::vector<Style> style(static_cast<size_t>(pw * ph), Style::kNormal);
  std::vector<char> mark(static_cast<size_t>(pw * ph), 0);
  auto row_of = [&](double v) {
    return std::clamp(static_cast<int>(std::lround((hi - v) / (hi - lo) * (H - 1))), 0, H - 1);
  };
  for (const SeriesModel& s : chart.series) {
    if (s.lo.empty()) continue;
    int prev_a = -1, prev_b = -1;
    for (int x = 0; x < W; ++x) {
      const size_t k = static_cast<size_t>(x) * s.lo.size() / static_cast<size_t>(W);
      if (std::isnan(s.lo[k])) {
        prev_a = prev_b = -1;
        continue;
      }
      int a = row_of(s.hi[k]), b = row_of(s.lo[k]);  // a: top dot row, b: bottom
      if (prev_a >= 0) {  // join to the previous column
        if (b < prev_a) b = prev_a;
        if (a > prev_b) a = prev_b;
      }
      prev_a = row_of(s.hi[k]);
      prev_b = row_of(s.lo[k]);
      const int cx = x / dots_x;
      for (int yy = a; yy <= b; ++yy) {
        const size_t cell = static_cast<size_t>((yy / dots_y) * pw + cx);
        if (g.utf8) {
          bits[cell] = static_cast<std::uint8_t>(bits[cell] | kBrailleBit[x % 2][yy % 4]);
        } else if (mark[cell] == 0 || Priority(s.style) >= Priority(style[cell])) {
          mark[cell] = AsciiMark(s.style);
        }
        if (Priority(s.style) >= Priority(style[cell])) style[cell] = s.style;
      }
    }
  }
  // Zero line where it is in range, as a faint guide; a hard limit (the pivot's stops)
  // as a dashed line when the data come near it.
  const int zero_row = (lo < 0.0 && hi > 0.0) ? row_of(0.0) / dots_y : -1;
  int limit_rows[2] = {-1, -1};
  if (!std::isnan(chart.limit)) {
    if (chart.limit > lo && chart.limit < hi) limit_rows[0] = row_of(chart.limit) / dots_y;
    if (-chart.limit > lo && -chart.limit < hi) limit_rows[1] = row_of(-chart.limit) / dots_y;
  }
  for (int cy = 0; cy < ph; ++cy) {
    for (int cx = 0; cx < pw; ++cx) {
      const size_t cell = static_cast<size_t>(cy * pw + cx);
      const int x = r.x + kChartGutter + cx, y = r.y + cy;
      if (g.utf8 && bits[cell] != 0) {
        canvas.PutChar(x, y, static_cast<char32_t>(0x2800 + bits[cell]), style[cell]);
      } else if (!g.utf8 && mark[cell] != 0) {
        canvas.PutChar(x, y, static_cast<char32_t>(mark[cell]), style[cell]);
      } else if ((cy == limit_rows[0] || cy == limit_rows[1]) && cx % 2 == 0) {
        canvas.PutChar(x, y, U'-', Style::kAlarm);
      } else if (g.utf8 && cy == zero_row && cx % 4 == 0) {
        canvas.PutChar(x, y, U'·', Style::kDim);
      }
    }
  }
}

}  // namespace tiltops::console
