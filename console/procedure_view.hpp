// The running procedure: its state (waiting until…, paused, asking), the source around
// the current line, its steps with pass/fail, and its checks (check_that / require_that).
#pragma once

#include "console/canvas.hpp"
#include "console/view_model.hpp"

namespace tiltops::console {

// scroll moves the source window from where it follows the current line (signed).
void DrawProcedure(Canvas& canvas, const Rect& r, const ProcedureModel& m, int scroll, bool focused, const Glyphs& g,
                   const std::string& tabs = {});

}  // namespace tiltops::console
