// The command-line front end: `tiltops [console options]`, `tiltops run`, `reference`,
// `plot`, `check`, `test`. Exit codes: 0 ok, 1 a check failed, 2 bad input or error.
#pragma once

namespace tiltops::console {

int RunCli(int argc, char** argv);

}  // namespace tiltops::console
