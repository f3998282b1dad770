// The Limits view (issue 28; `L`, `:limit`, `:limit NAME`): every limit with its yellow and
// red levels, from when it is watched, the value it was last given and its alarm's state,
// coloured as the alarm board colours them; then the alarms about events. Enter on a row
// acknowledges its alarm, `a` every alarm. Drawn over the panels, as the help is.
#pragma once

#include <string>
#include <vector>

#include "console/canvas.hpp"
#include "console/view_model.hpp"
#include "control/limits_table.hpp"

namespace tiltops::console {

// One selectable row: a limit, or an alarm about an event (limit_row < 0).
struct LimitsViewRow {
  int limit_row = -1;             // index into ViewModel::limits
  int alarm_id = 0;               // the alarm Enter acknowledges (0: none to acknowledge)
  bool acknowledged = true;
  std::string text;               // an event alarm's text
  control::AlarmLevel level = control::AlarmLevel::kNone;
};
std::vector<LimitsViewRow> LimitsViewRows(const ViewModel& vm);

// Returns the selected row after clamping it (-1 without rows).
int DrawLimits(Canvas& canvas, const Rect& r, const ViewModel& vm, int selected, const Glyphs& g);

}  // namespace tiltops::console
