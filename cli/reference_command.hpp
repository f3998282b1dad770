// `tiltops reference`: the reference attitudes of the inclined orbit as CSV (paper Fig. 2).
#pragma once

namespace tiltops::cli {

// argv[1] is "reference". Returns the process exit code; throws std::invalid_argument on bad input.
int RunReferenceCommand(int argc, char** argv);

}  // namespace tiltops::cli
