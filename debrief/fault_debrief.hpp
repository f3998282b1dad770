// The facts of one fault in a rehearsal (issue 29), from the session journal's rows
// (session_record.hpp):
//   injected  when it was scheduled: the instructor's line, or the run's start for a
//             scenario's fault (its first fault event);
//   onset/end when it acted on the spacecraft: [start, end), end the scheduled end, the
//             instructor's clear, or the journal's end for one still open;
//   detection the first alarm raised at or after the onset, and its latency from the onset;
//   response  the operator's first input at or after the onset on the fault's axis (Axes():
//             the commands that act where the fault does), its time from the onset and from
//             the alarm;
//   recovery  the procedure the first alarm names ("→ procedure NAME"): its first event at or
//             after the alarm, its end ("procedure finished|failed|aborted") or its last event,
//             and its checks in between;
//   impact    over the journal's minute telemetry rows in [onset, end]: the largest |roll|,
//             |pitch|, |yaw| error (estimate − reference), the largest EIRP loss at the target
//             and the stations without link (schema 4), with the same over as long a time
//             before the onset for comparison.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "debrief/session_record.hpp"

namespace tiltops::debrief {

// The axes an operator's line acts on: pivot, torquer, pitch (the wheel), any ("hold all",
// "release all"), or none (ack, note, mark, answer, limit, proc, orbit, ...). "insert T CMD"
// is CMD's; "cancel ID" that of command ID in `commands`.
std::vector<std::string> InputAxes(const std::string& line, const std::vector<CommandRecord>& commands);
// The axes on which an operator answers a fault of `kind`: pivot_* → pivot; torquer_*,
// geomagnetic_disturbance → torquer; wheel_torque_degradation → pitch; an Earth-sensor fault →
// every attitude axis (pivot, torquer, pitch); a link fault → every axis.
std::vector<std::string> FaultAxes(const std::string& kind);

struct Extent {
  double max_abs = NAN;  // NaN: no row
  double at_s = NAN;     // where it was reached
  long rows = 0;
};

struct Impact {
  Extent roll, pitch, yaw, eirp_loss;
  double stations_down_max = NAN;  // stations without link at once, most
  long station_rows_down = 0;      // rows with at least one station without link
  long rows = 0;
};

struct FaultDebrief {
  FaultRecord fault;
  double injected_s = NAN;
  std::string injected_line;          // the instructor's line that injected it ("" for the scenario's)
  double end_s = NAN;                 // the end used (the journal's end for an open fault)
  bool open = false;                  // still active when the journal ends
  std::vector<std::string> axes;
  const TimedLine* alarm = nullptr;   // the first alarm at or after the onset
  double detection_s = NAN;           // alarm − onset
  const TimedLine* response = nullptr;  // the operator's first input on the axis
  double response_s = NAN;            // response − onset
  double response_after_alarm_s = NAN;
  std::string procedure;              // the recovery procedure the alarm names ("" none)
  double recovery_start_s = NAN, recovery_end_s = NAN;
  std::string recovery_end_text;      // "procedure finished: ...", or "still running at the journal's end"
  std::vector<const CheckRecord*> checks;  // the recovery procedure's, in [start, end]
  Impact during, before;
};

// Every fault of the record, in id order. The pointers point into `record`.
std::vector<FaultDebrief> DebriefFaults(const SessionRecord& record);

// The impact over rows with t in [t0, t1].
Impact ImpactOver(const std::vector<TelemetryRecord>& rows, double t0, double t1);

}  // namespace tiltops::debrief
