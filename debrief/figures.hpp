// The debrief's figures (issue 29) as a gnuplot script and its data files: the session's
// timeline (faults and recovery procedures as bars; alarms, operator inputs, instructor lines
// and checks as marks, on one time axis in hours) and, per fault, the attitude error through
// it with its onset, end, alarm, response and recovery marked. Every text and path in the
// script goes through util/gnuplot.hpp.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "debrief/fault_debrief.hpp"
#include "debrief/session_record.hpp"

namespace tiltops::debrief {

struct FigureFiles {
  std::string script;                                     // STEM.gp
  std::vector<std::pair<std::string, std::string>> data;  // (file name, text)
  std::string timeline_png;                               // file names (in the report's folder)
  std::vector<std::string> fault_pngs;                    // one per fault, in order; "": none (no attitude row)
};

// `folder`: where the report, data and figures go (absolute, named in the script); `stem`:
// the report's name without .md.
FigureFiles BuildFigures(const SessionRecord& record, const std::vector<FaultDebrief>& faults,
                         const std::string& folder, const std::string& stem);

}  // namespace tiltops::debrief
