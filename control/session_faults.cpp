// Session: the instructor's faults (issue 11). The fault model lives in the truth simulator
// (sim/faults.hpp) and the link effects in control/space_link.hpp; here the session's
// instructor-side API and what a lost frame still does on the ground.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "control/instructor_language.hpp"
#include "control/session.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::control {

std::string FaultConflict(const Session& session, const sim::FaultSpec& spec) {
  // Issue 28: the same fault twice over the same time would be one fault logged as two (and
  // clearing one would not end it): refused, naming the one already there.
  const double start = std::max(spec.at_s, session.time());
  const double end = spec.open_ended() ? std::numeric_limits<double>::infinity() : start + spec.duration_s;
  const std::string text = sim::DescribeFault(spec);
  for (const sim::FaultStatus& f : session.faults()) {
    if (f.cleared || f.text != text || !(start < f.end && f.start < end)) continue;
    const auto clock = [](double t) { return std::isfinite(t) ? util::FormatClock(t) : std::string("open end"); };
    return fmt::format("fault {} from {} to {} repeats fault #{} ({} to {}), which covers that time already (fault "
                       "clear {} first)",
                       text, clock(start), clock(end), f.id, clock(f.start), clock(f.end), f.id);
  }
  return {};
}

int Session::InjectFault(const sim::FaultSpec& spec, const std::string& origin) {
  if (const std::string conflict = FaultConflict(*this, spec); !conflict.empty()) throw std::invalid_argument(conflict);
  const int id = sim_.InjectFault(spec, origin);
  // The instructor's record only (the journal's faults tables, summary "instructor"): the
  // operator's event log never hears of a fault.
  if (journal_) journal_->Flush(*this);
  return id;
}

bool Session::ClearFault(int id) {
  const bool cleared = sim_.ClearFault(id);
  if (cleared && journal_) journal_->Flush(*this);
  return cleared;
}

void Session::OnFrameLost() {
  // No frame reached the ground: nothing to filter or record; only the clock-driven limits
  // (the telemetry age grows) are checked, as between frames.
  link_.CountLostFrame();
  CheckLimits(nullptr);
}

nlohmann::ordered_json Session::InstructorSummary() const {
  using Json = nlohmann::ordered_json;
  Json list = Json::array();
  for (const sim::FaultStatus& f : faults()) {
    list.push_back(Json{{"id", f.id},
                        {"kind", std::string(sim::ToString(f.kind))},
                        {"text", f.text},
                        {"origin", f.origin},
                        {"start_s", f.start},
                        {"end_s", std::isfinite(f.end) ? Json(f.end) : Json(nullptr)},
                        {"cleared", f.cleared},
                        {"active", f.active}});
  }
  return Json{{"faults", list},
              {"uplink_lost", link_.lost()},
              {"uplink_delayed", link_.delayed()},
              {"frames_lost", link_.frames_lost()}};
}

}  // namespace tiltops::control
