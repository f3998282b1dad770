#include "scripting/signal_guard.hpp"

#include <cstdio>

namespace tiltops::scripting {
namespace {

volatile std::sig_atomic_t g_signal = 0;
int g_guards = 0;  // guards alive (made and destroyed on the main thread)
void OnSignal(int sig) { g_signal = sig; }

}  // namespace

SignalGuard::SignalGuard() {
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  for (size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &sa, &previous_[i]);
  ++g_guards;
}

SignalGuard::~SignalGuard() {
  --g_guards;
  for (size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &previous_[i], nullptr);
}

int SignalGuard::received() { return static_cast<int>(g_signal); }

int SignalGuard::pending() { return g_guards > 0 ? static_cast<int>(g_signal) : 0; }

const char* SignalGuard::Name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
  }
}

Interrupted::Interrupted(int sig, const std::string& what) : std::runtime_error(what), signal_(sig) {}

void ThrowIfInterrupted(const char* doing) {
  if (const int sig = SignalGuard::pending(); sig != 0) {
    throw Interrupted(sig, std::string("interrupted by ") + SignalGuard::Name(sig) + " while " + doing);
  }
}

}  // namespace tiltops::scripting
