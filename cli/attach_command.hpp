// `tiltops attach` (issue 29): this terminal as a station of a served session (station/station_client.hpp).
#pragma once

namespace tiltops::cli {

// argv[1] is "attach". Returns the exit code; throws std::invalid_argument on bad input.
int RunAttachCommand(int argc, char** argv);

}  // namespace tiltops::cli
