// Strip charts of the telemetry history: reference vs estimated roll and yaw, and the
// pivot angle, over the selected window (1 h to 2 d). Unicode braille (2×4 dots per cell)
// when the locale is UTF-8, ASCII marks otherwise. Each data column holds the min..max
// of the frames that fall in it, so noise shows as a band and steps stay visible.
#pragma once

#include <vector>

#include "console/canvas.hpp"
#include "console/view_model.hpp"

namespace tiltops::console {

inline constexpr int kChartGutter = 8;  // y labels and the chart's name

// Data columns BuildViewModel should compute for charts drawn in `charts` (the panel).
int ChartDataColumns(const Rect& charts, bool utf8);
void DrawCharts(Canvas& canvas, const Rect& r, const std::vector<ChartModel>& charts, double window_s,
                const Glyphs& g);
void DrawChart(Canvas& canvas, const Rect& r, const ChartModel& chart, const Glyphs& g);

}  // namespace tiltops::console
