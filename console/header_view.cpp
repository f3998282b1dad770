#include "console/header_view.hpp"

#include <vector>

#include <fmt/format.h>

namespace tiltops::console {

std::string RunStateText(const HeaderModel& h, const Glyphs& g) {
  std::string s;
  switch (h.mode) {
    case RunMode::kPaused:
      s = std::string(g.pause) + " PAUSED (warp " + FormatWarp(h.warp) + ")";
      if (!h.paused_by.empty()) s += " by " + h.paused_by;  // issue 29: which station paused it
      break;
    case RunMode::kRunning: s = std::string(g.run) + " RUN " + FormatWarp(h.warp); break;
    case RunMode::kToNextCommand: s = std::string(g.next) + " TO NEXT CMD " + FormatClock(h.run_to_s); break;
  }
  if (h.mode != RunMode::kPaused && h.lagging) s += " (eff " + FormatWarp(h.effective_warp) + ")";
  return s;
}

void DrawHeader(Canvas& canvas, const Rect& r, const HeaderModel& h, const Glyphs& g) {
  if (r.empty()) return;
  for (int y = r.y; y < r.bottom(); ++y) canvas.Fill({r.x, y, r.w, 1}, U' ', Style::kHeader);
  // Row 0: clocks and orbit phase; the alarm count right-aligned. Where they do not both
  // fit, whole parts of the clocks are dropped (inclination, phase, node, name, UTC, in that
  // order) and the badge is shortened: nothing is cut mid-word, the badge never covers a clock.
  std::string node, phase, incl;
  if (!std::isnan(h.since_node_s)) {
    node = "  node+" + FormatClock(h.since_node_s);
    phase = fmt::format(" ({:.1f}{})", h.orbit_phase_deg, g.utf8 ? "°" : " deg");
  }
  if (!std::isnan(h.inclination_deg)) incl = fmt::format("  i {:.4f}{}", h.inclination_deg, g.utf8 ? "°" : " deg");  // issue 13
  const std::string name = " tiltops ", utc = " " + h.utc + " ", elapsed = " " + h.elapsed;
  const std::vector<std::string> clock_forms = {name + utc + elapsed + node + phase + incl, name + utc + elapsed + node + phase,
                                                name + utc + elapsed + node, name + utc + elapsed, utc + elapsed, elapsed};
  const std::vector<std::string> badge_forms =
      h.alarms_unacknowledged > 0
          ? std::vector<std::string>{"ALARMS " + std::to_string(h.alarms_unacknowledged) + " (a: ack) ",
                                     "ALARMS " + std::to_string(h.alarms_unacknowledged) + " ",
                                     "!" + std::to_string(h.alarms_unacknowledged) + " "}
      : h.alarms_active > 0 ? std::vector<std::string>{"alarms " + std::to_string(h.alarms_active) + " active ",
                                                       std::to_string(h.alarms_active) + " active "}
                            : std::vector<std::string>{"no alarms ", ""};
  std::string clocks = clock_forms.back(), alarms = badge_forms.back();
  bool placed = false;
  for (const std::string& badge : badge_forms) {  // the fullest badge with the fullest clocks beside it
    for (const std::string& c : clock_forms) {
      if (Columns(c) + 1 + Columns(badge) <= r.w && (c != elapsed || &badge == &badge_forms.back())) {
        clocks = c;
        alarms = badge;
        placed = true;
        break;
      }
    }
    if (placed) break;
  }
  const int alarm_w = Columns(alarms);
  canvas.Put(r.x, r.y, clocks, Style::kHeader, std::max(0, r.w - alarm_w - 1));
  if (alarm_w > 0) {
    canvas.Put(r.right() - alarm_w, r.y, alarms, h.alarms_unacknowledged > 0 ? Style::kAlarm : Style::kHeader, alarm_w);
  }
  if (r.h < 2) return;
  // Row 1: run state and warp, the procedure and its step; holds right-aligned.
  const int y = r.y + 1;
  int x = r.x + 1;
  const std::string run = RunStateText(h, g);
  x += canvas.Put(x, y, run, h.mode == RunMode::kPaused ? Style::kWarn : Style::kHeader, r.w - 2) + 3;
  std::string held;
  if (!h.held.empty()) {
    held = "HELD";
    for (const std::string& a : h.held) held += " " + a;
    held += " ";
  }
  const int held_w = Columns(held);
  // The scenario first: what is flown, from the first screen on.
  std::string proc = h.scenario + "   ";
  proc += h.procedure.empty() ? "no procedure" : "proc " + h.procedure + ": " + h.procedure_state;
  if (!h.procedure_step.empty()) proc += " " + std::string(g.arrow) + " " + h.procedure_step;
  const int proc_w = r.right() - x - held_w - 1;
  if (proc_w > 0) canvas.Put(x, y, Fit(proc, proc_w, g.utf8), Style::kHeader, proc_w);
  if (held_w > 0) canvas.Put(r.right() - held_w, y, held, Style::kAlarm, held_w);
}

}  // namespace tiltops::console
