// The Instructor panel (issue 11), shown only in instructor mode (tiltops --instructor),
// in the charts' place (I toggles it): the faults, active and scheduled, and the truth
// beside the estimate of roll, pitch, yaw and the pivot, with what the link has lost.
// Operators never see it: BuildViewModel fills it only for an instructor.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "console/canvas.hpp"
#include "control/session.hpp"

namespace tiltops::console {

struct InstructorRow {
  std::string name;          // "roll", "pitch", "yaw", "pivot"
  double truth = std::numeric_limits<double>::quiet_NaN();
  double est = std::numeric_limits<double>::quiet_NaN();  // the ground's (pivot: telemetry)
};

struct InstructorFaultRow {
  int id = 0;
  std::string text;          // "pivot_stuck", "earth_sensor_bias roll +0.100 deg"
  std::string window;        // "01:00:00-03:00:00", "01:00:00-open"
  std::string state;         // ACTIVE, scheduled, over, cleared
};

struct InstructorModel {
  bool shown = false;
  std::vector<InstructorRow> rows;
  std::vector<InstructorFaultRow> faults;  // active first, then scheduled, then the rest
  int uplink_lost = 0, uplink_delayed = 0;
  long frames_lost = 0;
};

InstructorModel BuildInstructorModel(const control::Session& session);
void DrawInstructor(Canvas& canvas, const Rect& r, const InstructorModel& m, const Glyphs& g);

}  // namespace tiltops::console
