// `tiltops debrief RUN_DIR [--out FILE.md]` (issue 29): a rehearsal's report from the run's
// session journal (debrief/report.hpp).
#pragma once

namespace tiltops::cli {

// argv[1] is "debrief". Returns the process exit code (0: the report is written); throws
// std::invalid_argument on bad input (a missing or unreadable run folder or journal: exit 2).
int RunDebriefCommand(int argc, char** argv);

}  // namespace tiltops::cli
