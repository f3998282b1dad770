#include "console/limits_view.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "console/panel_view.hpp"

namespace tiltops::console {

std::vector<LimitsViewRow> LimitsViewRows(const ViewModel& vm) {
  std::vector<LimitsViewRow> rows;
  for (size_t i = 0; i < vm.limits.size(); ++i) {
    const control::LimitRow& l = vm.limits[i];
    LimitsViewRow r;
    r.limit_row = static_cast<int>(i);
    r.alarm_id = l.alarm_id;
    r.acknowledged = l.alarm_id == 0 || l.acknowledged;
    r.level = l.alarm != control::AlarmLevel::kNone && (l.active || !l.acknowledged) ? l.alarm : l.value_level;
    rows.push_back(r);
  }
  for (const AlarmRow& a : vm.alarms) {
    const bool limit = std::any_of(vm.limits.begin(), vm.limits.end(), [&](const control::LimitRow& l) { return l.alarm_id == a.id; });
    if (limit) continue;
    rows.push_back({-1, a.id, a.acknowledged, a.time + "  " + a.text, a.level});
  }
  return rows;
}

int DrawLimits(Canvas& canvas, const Rect& r, const ViewModel& vm, int selected, const Glyphs& g) {
  if (r.empty()) return -1;
  canvas.Fill(r, U' ', Style::kNormal);
  DrawPanelTitle(canvas, r, "Limits", true, g, "Enter acknowledges its alarm, a every alarm, Esc closes", Style::kDim);
  const std::vector<LimitsViewRow> rows = LimitsViewRows(vm);
  const int n = static_cast<int>(rows.size());
  if (n == 0) return -1;
  selected = std::clamp(selected, 0, n - 1);
  // Columns by width: name, value, yellow, red, state; "watched" where it fits.
  const bool watched_col = r.w >= 110;
  const int name_w = 16, num_w = r.w >= 80 ? 13 : 10, watch_w = 30;
  const int visible = std::max(0, r.h - 2);
  const int first = std::clamp(selected - visible / 2, 0, std::max(0, n - visible));
  int y = r.y + 1;
  {
    RowWriter w(canvas, r.x + 1, y++, r.right());
    w.Col("limit", name_w, Style::kDim).Col("value", num_w, Style::kDim).Col("yellow", num_w, Style::kDim);
    w.Col("red", num_w, Style::kDim);
    if (watched_col) w.Col("watched", watch_w, Style::kDim);
    w.Rest("state", Style::kDim);
  }
  for (int i = first; i < n && y < r.bottom(); ++i, ++y) {
    const LimitsViewRow& row = rows[static_cast<size_t>(i)];
    RowWriter w(canvas, r.x + 1, y, r.right());
    if (row.limit_row < 0) {
      w.Col(fmt::format("alarm #{}", row.alarm_id), name_w, Style::kBold);
      w.Rest(row.text + (row.acknowledged ? "" : "  (unacknowledged)"), LevelStyle(row.level), g.utf8);
    } else {
      const control::LimitRow& l = vm.limits[static_cast<size_t>(row.limit_row)];
      const auto level_text = [&](double v) {
        const std::string t = std::isnan(v) ? "off" : control::LimitValueText(v, l.unit);
        return l.below && !std::isnan(v) ? "<" + t : t;
      };
      w.Col(l.name, name_w, Style::kBold, g.utf8);
      w.Col(control::LimitValueText(l.value, l.unit), num_w, l.watched ? LevelStyle(l.value_level) : Style::kDim, g.utf8);
      w.Col(level_text(l.yellow), num_w, Style::kWarn, g.utf8).Col(level_text(l.red), num_w, Style::kError, g.utf8);
      if (watched_col) w.Col(l.watched ? l.watch_note : "not yet: " + l.watch_note, watch_w, Style::kDim, g.utf8);
      std::string state = l.state;
      if (l.alarm_id != 0) state = fmt::format("#{} {}", l.alarm_id, state);
      if (!l.watched && !watched_col) state += " (" + l.watch_note + ")";
      w.Rest(state, l.alarm != control::AlarmLevel::kNone ? LevelStyle(row.level) : l.watched ? Style::kGood : Style::kDim,
             g.utf8);
    }
    if (i == selected) canvas.Restyle({r.x + 1, y, std::min(name_w, r.w - 2), 1}, Style::kSelected);
  }
  return selected;
}

}  // namespace tiltops::console
