// `tiltops debrief RUN_DIR [--out FILE.md]` (issue 29): a rehearsal's report from the run's
// session journal alone (session_record.hpp, fault_debrief.hpp), Markdown with PNG figures,
// readable without tiltops:
//   FILE.md              the run, every fault (injection, onset and end, the first alarm and
//                        the detection latency, the operator's first input on the fault's axis
//                        and the response time, the recovery procedure's start, end and checks,
//                        the attitude and service impact), the operator's inputs, the
//                        instructor's lines, the alarms and the checks;
//   STEM_timeline.png    faults, alarms, operator inputs, instructor lines, recovery
//                        procedures and checks on one time axis;
//   STEM_faultN.png      the attitude error (estimate − reference) through fault N, with the
//                        onset, end, alarm, response and recovery marked (and the EIRP loss);
//   STEM_timeline.csv, STEM_telemetry.csv, STEM.gp  the figures' data and gnuplot script
//                        (rerun: gnuplot STEM.gp).
// Default FILE: RUN_DIR/debrief/report.md. Without gnuplot the report is written without
// figures and says so (DebriefResult::warnings).
#pragma once

#include <string>
#include <vector>

namespace tiltops::debrief {

struct DebriefResult {
  std::string report;               // the Markdown file written
  std::vector<std::string> files;   // every file written (report first, then figures)
  std::vector<std::string> warnings;
};

// Throws std::invalid_argument for a missing or unreadable run folder or journal (the message
// names the folder and why) and for an --out that is not a .md file name or is an input;
// std::runtime_error when a file cannot be written or gnuplot fails.
DebriefResult WriteDebrief(const std::string& run_dir, const std::string& out = {});

}  // namespace tiltops::debrief
