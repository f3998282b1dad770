// `tiltops attach` (issue 29): the thin client of a station. It connects to a host's socket,
// says hello (the protocol version, the role it asks for, its terminal's size), then only
// draws the screens the host renders for it (console::Terminal) and sends its keys and its
// size. It holds no session and no truth: what it may see and do is the host's decision.
#pragma once

#include <string>

namespace tiltops::station {

inline constexpr int kExitRefused = 3;  // the host did not let this station in

// target: a run folder (its station.sock) or a socket's path; role: as asked in the hello.
// Returns 0 when the station detached or the session ended, kExitRefused when refused (the
// host's reason on stderr), 1 when the connection was lost. Throws std::invalid_argument for
// a target that is not a station socket or no terminal.
int RunAttach(const std::string& target, const std::string& role);

}  // namespace tiltops::station
