// Where each panel goes for a terminal size. At least 80×24; larger terminals get taller
// charts, more schedule and log rows, and from 150 columns on all four lower panels at
// once (otherwise the schedule and one of history / log / procedure, chosen by focus).
//
//  ┌ header: UTC, elapsed, orbit phase, run state, warp, procedure, alarms (2 rows) ┐
//  │ attitude table │ strip charts: roll, yaw (ref vs est), pivot                    │
//  │ schedule (next commands)            │ wide: procedure                           │
//  │ narrow: history | log | procedure   │ wide: history  │  log                     │
//  └ status line / the : command line                                               ┘
// The Service panel (issue 14): a column of kServicePanelWidth at the right of the top band,
// beside the attitude and the charts, in the wide layout and wherever the charts keep
// kMinChartsBesideService columns beside it (from 130 columns without the truth columns);
// otherwise the fourth tab of the lower panel (history | log | procedure | service).
#pragma once

#include "console/canvas.hpp"

namespace tiltops::console {

inline constexpr int kMinWidth = 80;
inline constexpr int kMinHeight = 24;
inline constexpr int kWideWidth = 150;
inline constexpr int kServicePanelWidth = 40;  // issue 14: the Service column
inline constexpr int kMinChartsBesideService = 40;  // narrow layout: the column only if the charts keep this
inline constexpr int kInstructorPanelWidth = 56;
// Issue 28: smaller terminals (down to 60×15) drop panels rather than overlap them: the
// lower panels keep kMinLowerRows (the top band shrinks, then goes), and charts narrower
// than kMinChartWidth are not drawn (the attitude table takes the row).
inline constexpr int kMinLowerRows = 7;
inline constexpr int kMinChartWidth = 24;  // issue 11: beside the charts when they keep 40 columns

struct Layout {
  int width = 0, height = 0;
  bool wide = false;
  Rect header;      // 2 rows
  Rect attitude, charts;
  Rect schedule;
  Rect history, log, procedure;  // wide layout only
  Rect tabbed;                   // narrow layout: the second lower panel
  Rect service;                  // empty: a tab of `tabbed` instead
  Rect status;                   // the bottom row
  Rect instructor;               // instructor mode: in the charts' place (issue 11)
};

// truth_columns: the instructor's truth columns are on (the attitude table is wider).
// instructor_panel: the Instructor panel takes the charts' place (their right part when the
// charts keep 40 columns beside it).
Layout ComputeLayout(int width, int height, bool truth_columns, bool instructor_panel = false);

}  // namespace tiltops::console
