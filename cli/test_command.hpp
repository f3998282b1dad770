// `tiltops test [FILES|DIRS]`: the Lua procedure tests, headless.
#pragma once

namespace tiltops::cli {

// argv[1] is "test". Returns the process exit code; throws std::invalid_argument on bad input.
int RunTestCommand(int argc, char** argv);

}  // namespace tiltops::cli
