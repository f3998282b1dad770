#include "console/procedure_view.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "console/panel_view.hpp"

namespace tiltops::console {
namespace {

using State = scripting::StepStatus::State;

const char* StepMark(State s, const Glyphs& g) {
  switch (s) {
    case State::kPending: return g.pending;
    case State::kRunning: return g.current;
    case State::kPassed: return g.pass;
    case State::kFailed: return g.fail;
  }
  return "?";
}

Style StepStyle(State s) {
  switch (s) {
    case State::kPending: return Style::kDim;
    case State::kRunning: return Style::kSelected;
    case State::kPassed: return Style::kGood;
    case State::kFailed: return Style::kError;
  }
  return Style::kNormal;
}

void DrawSource(Canvas& canvas, const Rect& r, const ProcedureModel& m, int scroll) {
  const auto& lines = m.view.source_lines;
  if (r.empty() || lines.empty()) return;
  const int n = static_cast<int>(lines.size());
  const int current = m.view.current_line;  // 1-based, 0 when unknown
  int first = (current > 0 ? current - 1 - r.h / 3 : 0) + scroll;
  first = std::clamp(first, 0, std::max(0, n - r.h));
  const int num_w = static_cast<int>(std::to_string(n).size());
  for (int i = 0; i < r.h && first + i < n; ++i) {
    const int line_no = first + i + 1;
    const bool here = line_no == current;
    const std::string num = fmt::format("{:>{}} ", line_no, num_w);
    int x = r.x;
    x += canvas.Put(x, r.y + i, here ? ">" : " ", Style::kSelected);
    x += canvas.Put(x, r.y + i, num, Style::kDim);
    canvas.Put(x, r.y + i, Fit(lines[static_cast<size_t>(first + i)], r.right() - x), here ? Style::kSelected : Style::kNormal,
               r.right() - x);
  }
}

// Steps and checks, one per row; returns the rows used.
int DrawSteps(Canvas& canvas, const Rect& r, const ProcedureModel& m, const Glyphs& g) {
  int y = r.y;
  for (const scripting::StepStatus& s : m.view.steps) {
    if (y >= r.bottom()) break;
    int x = r.x;
    x += canvas.Put(x, y, std::string(StepMark(s.state, g)) + " ", StepStyle(s.state));
    std::string t = s.name + (s.message.empty() ? "" : " (" + s.message + ")");
    canvas.Put(x, y, Fit(t, r.right() - x, g.utf8), StepStyle(s.state), r.right() - x);
    ++y;
  }
  return y - r.y;
}

void DrawChecks(Canvas& canvas, const Rect& r, const ProcedureModel& m, const Glyphs& g) {
  if (r.empty()) return;
  const int n = static_cast<int>(m.checks.size());
  const int first = std::max(0, n - r.h);  // the latest checks
  for (int i = first; i < n; ++i) {
    const control::CheckRecord& c = m.checks[static_cast<size_t>(i)];
    const int y = r.y + (i - first);
    int x = r.x;
    x += canvas.Put(x, y, c.passed ? "PASS " : "FAIL ", c.passed ? Style::kGood : Style::kError);
    x += canvas.Put(x, y, FormatClock(c.t_s) + " ", Style::kDim);
    canvas.Put(x, y, Fit(c.text, r.right() - x, g.utf8), c.passed ? Style::kNormal : Style::kError, r.right() - x);
  }
}

}  // namespace

void DrawProcedure(Canvas& canvas, const Rect& r, const ProcedureModel& m, int scroll, bool focused, const Glyphs& g,
                   const std::string& tabs) {
  if (r.empty()) return;
  std::string extra;
  if (m.loaded) {
    extra = m.view.name + ": " + m.state;
    if (!m.checks.empty()) extra += ", checks " + std::to_string(m.passed) + " passed " + std::to_string(m.failed) + " failed";
  }
  DrawPanelTitle(canvas, r, tabs.empty() ? "Procedure" : tabs, focused, g, extra,
                 m.failed > 0 || m.view.state == scripting::ProcedureState::kFailed ? Style::kError : Style::kDim);
  Rect body = r.Below(1);
  if (body.empty()) return;
  if (!m.loaded) {
    canvas.Put(body.x + 1, body.y, "no procedure (:proc run NAME starts one); the ground loop runs alone", Style::kDim,
               body.w - 1);
    if (!m.checks.empty()) DrawChecks(canvas, body.Below(1), m, g);
    return;
  }
  // Issue 29: with live procedures beside the plan, one row each (name, state, current step);
  // the rest of the panel is the focused one's (▸).
  if (m.all.size() > 1) {
    for (const scripting::ProcedureView& v : m.all) {
      if (body.empty()) return;
      const bool here = v.name == m.view.name && v.path == m.view.path && v.state == m.view.state;
      const bool bad = v.state == scripting::ProcedureState::kFailed || v.state == scripting::ProcedureState::kAborted ||
                       v.checks_failed > 0;
      std::string row = std::string(here ? g.current : " ") + " " + v.name + ": " +
                        (v.state == scripting::ProcedureState::kFinished ? v.outcome : v.state_text);
      if (!v.current_step.empty()) row += ", step " + v.current_step;
      canvas.Put(body.x + 1, body.y, Fit(row, body.w - 1, g.utf8), bad ? Style::kError : here ? Style::kSelected : Style::kNormal,
                 body.w - 1);
      body = body.Below(1);
    }
    if (body.empty()) return;
  }
  // Status line: what it waits for, or its error, or its question.
  std::string status = m.view.state_text;
  Style status_style = Style::kNormal;
  if (!m.view.error.empty()) {
    status = m.view.error;
    status_style = Style::kError;
  } else if (m.view.prompt.active) {
    status = "asks: " + m.view.prompt.text + "  (r: answer)";
    status_style = Style::kWarn;
  }
  if (!m.view.current_step.empty()) status = "step " + m.view.current_step + (status.empty() ? "" : " - " + status);
  canvas.Put(body.x + 1, body.y, Fit(status, body.w - 1, g.utf8), status_style, body.w - 1);
  body = body.Below(1);
  if (body.empty()) return;
  if (body.w >= 90) {
    const int src_w = body.w * 3 / 5;
    DrawSource(canvas, {body.x, body.y, src_w, body.h}, m, scroll);
    const Rect side{body.x + src_w + 1, body.y, body.w - src_w - 1, body.h};
    const int used = DrawSteps(canvas, side, m, g);
    if (used + 1 < side.h) DrawChecks(canvas, side.Below(used + (used > 0 ? 1 : 0)), m, g);
    return;
  }
  // Narrow: the steps on one line, the source, the latest checks at the bottom.
  {
    int x = body.x + 1;
    for (const scripting::StepStatus& s : m.view.steps) {
      if (x >= body.right()) break;
      x += canvas.Put(x, body.y, std::string(StepMark(s.state, g)) + s.name + "  ", StepStyle(s.state), body.right() - x);
    }
    if (!m.view.steps.empty()) body = body.Below(1);
  }
  const int check_rows = m.checks.empty() ? 0 : std::min(static_cast<int>(m.checks.size()), std::max(0, body.h / 3));
  DrawSource(canvas, {body.x, body.y, body.w, body.h - check_rows}, m, scroll);
  if (check_rows > 0) DrawChecks(canvas, {body.x + 1, body.bottom() - check_rows, body.w - 1, check_rows}, m, g);
}

}  // namespace tiltops::console
