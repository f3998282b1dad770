#include "console/instructor_view.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "console/panel_view.hpp"
#include "sim/units.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::console {
namespace {

int Rank(const std::string& state) {
  return state == "ACTIVE" ? 0 : state == "scheduled" ? 1 : 2;
}

std::string Signed(double v, int decimals) {
  return std::isfinite(v) ? fmt::format("{:+.{}f}", v, decimals) : std::string("-");
}

}  // namespace

InstructorModel BuildInstructorModel(const control::Session& s) {
  InstructorModel m;
  m.shown = true;
  const sim::Vector8<double>& x = s.truth().state();
  const control::EkfVector& e = s.ekf().x();
  const control::FrameRecord* f = s.latest();
  m.rows = {{"roll", deg(x(sim::kRoll)), deg(e(sim::kRoll))},
            {"pitch", deg(x(sim::kPitch)), deg(e(sim::kPitch))},
            {"yaw", deg(x(sim::kYaw)), deg(e(sim::kYaw))},
            {"pivot", deg(x(sim::kPivot)), f != nullptr ? (*f)[control::kChPivot] : std::numeric_limits<double>::quiet_NaN()}};
  for (const sim::FaultStatus& st : s.faults()) {
    InstructorFaultRow row;
    row.id = st.id;
    row.text = st.text;
    row.window = util::FormatClock(st.start) + "-" + (std::isfinite(st.end) ? util::FormatClock(st.end) : "open");
    row.state = st.active ? "ACTIVE" : st.cleared ? "cleared" : st.start > s.time() ? "scheduled" : "over";
    m.faults.push_back(row);
  }
  std::stable_sort(m.faults.begin(), m.faults.end(),
                   [](const InstructorFaultRow& a, const InstructorFaultRow& b) { return Rank(a.state) < Rank(b.state); });
  m.uplink_lost = s.link().lost();
  m.uplink_delayed = s.link().delayed();
  m.frames_lost = s.link().frames_lost();
  return m;
}

void DrawInstructor(Canvas& c, const Rect& r, const InstructorModel& m, const Glyphs& g) {
  if (r.empty() || !m.shown) return;
  const int active = static_cast<int>(std::count_if(m.faults.begin(), m.faults.end(),
                                                    [](const InstructorFaultRow& f) { return f.state == "ACTIVE"; }));
  DrawPanelTitle(c, r, "Instructor", false, g, fmt::format("{} fault(s), {} active", m.faults.size(), active),
                 active > 0 ? Style::kAlarm : Style::kTruth);
  int y = r.y + 1;
  const int right = r.right();
  if (y < r.bottom()) {
    RowWriter(c, r.x + 1, y++, right).Col("", 6).Col("truth", 9, Style::kTruth).Col("ground", 9, Style::kEst).Col("diff", 9, Style::kDim);
  }
  for (const InstructorRow& row : m.rows) {
    if (y >= r.bottom()) return;
    const double diff = row.truth - row.est;
    const bool off = std::isfinite(diff) && std::abs(diff) > (row.name == "pivot" ? 0.01 : 0.05);
    RowWriter(c, r.x + 1, y++, right)
        .Col(row.name, 6)
        .Col(Signed(row.truth, 4), 9, Style::kTruth)
        .Col(Signed(row.est, 4), 9, Style::kEst)
        .Col(Signed(diff, 4), 9, off ? Style::kWarn : Style::kDim);
  }
  if (y < r.bottom()) {
    RowWriter(c, r.x + 1, y++, right)
        .Rest(fmt::format("link: {} cmd lost, {} late, {} frames lost", m.uplink_lost, m.uplink_delayed, m.frames_lost),
              m.uplink_lost + m.frames_lost > 0 ? Style::kWarn : Style::kDim, g.utf8);
  }
  if (m.faults.empty() && y < r.bottom()) {
    RowWriter(c, r.x + 1, y, right).Rest("no faults (:fault KIND ... injects one)", Style::kDim, g.utf8);
    return;
  }
  for (const InstructorFaultRow& f : m.faults) {
    if (y >= r.bottom()) return;
    const Style st = f.state == "ACTIVE" ? Style::kAlarm : f.state == "scheduled" ? Style::kWarn : Style::kDim;
    RowWriter(c, r.x + 1, y++, right)
        .Col(fmt::format("#{}", f.id), 4, st)
        .Col(f.state, 9, st)
        .Col(f.window, 17, Style::kDim)
        .Rest(f.text, st, g.utf8);
  }
}

}  // namespace tiltops::console
