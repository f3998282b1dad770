// `tiltops ephemeris`: the program-track table an antenna control unit takes (CSV) or the
// IESS-412 11-parameter set fitted to it (--format i11).
#pragma once

namespace tiltops::cli {

// argv[1] is "ephemeris". Returns the exit code (0 written, 2 bad input).
int RunEphemerisCommand(int argc, char** argv);

}  // namespace tiltops::cli
