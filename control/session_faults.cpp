// Session: the instructor's faults (issue 11). The fault model lives in the truth simulator
// (sim/faults.hpp) and the link effects in control/space_link.hpp; here the session's
// instructor-side API and what a lost frame still does on the ground.
#include <cmath>

#include "control/journal.hpp"
#include "control/session.hpp"

namespace tiltops::control {

int Session::InjectFault(const sim::FaultSpec& spec, const std::string& origin) {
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
