// summary.json: what a run achieved, measured from its own record.
//   tracking: truth − reference per axis over the last 24 h (or the whole run if shorter)
//   tracking_estimated: estimate − reference over the same window (what operators see)
//   ekf_error: estimate − truth at 30 min, 1 h and 2 h (paper Fig. 8)
//   pivot: min/max against the limit; torquer: duty and switch count
//   service: beam error, EIRP loss, polarization, stations from settle_s on (issue 14)
//   alarms: raised (every onset and escalation), by key, unacknowledged at the end
//   performance: wall time, speed factor, where the time went, integrator work
//   result: the verdict (control/run_verdict.hpp), with its reasons
// Built as a JSON value (nlohmann::ordered_json: the key order is the file's); numbers are
// rounded to the decimals that mean something. Laid out one top-level key a line.
#include <cmath>
#include <map>

#include "control/peak_rss.hpp"
#include "control/run_verdict.hpp"
#include "control/session.hpp"
#include "sim/units.hpp"
#include "tiltops_version.hpp"
#include "util/demand.hpp"

namespace tiltops::control {
namespace {

using Json = nlohmann::ordered_json;

// v rounded to `decimals` (null when not finite); +0.0 turns −0 into 0.
Json Fixed(double v, int decimals = 6) {
  if (!std::isfinite(v)) return nullptr;
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale + 0.0;
}

// Compact JSON with ", " and ": " between items (the layout summary.json has always had).
std::string Inline(const Json& j) {
  if (j.is_object()) {
    std::string s = "{";
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it != j.begin()) s += ", ";
      s += Json(it.key()).dump() + ": " + Inline(it.value());
    }
    return s + "}";
  }
  if (j.is_array()) {
    std::string s = "[";
    for (size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + Inline(j[i]);
    return s + "]";
  }
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);  // bad UTF-8 from a procedure never throws
}

}  // namespace

std::string SummaryText(const nlohmann::ordered_json& summary) {
  std::string out = "{\n";
  for (auto it = summary.begin(); it != summary.end(); ++it) {
    out += "  " + Json(it.key()).dump() + ": " + Inline(it.value()) + (std::next(it) == summary.end() ? "\n" : ",\n");
  }
  return out + "}\n";
}

nlohmann::ordered_json Session::SummaryObject(double wall_s, const Json& extra) const {
  const double window = std::min(86400.0, t_);
  Json j;
  j["scenario"] = scenario_.name;
  j["scenario_file"] = scenario_.source_path;
  j["seed"] = scenario_.seed;
  j["feedback"] = scenario_.control.feedback == sim::FeedbackSource::kTruth ? "truth" : "estimate";
  j["duration_s"] = Fixed(t_, 3);
  j["frames"] = history_.size();

  auto axis_stats = [&](Channel c) {
    const TelemetryHistory::WindowStats s = history_.Stats(c, window);
    return Json{{"rms_deg", Fixed(s.rms)}, {"max_deg", Fixed(s.max_abs)}, {"mean_deg", Fixed(s.mean)}};
  };
  j["tracking"] = Json{{"window_s", Fixed(window, 1)},
                       {"roll", axis_stats(kChRollErr)},
                       {"pitch", axis_stats(kChPitchErr)},
                       {"yaw", axis_stats(kChYawErr)}};
  j["tracking_estimated"] = Json{{"window_s", Fixed(window, 1)},
                                 {"roll", axis_stats(kChRollEstErr)},
                                 {"pitch", axis_stats(kChPitchEstErr)},
                                 {"yaw", axis_stats(kChYawEstErr)}};
  Json ekf = Json::object();
  for (auto [label, at] : {std::pair{"t_30min", 1800.0}, std::pair{"t_1h", 3600.0}, std::pair{"t_2h", 7200.0}}) {
    const size_t i = history_.LowerBound(at);
    if (!scenario_.estimator.enabled || i >= history_.size()) {
      ekf[label] = nullptr;
      continue;
    }
    const FrameRecord& r = history_[i];
    ekf[label] = Json{{"roll_deg", Fixed(r[kChRollEkfErr])},
                      {"pitch_deg", Fixed(r[kChPitchEkfErr])},
                      {"yaw_deg", Fixed(r[kChYawEkfErr])},
                      {"yaw_sigma_deg", Fixed(r[kChYawSigma])}};
  }
  j["ekf_error"] = ekf;

  const TelemetryHistory::WindowStats pivot = history_.Stats(kChPivot, t_ + 1.0);
  j["pivot"] = Json{{"min_deg", Fixed(pivot.min)},
                    {"max_deg", Fixed(pivot.max)},
                    {"limit_deg", Fixed(deg(scenario_.spacecraft.pivot_max_rad))}};
  // Whole-run counts: the history keeps running statistics, not every frame.
  const long on = history_.nonzero_frames(kChTorquer), switches = history_.changes(kChTorquer);
  const double frames = static_cast<double>(history_.size());
  j["torquer"] = Json{{"duty", Fixed(history_.empty() ? 0.0 : static_cast<double>(on) / frames, 4)},
                      {"switches", switches}};
  const TelemetryHistory::WindowStats h = history_.Stats(kChH, t_ + 1.0);
  j["wheel"] = Json{{"h_min_Nms", Fixed(h.min)}, {"h_max_Nms", Fixed(h.max)}};

  // Over every command of the run, retired from memory or not.
  const CommandQueue::Tally tally = queue_.Count();
  std::map<std::string, int> by_state, by_source;
  for (int s = 0; s < static_cast<int>(tally.by_state.size()); ++s) {
    if (tally.by_state[static_cast<size_t>(s)] > 0) {
      by_state[std::string(ToString(static_cast<CommandState>(s)))] = tally.by_state[static_cast<size_t>(s)];
    }
  }
  for (int s = 0; s < static_cast<int>(tally.by_source_excluding_pitch.size()); ++s) {
    if (tally.by_source_excluding_pitch[static_cast<size_t>(s)] > 0) {
      by_source[std::string(ToString(static_cast<CommandSource>(s)))] =
          tally.by_source_excluding_pitch[static_cast<size_t>(s)];
    }
  }
  const std::array<int, 4> verification = tally.by_verification;  // issue 11
  j["commands"] = Json{{"total", tally.total},
                       {"by_state", Json(by_state)},
                       {"by_source_excluding_pitch_ref", Json(by_source)},
                       {"verification", Json{{"verified", verification[2]}, {"failed", verification[3]},
                                             {"pending", verification[1]}, {"unchecked", verification[0]}}}};
  Json list = Json::array();
  for (const CheckRecord& c : checks_) {
    list.push_back(Json{{"t_s", Fixed(c.t_s, 3)}, {"procedure", c.procedure}, {"passed", c.passed}, {"text", c.text}});
  }
  j["checks"] = Json{{"passed", static_cast<int>(checks_.size()) - failed_checks()},
                     {"failed", failed_checks()},
                     {"list", list}};
  j["alarms_raised"] = alarms_.raised_total();
  Json by_key = Json::object();
  for (const auto& [key, c] : alarms_.counts()) by_key[key] = Json{{"raised", c.raised}, {"red", c.red}};
  Json board = Json::array();  // what is on the board at the end
  for (const Alarm& a : alarms_.alarms()) {
    board.push_back(Json{{"key", a.key},
                         {"level", std::string(ToString(a.level))},
                         {"t_raised_s", Fixed(a.t_raised, 3)},
                         {"onset_value", Fixed(a.onset_value)},
                         {"value", Fixed(a.value)},
                         {"limit", Fixed(a.limit)},
                         {"raised", a.raised},
                         {"active", a.active},
                         {"acknowledged", a.acknowledged},
                         {"text", a.text}});
  }
  j["alarms"] = Json{{"raised", alarms_.raised_total()},
                     {"unacknowledged", alarms_.unacknowledged()},
                     {"active", alarms_.active()},
                     {"by_key", by_key},
                     {"board", board}};
  // The members the caller adds (the procedure engine's, the console's).
  TILTOPS_DEMAND_MSG(extra.is_object() || extra.is_null(), "the summary's extra members must be a JSON object");
  if (extra.is_object()) {
    for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = it.value();
  }

  j["service"] = service_.Summary();  // issue 14 (service/service.hpp)
  j["orbit"] = orbit_log_.ToJson(scenario_.orbit.model == sim::OrbitModel::kSecular ? "secular" : "two_body");  // issue 13
  if (sim_.faults().any()) j["instructor"] = InstructorSummary();  // issue 11 (session_faults.cpp)
  const sim::IntegratorStats st = sim_.stats();
  j["performance"] = Json{{"wall_s", Fixed(wall_s, 4)},
                          {"speed_factor", Fixed(wall_s > 0.0 ? t_ / wall_s : 0.0, 0)},
                          {"sim_s", Fixed(timing_.sim_s, 4)},
                          {"ekf_s", Fixed(timing_.ekf_s, 4)},
                          {"control_s", Fixed(timing_.control_s, 4)},
                          {"record_s", Fixed(timing_.record_s, 4)},
                          {"procedure_s", Fixed(timing_.procedure_s, 4)},
                          {"cvode_steps", st.steps},
                          {"cvode_rhs_evals", st.rhs_evals},
                          {"cvode_reinits", st.reinits},
                          {"cvode_error_test_failures", st.error_test_failures},
                          {"cvode_nonlinear_failures", st.nonlinear_failures},
                          {"peak_rss_MB", Fixed(PeakRssMegabytes(), 1)},
                          // Which CVODE the times were measured with (scripts/sundials.sh).
                          {"cvode_build", TILTOPS_CVODE_BUILD}};
  return j;
}

std::string Session::SummaryJson(double wall_s, const Json& extra) const {
  // Without a run's facts (the console): the checks decide.
  RunFacts facts;
  facts.requested_s = t_;
  facts.simulated_s = t_;
  facts.checks_failed = failed_checks();
  const RunVerdict verdict = DecideVerdict(facts, *this);  // with the operational record
  return SummaryJson(wall_s, extra, verdict, facts);
}

std::string Session::SummaryJson(double wall_s, const Json& extra, const RunVerdict& verdict,
                                 const RunFacts& facts) const {
  Json j = SummaryObject(wall_s, extra);
  AddVerdict(j, verdict, facts);
  return SummaryText(j);
}

// Writes the journal's last transaction and the run folder's summary and closing files. The
// journal's last batches (and its checkpoint) are written on its thread (where it has one) while the summary and
// the recorder's last rows are made here; Finish returns when both are done.
void Session::FinishWith(const std::function<std::string()>& summary) {
  if (journal_) journal_->FinalFlush(*this);
  try {
    if (recorder_) recorder_->Finish(*this, summary());
  } catch (...) {
    if (journal_) journal_->Wait();
    throw;
  }
  if (journal_) journal_->Wait();
}

void Session::Finish(double wall_s, const Json& extra) {
  FinishWith([&] { return SummaryJson(wall_s, extra); });
}

void Session::Finish(double wall_s, const Json& extra, const RunVerdict& verdict, const RunFacts& facts) {
  FinishWith([&] { return SummaryJson(wall_s, extra, verdict, facts); });
}

}  // namespace tiltops::control
