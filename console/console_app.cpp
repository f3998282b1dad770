// The operator console in a terminal: a ConsoleController (console_controller.hpp) driven
// by the frame loop (htop's): getch with a timeout; no key means "advance, then draw".
// Running, a frame is due every 50 ms; paused, the loop blocks in getch (no busy loop:
// it wakes twice a second for the procedure's prompts and draws only on input). Signals
// only set a flag (checked at least twice a second, so Ctrl-C ends any session within a
// second); the run folder is written on every way out (q, Ctrl-C, SIGTERM, SIGHUP, an
// exception).
#include "console/console_app.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "console/console_controller.hpp"
#include "console/replay_line.hpp"
#include "console/terminal.hpp"
#include "control/run_verdict.hpp"
#include "scripting/signal_guard.hpp"

namespace tiltops::console {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kPausedWait_ms = 500;  // getch timeout while paused (no redraws)

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

void Draw(ConsoleController& console, Terminal& term) {
  Canvas canvas(term.width(), term.height());
  console.Render(canvas);
  term.Draw(canvas);
}

void Loop(ConsoleController& console, Terminal& term, LoopCompanion* companion) {
  Clock::time_point next_frame = Clock::now();
  bool had_key = false;  // curses may hold more of what was typed than the descriptor shows
  while (!console.quit()) {
    if (scripting::SignalGuard::received() != 0) break;
    const Clock::time_point now = Clock::now();
    int wait_ms = kPausedWait_ms;
    if (console.running()) {
      wait_ms = std::max(0, static_cast<int>(std::ceil(Seconds(next_frame - now) * 1000.0)));
    } else if (console.dirty()) {
      wait_ms = 0;
    }
    int k = key::kNone;
    if (companion != nullptr) {
      companion->Wait(STDIN_FILENO, had_key ? 0 : wait_ms);
      k = term.ReadKey(0);
      had_key = k != key::kNone;
    } else {
      k = term.ReadKey(wait_ms);
    }
    if (k != key::kNone) {
      const HandlerResult r = console.HandleKey(k);
      if ((r & kResize) != 0) term.Invalidate();
      if ((r & kQuit) != 0) break;
      // Keep reading typed keys before the next frame is due.
      if (Clock::now() < next_frame || !console.running()) {
        if (console.dirty() && !console.running()) Draw(console, term);
        continue;
      }
    }
    next_frame = console.Tick(Clock::now());
    if (console.dirty()) Draw(console, term);
  }
}

}  // namespace

int RunConsole(const ConsoleOptions& options, const CompanionFactory& make_companion) {
  Terminal::CheckAvailable();  // before anything is created: no empty run folder without one
  ConsoleController console(options);
  std::unique_ptr<LoopCompanion> companion;
  if (make_companion) {
    companion = make_companion(console.shared_session());
    console.set_host(companion->host_user());
  }
  scripting::SignalGuard signals;  // before curses, which then leaves SIGINT/SIGTERM alone
  const Clock::time_point start = Clock::now();
  int code = 0;
  std::string error;
  try {
    Terminal term;
    console.set_utf8(term.utf8());
    Loop(console, term, companion.get());
    term.Restore();
  } catch (const std::exception& e) {
    error = e.what();
    code = 2;
  }
  companion.reset();  // stations are told the session ended
  // The terminal is restored: now the run folder, with the verdict summary.json states and
  // the exit code that says the same (130 for Ctrl-C: "interrupted", as a headless run's).
  const int sig = scripting::SignalGuard::received();
  try {
    const int verdict_code = console.Finish(Seconds(Clock::now() - start), sig);
    if (code == 0) code = verdict_code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tiltops: writing the run folder: %s\n", e.what());
    if (code == 0) code = 2;
  }
  if (!error.empty()) std::fprintf(stderr, "tiltops: %s\n", error.c_str());
  if (sig != 0) std::fprintf(stderr, "tiltops: stopped by %s; the run folder is complete\n", control::SignalName(sig).c_str());
  // A rewind moved the session to a branch folder: that is the one to name.
  const ConsoleOptions& now = console.options();
  if (!now.out_dir.empty()) {
    const control::Session& s = console.session();
    std::printf("run folder: %s  (%.0f s simulated, %zu operator input(s), %zu instructor line(s))\n",
                now.out_dir.c_str(), s.time(), s.operator_inputs().size(), s.instructor_inputs().size());
    // Issue 29: the whole session, the instructor's faults and every station's lines included.
    std::printf("replay: %s\n", ShellLine(ReplayArguments(now, s)).c_str());
  }
  return code;
}

}  // namespace tiltops::console
