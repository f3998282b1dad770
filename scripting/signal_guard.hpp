// SIGINT, SIGTERM and SIGHUP while a session runs (console or headless): the handler only
// records the signal; the run loop sees it, finishes the run folder and exits 128 + signal.
// The previous handlers come back when the guard goes. No SA_RESTART: a blocking read
// (the console's getch) returns.
#pragma once

#include <array>
#include <csignal>

namespace tiltops::scripting {

class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

  // The signal received since the guard was made, 0 if none.
  static int received();

 private:
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
  std::array<struct sigaction, 3> previous_{};
};

}  // namespace tiltops::scripting
