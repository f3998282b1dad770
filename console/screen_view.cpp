#include "console/screen_view.hpp"

#include <algorithm>

#include "console/attitude_view.hpp"
#include "console/chart_view.hpp"
#include "console/header_view.hpp"
#include "console/help_view.hpp"
#include "console/instructor_view.hpp"
#include "console/key_bindings.hpp"
#include "console/limits_view.hpp"
#include "console/log_view.hpp"
#include "console/procedure_view.hpp"
#include "console/schedule_view.hpp"
#include "console/service_view.hpp"

namespace tiltops::console {

void DrawStatusLine(Canvas& c, const Rect& r, const std::string& message, bool error, const Glyphs& g) {
  if (r.empty()) return;
  c.Fill(r, U' ', Style::kNormal);
  if (!message.empty()) {
    c.Put(r.x, r.y, Fit(" " + message, r.w, g.utf8), error ? Style::kError : Style::kGood, r.w);
    return;
  }
  // From the action table, most important first: what does not fit is in the help.
  static const std::vector<KeyHint> kHints = StatusHints();
  int x = r.x + 1;
  for (const auto& [k, what] : kHints) {
    const int need = Columns(k) + 1 + Columns(what) + 2;
    if (x + need > r.right()) break;
    x += c.Put(x, r.y, k, Style::kKey);
    x += c.Put(x, r.y, std::string(" ") + what + "  ", Style::kDim);
  }
}

PanelMetrics DrawScreen(Canvas& c, const Layout& L, const ViewModel& vm, const UiState& ui,
                        const ScreenOverlay& overlay) {
  PanelMetrics m;
  const Glyphs& g = GlyphsFor(ui.utf8);
  auto idx = [](Panel p) { return static_cast<size_t>(p); };
  DrawHeader(c, L.header, vm.header, g);
  DrawAttitude(c, L.attitude, vm.attitude, g);
  DrawInstructor(c, L.instructor, vm.instructor, g);  // issue 11
  DrawCharts(c, L.charts, vm.charts,
             kChartWindows_s[static_cast<size_t>(std::clamp(ui.chart_window, 0, static_cast<int>(kChartWindows_s.size()) - 1))],
             g);
  m.rows[idx(Panel::kSchedule)] = static_cast<int>(vm.schedule.size());
  m.rows[idx(Panel::kHistory)] = static_cast<int>(vm.history.size());
  m.rows[idx(Panel::kLog)] = static_cast<int>(vm.log.size());
  m.rows[idx(Panel::kProcedure)] = static_cast<int>(vm.procedure.view.source_lines.size());
  m.selected[idx(Panel::kSchedule)] =
      DrawSchedule(c, L.schedule, vm.schedule, ui.scroll[idx(Panel::kSchedule)], ui.focus == Panel::kSchedule, g);
  m.visible[idx(Panel::kSchedule)] = ScheduleVisibleRows(L.schedule);
  auto draw_lower = [&](Panel p, const Rect& r, const std::string& tabs) {
    const bool focused = ui.focus == p;
    const int scroll = ui.scroll[idx(p)];
    switch (p) {
      case Panel::kHistory:
        m.selected[idx(p)] = DrawHistory(c, r, vm.history, scroll, focused, g, tabs, ui.highlight_history_id);
        m.visible[idx(p)] = HistoryVisibleRows(r);
        break;
      case Panel::kLog:
        m.selected[idx(p)] = DrawLog(c, r, vm.log, vm.alarms, scroll, focused, g, tabs, ui.highlight_log_seq);
        m.visible[idx(p)] = LogVisibleRows(r, vm.alarms.size());
        break;
      case Panel::kProcedure:
        DrawProcedure(c, r, vm.procedure, scroll, focused, g, tabs);
        m.visible[idx(p)] = std::max(1, r.h - 2);
        break;
      case Panel::kService:  // issue 14; issue 28: stale with the attitude's frame
        DrawService(c, r, vm.service, focused, g, tabs, vm.attitude.stale ? vm.attitude.frame_age_s : 0.0);
        break;
      case Panel::kSchedule: break;
    }
  };
  if (L.wide) {
    draw_lower(Panel::kHistory, L.history, {});
    draw_lower(Panel::kLog, L.log, {});
    draw_lower(Panel::kProcedure, L.procedure, {});
    draw_lower(Panel::kService, L.service, {});
  } else {
    // One of history / log / procedure / service below the schedule, as tabs.
    // Issue 14: the service panel in its column when the layout has one, else a tab.
    if (!L.service.empty()) draw_lower(Panel::kService, L.service, {});
    Panel p = ui.focus == Panel::kSchedule ? ui.lower_tab : ui.focus;
    if (p == Panel::kService && !L.service.empty()) p = Panel::kLog;
    std::string tabs;
    for (Panel q : {Panel::kHistory, Panel::kLog, Panel::kProcedure, Panel::kService}) {
      if (q == Panel::kService && !L.service.empty()) continue;  // it has its column
      if (!tabs.empty()) tabs += " ";
      tabs += q == p ? std::string("[") + PanelName(q) + "]" : std::string(PanelName(q));
    }
    draw_lower(p, L.tabbed, tabs);
  }
  if (overlay.line != nullptr && overlay.line->open()) {
    const Rect above{0, L.status.y - 1, L.width, L.status.y >= 1 ? 1 : 0};
    DrawCommandLine(c, L.status, above, *overlay.line, g);
  } else {
    DrawStatusLine(c, L.status, overlay.message, overlay.message_error, g);
  }
  if (overlay.limits) DrawLimits(c, {0, 0, L.width, L.height - 1}, vm, overlay.limits_selected, g);
  if (overlay.help) m.help_scroll = DrawHelp(c, {0, 0, L.width, L.height - 1}, HelpLines(ui.instructor), overlay.help_scroll, g);
  if (overlay.dialog != nullptr) DrawDialog(c, {0, 0, L.width, L.height}, *overlay.dialog, g);
  return m;
}

}  // namespace tiltops::console
