#include "console/log_view.hpp"

#include <algorithm>

#include "console/panel_view.hpp"

namespace tiltops::console {

int HistoryVisibleRows(const Rect& r) { return std::max(0, r.h - 2); }

void DrawHistory(Canvas& canvas, const Rect& r, const std::vector<HistoryRow>& rows, int scroll, bool focused,
                 const Glyphs& g, const std::string& tabs) {
  if (r.empty()) return;
  const int visible = HistoryVisibleRows(r);
  const int first = ClampScroll(scroll, static_cast<int>(rows.size()), visible);
  DrawPanelTitle(canvas, r, tabs.empty() ? "History" : tabs, focused, g,
                 std::to_string(rows.size()) + (rows.size() == 1 ? " command" : " commands") + ", newest first",
                 Style::kDim);
  if (r.h < 2) return;
  {
    RowWriter w(canvas, r.x + 1, r.y + 1, r.right());
    w.Col("closed", 10, Style::kDim).Col("id", 6, Style::kDim).Col("command", 10, Style::kDim);
    w.Col("planned", 13, Style::kDim).Col("final", 13, Style::kDim).Col("source", 11, Style::kDim);
    w.Col("state", 9, Style::kDim).Rest("reason / why", Style::kDim);
  }
  for (int i = 0; i < visible && first + i < static_cast<int>(rows.size()); ++i) {
    const HistoryRow& row = rows[static_cast<size_t>(first + i)];
    const Style base = row.source == "operator" ? Style::kOperator : Style::kNormal;
    const Style state = row.state == "executed" ? Style::kGood : row.state == "rejected" ? Style::kError : Style::kWarn;
    RowWriter w(canvas, r.x + 1, r.y + 2 + i, r.right());
    w.Col(row.time, 10, Style::kDim, g.utf8).Col("#" + std::to_string(row.id), 6, Style::kDim, g.utf8);
    w.Col(row.command, 10, base, g.utf8).Col(row.planned, 13, base, g.utf8).Col(row.final_value, 13, base, g.utf8);
    w.Col(row.source, 11, base, g.utf8).Col(row.state, 9, state, g.utf8).Rest(row.reason, Style::kDim, g.utf8);
  }
}

int LogVisibleRows(const Rect& r, size_t alarms) {
  return std::max(0, r.h - 1 - static_cast<int>(std::min<size_t>(alarms, static_cast<size_t>(std::max(0, r.h / 2)))));
}

void DrawLog(Canvas& canvas, const Rect& r, const std::vector<LogRow>& rows, const std::vector<AlarmRow>& alarms,
             int scroll, bool focused, const Glyphs& g, const std::string& tabs) {
  if (r.empty()) return;
  int unacked = 0;
  for (const AlarmRow& a : alarms) unacked += a.acknowledged ? 0 : 1;
  DrawPanelTitle(canvas, r, tabs.empty() ? "Log" : tabs, focused, g,
                 unacked > 0 ? std::to_string(unacked) + " alarm(s) to acknowledge (a)" : "events, newest last",
                 unacked > 0 ? Style::kAlarm : Style::kDim);
  int y = r.y + 1;
  // Alarms stay on top until acknowledged (and, once acknowledged, while still active).
  const int alarm_rows = static_cast<int>(std::min<size_t>(alarms.size(), static_cast<size_t>(std::max(0, r.h / 2))));
  for (int i = 0; i < alarm_rows; ++i) {
    const AlarmRow& a = alarms[static_cast<size_t>(i)];
    const std::string state = a.acknowledged ? "ack'd, active" : a.active ? "ALARM" : "ALARM (cleared)";
    RowWriter w(canvas, r.x + 1, y++, r.right());
    w.Col(a.time, 10, Style::kAlarm, g.utf8).Col(state, 15, a.acknowledged ? Style::kWarn : Style::kAlarm, g.utf8);
    w.Rest(a.text, a.acknowledged ? Style::kWarn : Style::kAlarm, g.utf8);
  }
  const int visible = LogVisibleRows(r, alarms.size());
  const int n = static_cast<int>(rows.size());
  const int back = ClampScroll(scroll, n, visible);
  const int first = std::max(0, n - visible - back);
  for (int i = first; i < std::min(n, first + visible); ++i) {
    const LogRow& row = rows[static_cast<size_t>(i)];
    RowWriter w(canvas, r.x + 1, y++, r.right());
    w.Col(row.time, 10, Style::kDim, g.utf8).Col(row.source, 12, row.style == Style::kOperator ? Style::kOperator : Style::kDim, g.utf8);
    w.Rest(row.text, row.style, g.utf8);
  }
}

}  // namespace tiltops::console
