// `tiltops plot DIR`: PNG figures of a run folder (paper Figs. 2, 5, 6, 8, 9).
#pragma once

namespace tiltops::cli {

// argv[1] is "plot". Returns the process exit code; throws std::invalid_argument on bad input.
int RunPlotCommand(int argc, char** argv);

}  // namespace tiltops::cli
