#include "console/log_view.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "console/panel_view.hpp"
#include "console/schedule_view.hpp"

namespace tiltops::console {

int HistoryVisibleRows(const Rect& r) { return std::max(0, r.h - 2); }

int DrawHistory(Canvas& canvas, const Rect& r, const std::vector<HistoryRow>& rows, int scroll, bool focused,
                const Glyphs& g, const std::string& tabs, int highlight) {
  if (r.empty()) return -1;
  const int visible = HistoryVisibleRows(r);
  const int first = ClampScroll(scroll, static_cast<int>(rows.size()), visible);
  const int last = std::min(static_cast<int>(rows.size()), first + visible);
  // (No count: the console builds only the rows it can show, a session's worth would cost
  // every frame; / searches all of them.)
  DrawPanelTitle(canvas, r, tabs.empty() ? "History" : tabs, focused, g, "closed commands, newest first", Style::kDim);
  if (r.h < 2) return -1;
  std::vector<std::string> times, ids;
  int selected = -1;
  for (int i = first; i < last; ++i) {
    const HistoryRow& row = rows[static_cast<size_t>(i)];
    times.push_back(row.time);
    ids.push_back("#" + std::to_string(row.id));
    if (highlight != 0 && row.id == highlight) selected = i;
  }
  const bool match = selected >= 0;
  if (!match && first < last) selected = first;
  const int time_w = ColumnWidth("closed", 10, times), id_w = ColumnWidth("id", 6, ids);
  {
    RowWriter w(canvas, r.x + 1, r.y + 1, r.right());
    const bool u = g.utf8;
    w.Col("closed", time_w, Style::kDim, u).Col("id", id_w, Style::kDim, u).Col("command", 10, Style::kDim, u);
    w.Col("planned", 13, Style::kDim, u).Col("final", 13, Style::kDim, u).Col("source", 11, Style::kDim, u);
    w.Col("state", 9, Style::kDim, u).Col("verify", 9, Style::kDim, u).Rest("reason / why", Style::kDim, u);
  }
  for (int i = first; i < last; ++i) {
    const HistoryRow& row = rows[static_cast<size_t>(i)];
    const Style base = row.source == "operator" ? Style::kOperator : Style::kNormal;
    const Style state = row.state == "executed" ? Style::kGood : row.state == "rejected" ? Style::kError : Style::kWarn;
    const int y = r.y + 2 + (i - first);
    RowWriter w(canvas, r.x + 1, y, r.right());
    w.Col(row.time, time_w, Style::kDim, g.utf8).Col("#" + std::to_string(row.id), id_w, Style::kDim, g.utf8);
    w.Col(row.command, 10, base, g.utf8).Col(row.planned, 13, base, g.utf8).Col(row.final_value, 13, base, g.utf8);
    const Style verify = row.verification == "verified" ? Style::kGood
                         : row.verification == "failed"  ? Style::kError
                                                         : Style::kDim;
    w.Col(row.source, 11, base, g.utf8).Col(row.state, 9, state, g.utf8).Col(row.verification, 9, verify, g.utf8);
    w.Rest(row.reason, Style::kDim, g.utf8);
    if (i == selected && (focused || match)) canvas.Restyle({r.x + 1, y, r.w - 2, 1}, Style::kSelected);
  }
  return selected;
}

int LogVisibleRows(const Rect& r, size_t alarms) {
  return std::max(0, r.h - 1 - static_cast<int>(std::min<size_t>(alarms, static_cast<size_t>(std::max(0, r.h / 2)))));
}

int DrawLog(Canvas& canvas, const Rect& r, const std::vector<LogRow>& rows, const std::vector<AlarmRow>& alarms,
            int scroll, bool focused, const Glyphs& g, const std::string& tabs, long highlight) {
  if (r.empty()) return -1;
  int unacked = 0;
  for (const AlarmRow& a : alarms) unacked += a.acknowledged ? 0 : 1;
  DrawPanelTitle(canvas, r, tabs.empty() ? "Log" : tabs, focused, g,
                 unacked > 0 ? std::to_string(unacked) + " alarm(s) to acknowledge (a)" : "events, newest last",
                 unacked > 0 ? Style::kAlarm : Style::kDim);  // as the header's badge
  int y = r.y + 1;
  // Alarms stay on top until acknowledged (and, once acknowledged, while still active).
  const int alarm_rows = static_cast<int>(std::min<size_t>(alarms.size(), static_cast<size_t>(std::max(0, r.h / 2))));
  std::vector<std::string> times;
  for (int i = 0; i < alarm_rows; ++i) times.push_back(alarms[static_cast<size_t>(i)].time);
  const int visible = LogVisibleRows(r, alarms.size());
  const int n = static_cast<int>(rows.size());
  const int back = ClampScroll(scroll, n, visible);
  const int first = std::max(0, n - visible - back);
  const int last = std::min(n, first + visible);
  int selected = -1;
  for (int i = first; i < last; ++i) {
    times.push_back(rows[static_cast<size_t>(i)].time);
    if (highlight >= 0 && rows[static_cast<size_t>(i)].seq == highlight) selected = i;
  }
  const bool match = selected >= 0;
  if (!match && first < last) selected = last - 1;
  const int time_w = ColumnWidth("", 10, times);
  for (int i = 0; i < alarm_rows; ++i) {
    const AlarmRow& a = alarms[static_cast<size_t>(i)];
    const bool red = a.level == control::AlarmLevel::kRed;
    const std::string state = fmt::format("#{} {}", a.id, a.acknowledged ? "ack'd, active" : a.active ? red ? "ALARM" : "CAUTION"
                                                                         : red ? "ALARM (cleared)" : "CAUTION (clr)");
    // Red on red, yellow on yellow; acknowledged, the colour alone (issue 28).
    const Style st = a.acknowledged ? (red ? Style::kError : Style::kWarn) : LevelStyle(a.level);
    RowWriter w(canvas, r.x + 1, y++, r.right());
    w.Col(a.time, time_w, st, g.utf8).Col(state, 19, st, g.utf8);
    w.Rest(a.text, st, g.utf8);
  }
  for (int i = first; i < last; ++i) {
    const LogRow& row = rows[static_cast<size_t>(i)];
    RowWriter w(canvas, r.x + 1, y, r.right());
    w.Col(row.time, time_w, Style::kDim, g.utf8)
        .Col(row.source, 12, row.style == Style::kOperator ? Style::kOperator : Style::kDim, g.utf8);
    w.Rest(row.text, row.style, g.utf8);
    if (i == selected && (focused || match)) canvas.Restyle({r.x + 1, y, r.w - 2, 1}, Style::kSelected);
    ++y;
  }
  return selected;
}

}  // namespace tiltops::console
