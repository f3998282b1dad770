#include "console/layout.hpp"

#include <algorithm>

namespace tiltops::console {

Layout ComputeLayout(int width, int height, bool truth_columns, bool instructor_panel) {
  Layout l;
  l.width = std::max(1, width);
  l.height = std::max(1, height);
  const int w = l.width, h = l.height;
  l.wide = w >= kWideWidth;
  l.header = {0, 0, w, std::min(2, h)};
  l.status = {0, h - 1, w, h >= 3 ? 1 : 0};

  const int middle = std::max(0, h - 3);
  int top_h = std::min(middle, std::clamp(middle * 2 / 5, 10, 24));
  // Below 24 rows the top band gives rows up to the lower panels (a schedule row and three
  // log rows, kMinLowerRows), and goes where it would keep fewer than three (issue 28:
  // panels are dropped, never drawn over one another).
  if (middle - top_h < kMinLowerRows) {
    top_h = std::max(0, middle - kMinLowerRows);
    if (top_h < 3) top_h = 0;
  }
  // Attitude table: axis + meas/est/ref/err (+σ) (+truth, truth err).
  const int wanted = truth_columns ? 70 : (l.wide ? 56 : 47);
  const int att_w = std::min(wanted, std::max(40, w - 28));
  l.attitude = {0, 2, std::min(att_w, w), top_h};
  l.charts = {l.attitude.right() + 1, 2, std::max(0, w - l.attitude.right() - 1), top_h};
  if (l.charts.w < kMinChartWidth) {  // no room for a readable chart: the table takes the row
    l.charts.w = 0;
    l.attitude.w = w;
  }
  if (l.wide || l.charts.w - kServicePanelWidth - 1 >= kMinChartsBesideService) {  // issue 14: Service beside the charts
    l.charts.w = std::max(0, l.charts.w - kServicePanelWidth - 1);
    l.service = {l.charts.right() + 1, 2, w - l.charts.right() - 1, top_h};
  }
  if (instructor_panel) {  // issue 11: the Instructor panel in the charts' place
    // The charts keep their left part while at least 40 columns remain for them.
    const int panel_w = l.charts.w - kInstructorPanelWidth - 1 >= 40 ? kInstructorPanelWidth : l.charts.w;
    l.instructor = {l.charts.right() - panel_w, 2, panel_w, top_h};
    l.charts.w = panel_w == l.charts.w ? 0 : l.charts.w - panel_w - 1;
  }

  const int lower_y = 2 + top_h;
  const int lower_h = std::max(0, h - 1 - lower_y);
  if (l.wide) {
    const int left_w = w * 11 / 20;
    const int top = std::max(4, lower_h * 11 / 20);
    l.schedule = {0, lower_y, left_w, std::min(top, lower_h)};
    l.history = {0, l.schedule.bottom(), left_w, lower_h - l.schedule.h};
    l.procedure = {left_w + 1, lower_y, w - left_w - 1, l.schedule.h};
    l.log = {left_w + 1, l.schedule.bottom(), w - left_w - 1, lower_h - l.schedule.h};
  } else {
    const int sched_h = std::min(lower_h, lower_h < 9 ? lower_h * 3 / 7 : std::max(4, (lower_h + 1) / 2));
    l.schedule = {0, lower_y, w, sched_h};
    l.tabbed = {0, l.schedule.bottom(), w, lower_h - sched_h};
  }
  return l;
}

}  // namespace tiltops::console
