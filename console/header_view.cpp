#include "console/header_view.hpp"

#include <fmt/format.h>

namespace tiltops::console {

std::string RunStateText(const HeaderModel& h, const Glyphs& g) {
  std::string s;
  switch (h.mode) {
    case RunMode::kPaused: s = std::string(g.pause) + " PAUSED (warp " + FormatWarp(h.warp) + ")"; break;
    case RunMode::kRunning: s = std::string(g.run) + " RUN " + FormatWarp(h.warp); break;
    case RunMode::kToNextCommand: s = std::string(g.next) + " TO NEXT CMD " + FormatClock(h.run_to_s); break;
  }
  if (h.mode != RunMode::kPaused && h.lagging) s += " (eff " + FormatWarp(h.effective_warp) + ")";
  return s;
}

void DrawHeader(Canvas& canvas, const Rect& r, const HeaderModel& h, const Glyphs& g) {
  if (r.empty()) return;
  for (int y = r.y; y < r.bottom(); ++y) canvas.Fill({r.x, y, r.w, 1}, U' ', Style::kHeader);
  // Row 0: clocks and orbit phase; the alarm count right-aligned.
  std::string clocks = " tiltops  " + h.utc + "  " + h.elapsed;
  if (!std::isnan(h.since_node_s)) {
    const std::string phase = fmt::format(" ({:.1f}{})", h.orbit_phase_deg, g.utf8 ? "°" : " deg");
    clocks += "  node+" + FormatClock(h.since_node_s) + phase;
  }
  std::string alarms = h.alarms_unacknowledged > 0 ? "ALARMS " + std::to_string(h.alarms_unacknowledged) + " (a: ack)"
                       : h.alarms_active > 0       ? "alarms " + std::to_string(h.alarms_active) + " active"
                                                   : "no alarms";
  alarms += " ";
  const int alarm_w = Columns(alarms);
  canvas.Put(r.x, r.y, clocks, Style::kHeader, r.w - alarm_w - 1);
  canvas.Put(r.right() - alarm_w, r.y, alarms, h.alarms_unacknowledged > 0 ? Style::kAlarm : Style::kHeader, alarm_w);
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
