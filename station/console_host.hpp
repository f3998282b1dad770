// The instructor's console as the host of stations (issue 29): `tiltops console --instructor
// --stations ...` runs the console in its terminal and serves RUN_DIR/station.sock from its
// frame loop (console_app.hpp's LoopCompanion): the stations' sockets and the terminal are
// polled together, so neither waits for the other.
#pragma once

#include "console/console_app.hpp"
#include "station/access.hpp"

namespace tiltops::station {

console::CompanionFactory HostStations(AccessPolicy policy);

}  // namespace tiltops::station
