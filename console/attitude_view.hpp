// Where the spacecraft points: roll, pitch and yaw as measured (Earth sensor telemetry;
// there is no yaw sensor), as estimated (EKF: yaw is recovered from roll, Eqs. 33–36),
// the reference (Eqs. 5–7) and the error est − ref, with the estimated yaw prominent;
// the wheel momentum, the pivot angle against its limits, the torquer polarity and duty.
// The truth columns appear only in instructor mode, when toggled on.
#pragma once

#include "console/canvas.hpp"
#include "console/view_model.hpp"

namespace tiltops::console {

void DrawAttitude(Canvas& canvas, const Rect& r, const AttitudeModel& m, const Glyphs& g);
// "├──────●──┼────────┤": value against ±limit in `width` columns.
std::string PivotGauge(double value, double limit, int width, const Glyphs& g);

}  // namespace tiltops::console
