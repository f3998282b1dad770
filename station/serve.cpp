#include "station/serve.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "console/console_session.hpp"
#include "control/run_verdict.hpp"
#include "scripting/signal_guard.hpp"
#include "station/station_host.hpp"

namespace tiltops::station {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kPausedWait_ms = 500;

}  // namespace

int RunServe(const ServeOptions& options) {
  // The names are checked before anything is made: a typo leaves no run folder behind.
  AccessPolicy policy(::getuid(), options.instructors, options.operators, options.observers);
  console::ConsoleSession session(options.console);
  session.Pause("the host (an instructor's Space runs it)");
  scripting::SignalGuard signals;
  const Clock::time_point start = Clock::now();
  int code = 0;
  {
    StationHost host(session, SocketPathFor(options.console.out_dir), std::move(policy));
    std::printf("serving %s\nattach: tiltops attach %s --role instructor|operator|observer\n",
                options.console.out_dir.c_str(), options.console.out_dir.c_str());
    std::fflush(stdout);
    while (scripting::SignalGuard::received() == 0) {
      const Clock::time_point now = Clock::now();
      const Clock::time_point next = session.Tick(now);
      int wait_ms = kPausedWait_ms;
      if (session.running()) {
        wait_ms = std::max(0, static_cast<int>(std::ceil(std::chrono::duration<double>(next - Clock::now()).count() * 1000.0)));
      }
      host.Poll(wait_ms);
    }
    host.CloseAll("the session ended (the host stopped)");
  }
  const int sig = scripting::SignalGuard::received();
  code = session.Finish(std::chrono::duration<double>(Clock::now() - start).count(), sig);
  const control::Session& s = session.session();
  std::printf("run folder: %s  (%.0f s simulated, %zu operator input(s))\n", session.options().out_dir.c_str(), s.time(),
              s.operator_inputs().size());
  // Stopped by its signal, as a served session ends: "interrupted", 128 + n (summary.json's).
  return code;
}

}  // namespace tiltops::station
