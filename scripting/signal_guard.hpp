// SIGINT, SIGTERM and SIGHUP while a command does long work (a session in the console or
// headless, a campaign): the handler only records the signal; the work sees it and ends with
// the interrupted verdict (exit 128 + signal). Every Lua run in the sandbox sees it too (the
// count hook of sandbox.hpp stops the code within a hook period, whatever it is running), and
// long C++ loops call ThrowIfInterrupted. The previous handlers come back when the guard
// goes. No SA_RESTART: a blocking read (the console's getch) returns.
#pragma once

#include <array>
#include <csignal>
#include <stdexcept>
#include <string>

namespace tiltops::scripting {

class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

  // The signal received since the (last) guard was made, 0 if none.
  static int received();
  // The signal received while a guard is alive, 0 if none or no guard is: what the sandbox's
  // hook and ThrowIfInterrupted look at (after the guard the default handlers act again).
  static int pending();
  // "SIGTERM", "SIGINT", "SIGHUP", "signal N" (a static string).
  static const char* Name(int sig);

 private:
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
  std::array<struct sigaction, 3> previous_{};
};

// Work stopped by a signal: what() names the signal and what was being done.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int sig, const std::string& what);
  int signal() const { return signal_; }

 private:
  int signal_;
};

// Throws Interrupted ("interrupted by SIGTERM while <doing>") when a signal was received.
void ThrowIfInterrupted(const char* doing);

}  // namespace tiltops::scripting
