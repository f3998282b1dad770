#include "console/schedule_view.hpp"

#include <algorithm>

#include "console/panel_view.hpp"

namespace tiltops::console {

int ScheduleVisibleRows(const Rect& r) { return std::max(0, r.h - 2); }

int ColumnWidth(const char* header, int min, const std::vector<std::string>& texts) {
  int w = std::max(min, Columns(header));
  for (const std::string& t : texts) w = std::max(w, Columns(t));
  return w;
}

int DrawSchedule(Canvas& canvas, const Rect& r, const std::vector<ScheduleRow>& rows, int scroll, bool focused,
                  const Glyphs& g) {
  if (r.empty()) return -1;
  int commands = 0;
  for (const ScheduleRow& row : rows) commands += row.kind == ScheduleRow::Kind::kCommand ? 1 : 0;
  const int visible = ScheduleVisibleRows(r);
  const int first = ClampScroll(scroll, static_cast<int>(rows.size()), visible);
  std::string extra = std::to_string(commands) + " upcoming";
  if (visible <= 0) {
    extra += " (no room for rows)";  // not "rows 1-0 of 47"
  } else if (first > 0 || first + visible < static_cast<int>(rows.size())) {
    extra += ", rows " + std::to_string(first + 1) + "-" +
             std::to_string(std::min(static_cast<int>(rows.size()), first + visible)) + " of " +
             std::to_string(rows.size());
  }
  DrawPanelTitle(canvas, r, "Schedule", focused, g, extra, Style::kDim);
  if (r.h < 2) return -1;
  const bool show_at = r.w >= 100;
  const int right = r.right();
  std::vector<std::string> ins, ids, ats;
  for (int i = 0; i < visible && first + i < static_cast<int>(rows.size()); ++i) {
    const ScheduleRow& row = rows[static_cast<size_t>(first + i)];
    if (row.kind != ScheduleRow::Kind::kCommand) continue;
    ins.push_back(row.countdown);
    ids.push_back("#" + std::to_string(row.id));
    ats.push_back(row.at);
  }
  bool show_orbit = false;  // issue 13: which orbit knowledge, once there is more than one
  for (const ScheduleRow& row : rows) show_orbit = show_orbit || !row.orbit.empty();
  const int in_w = ColumnWidth("in", 10, ins), id_w = ColumnWidth("id", 6, ids), at_w = ColumnWidth("at", 10, ats);
  {
    RowWriter w(canvas, r.x + 1, r.y + 1, right);
    const bool u = g.utf8;
    w.Col("in", in_w, Style::kDim, u).Col("id", id_w, Style::kDim, u).Col("command", 10, Style::kDim, u);
    if (show_at) w.Col("at", at_w, Style::kDim, u);
    w.Col("planned", 13, Style::kDim, u).Col("final", 13, Style::kDim, u).Col("source", 11, Style::kDim, u);
    w.Col("state", 9, Style::kDim, u);
    if (show_orbit) w.Col("orbit", 5, Style::kDim, u);
    w.Rest("why", Style::kDim, u);
  }
  int selected = -1;
  for (int i = 0; i < visible && first + i < static_cast<int>(rows.size()); ++i) {
    const ScheduleRow& row = rows[static_cast<size_t>(first + i)];
    const int y = r.y + 2 + i;
    if (row.kind == ScheduleRow::Kind::kHold) {
      canvas.Put(r.x + 1, y, Fit(row.text, r.w - 1, g.utf8), Style::kAlarm, r.w - 1);
      continue;
    }
    if (row.kind == ScheduleRow::Kind::kSummary) {
      canvas.Put(r.x + 1, y, Fit(std::string("routine: ") + row.text, r.w - 1, g.utf8), Style::kDim, r.w - 1);
      continue;
    }
    const Style base = row.suspended ? Style::kDim : row.source == "operator" ? Style::kOperator : Style::kNormal;
    RowWriter w(canvas, r.x + 1, y, right);
    w.Col(row.countdown, in_w, row.countdown == "now" ? Style::kWarn : Style::kBold, g.utf8);
    w.Col("#" + std::to_string(row.id), id_w, Style::kDim, g.utf8);
    w.Col(row.command, 10, base, g.utf8);
    if (show_at) w.Col(row.at, at_w, Style::kDim, g.utf8);
    w.Col(row.planned, 13, base, g.utf8);
    w.Col(row.final_value, 13, row.final_value.rfind("auto", 0) == 0 ? Style::kDim : base, g.utf8);
    w.Col(row.source, 11, base, g.utf8);
    w.Col(row.state, 9, row.suspended ? Style::kAlarm : base, g.utf8);
    if (show_orbit) w.Col(row.orbit, 5, Style::kDim, g.utf8);
    // Why it is commanded; else who, when that says more than the source does.
    const bool plain_origin = row.origin == "operator" || row.origin == "ground loop" || row.origin == row.source;
    w.Rest(!row.why.empty() ? row.why : plain_origin ? std::string() : row.origin, Style::kDim, g.utf8);
    if (selected < 0) {
      selected = first + i;
      if (focused) canvas.Restyle({r.x + 1, y, r.w - 2, 1}, Style::kSelected);
    }
  }
  return selected;
}

}  // namespace tiltops::console
