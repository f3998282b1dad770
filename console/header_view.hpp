// The top bar, two rows: what time it is on board and in the orbit, whether the clock
// runs and how fast, what the procedure is doing, and the alarms that wait for an ack.
//   tiltops  2026-03-20 01:23:45Z  T+01:23:45  node+05:12:34 (77.9°)        ALARMS 1
//   ▶ RUN 60x    proc daily_plan: waiting (pivot pairs)     HELD pivot
#pragma once

#include "console/canvas.hpp"
#include "console/view_model.hpp"

namespace tiltops::console {

void DrawHeader(Canvas& canvas, const Rect& r, const HeaderModel& h, const Glyphs& g);
std::string RunStateText(const HeaderModel& h, const Glyphs& g);  // "▶ RUN 60x", "‖ PAUSED"

}  // namespace tiltops::console
