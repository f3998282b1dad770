#include "console/schedule_view.hpp"

#include "console/panel_view.hpp"

namespace tiltops::console {

int ScheduleVisibleRows(const Rect& r) { return std::max(0, r.h - 2); }

void DrawSchedule(Canvas& canvas, const Rect& r, const std::vector<ScheduleRow>& rows, int scroll, bool focused,
                  const Glyphs& g) {
  if (r.empty()) return;
  int commands = 0;
  for (const ScheduleRow& row : rows) commands += row.kind == ScheduleRow::Kind::kCommand ? 1 : 0;
  const int visible = ScheduleVisibleRows(r);
  const int first = ClampScroll(scroll, static_cast<int>(rows.size()), visible);
  std::string extra = std::to_string(commands) + " upcoming";
  if (first > 0 || first + visible < static_cast<int>(rows.size())) {
    extra += ", rows " + std::to_string(first + 1) + "-" +
             std::to_string(std::min(static_cast<int>(rows.size()), first + visible)) + " of " +
             std::to_string(rows.size());
  }
  DrawPanelTitle(canvas, r, "Schedule", focused, g, extra, Style::kDim);
  if (r.h < 2) return;
  const bool show_at = r.w >= 100;
  const int right = r.right();
  {
    RowWriter w(canvas, r.x + 1, r.y + 1, right);
    w.Col("in", 10, Style::kDim).Col("id", 6, Style::kDim).Col("command", 10, Style::kDim);
    if (show_at) w.Col("at", 10, Style::kDim);
    w.Col("planned", 13, Style::kDim).Col("final", 13, Style::kDim).Col("source", 11, Style::kDim);
    w.Col("state", 9, Style::kDim).Rest("why", Style::kDim);
  }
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
    w.Col(row.countdown, 10, row.countdown == "now" ? Style::kWarn : Style::kBold, g.utf8);
    w.Col("#" + std::to_string(row.id), 6, Style::kDim, g.utf8);
    w.Col(row.command, 10, base, g.utf8);
    if (show_at) w.Col(row.at, 10, Style::kDim, g.utf8);
    w.Col(row.planned, 13, base, g.utf8);
    w.Col(row.final_value, 13, row.final_value.rfind("auto", 0) == 0 ? Style::kDim : base, g.utf8);
    w.Col(row.source, 11, base, g.utf8);
    w.Col(row.state, 9, row.suspended ? Style::kAlarm : base, g.utf8);
    // Why it is commanded; else who, when that says more than the source does.
    const bool plain_origin = row.origin == "operator" || row.origin == "ground loop" || row.origin == row.source;
    w.Rest(!row.why.empty() ? row.why : plain_origin ? std::string() : row.origin, Style::kDim, g.utf8);
  }
}

}  // namespace tiltops::console
