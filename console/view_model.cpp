#include "console/view_model.hpp"

#include "console/view_cache.hpp"

#include <algorithm>
#include <ctime>
#include <array>
#include <string_view>
#include <stdexcept>

#include <fmt/format.h>

#include "control/command.hpp"
#include "persistence/journal.hpp"
#include "sim/units.hpp"

namespace tiltops::console {
namespace {

using control::Channel;
using control::Command;
using control::CommandKind;
using control::CommandSource;
using control::CommandState;

// The value a command carries, in display units, for the schedule's planned/final columns.
std::string CommandValue(const Command& c, double v) {
  if (std::isnan(v)) return {};
  switch (c.kind) {
    case CommandKind::kPivotPair: return FormatSigned(deg(v), 4) + " deg/s";
    case CommandKind::kPivotStep:
    case CommandKind::kPitchBias: return FormatSigned(deg(v), 4) + " deg";
    case CommandKind::kPitchReference: return FormatSigned(deg(v), 5) + " deg";
    case CommandKind::kTorquer: return fmt::format("{:+d}", static_cast<int>(v));
  }
  return {};
}

std::string FinalValue(const Command& c) {
  if (!std::isnan(c.final_value)) return CommandValue(c, c.final_value);
  if (c.kind == CommandKind::kPivotPair && c.closed_loop) return "auto (Eq. 37)";
  return {};
}

Style EventStyle(control::EventKind k) {
  switch (k) {
    case control::EventKind::kAlarm: return Style::kAlarm;
    case control::EventKind::kError: return Style::kError;
    case control::EventKind::kOperator: return Style::kOperator;
    case control::EventKind::kProcedure: return Style::kBold;
    case control::EventKind::kCheck: return Style::kGood;
    case control::EventKind::kInfo: return Style::kDim;
    case control::EventKind::kCommand: return Style::kNormal;
  }
  return Style::kNormal;
}

void BuildHeader(const control::Session& s, const scripting::ProcedureView* proc, const UiState& ui, HeaderModel& h) {
  const sim::Scenario& sc = s.scenario();
  h.scenario = sc.name;
  h.t_s = s.time();
  h.utc = FormatUtc(sc.orbit.epoch_unix_s + s.time());
  h.elapsed = "T+" + FormatClock(s.time());
  if (const control::FrameRecord* f = s.latest()) {
    // t_node of the last frame, carried forward to now (Eq. 8 advances with time).
    h.since_node_s = (*f)[control::kChTNode] + (s.time() - (*f)[control::kChT]);
    h.orbit_phase_deg = std::fmod(deg(kEarthRate_rad_s * h.since_node_s), 360.0);
  }
  if (s.reference().secular() != nullptr || s.orbit_updates() > 0) {  // issue 13
    h.inclination_deg = deg(s.reference().ElementsAt(s.time()).i_rad);
  }
  h.mode = ui.mode;
  h.warp = ui.warp;
  h.effective_warp = ui.effective_warp;
  h.lagging = ui.lagging;
  h.run_to_s = ui.run_to_s;
  h.paused_by = ui.paused_by;
  if (proc != nullptr && proc->state != scripting::ProcedureState::kNone) {
    h.procedure = proc->name;
    // issue 29: "finished, 1 check(s) failed" when it finished with failed checks
    h.procedure_state = proc->state == scripting::ProcedureState::kFinished && !proc->outcome.empty()
                            ? proc->outcome
                            : ProcedureStateName(proc->state);
    h.procedure_step = proc->current_step;
  }
  for (const control::Alarm& a : s.alarms()) {
    if (!a.acknowledged) ++h.alarms_unacknowledged;
    if (a.active) ++h.alarms_active;
  }
  for (control::Axis a : {control::Axis::kPivot, control::Axis::kTorquer, control::Axis::kPitch}) {
    if (s.held(a)) h.held.emplace_back(control::ToString(a));
  }
}

double TorquerDutyOver(const control::TelemetryHistory& hist, size_t first) {
  long on = 0;
  for (size_t i = first; i < hist.size(); ++i) on += hist[i][control::kChTorquer] != 0.0 ? 1 : 0;
  return static_cast<double>(on) / static_cast<double>(std::max<size_t>(1, hist.size() - first));
}

void BuildAttitude(const control::Session& s, const UiState& ui, ViewCache* cache, AttitudeModel& m) {
  const sim::Scenario& sc = s.scenario();
  m.show_truth = ui.instructor && ui.show_truth;
  m.h_min = sc.spacecraft.h_min_Nms;
  m.h_max = sc.spacecraft.h_max_Nms;
  m.h_nominal = sc.spacecraft.h_nominal_Nms;
  m.pivot_max_deg = deg(sc.spacecraft.pivot_max_rad);
  m.torquer_auto = s.torquer_auto();
  m.torquer_law = sc.control.torquer.law == sim::TorquerLaw::kMomentum ? "momentum law" : "Eq. 32 yaw law";
  m.pivot_held = s.held(control::Axis::kPivot);
  m.torquer_held = s.held(control::Axis::kTorquer);
  m.pitch_held = s.held(control::Axis::kPitch);
  for (const control::Alarm& a : s.alarms()) {
    if (!a.active && a.acknowledged) continue;
    if (a.key == "pivot_limit") m.pivot_alarm = true;
    if (a.key == "wheel_range") m.wheel_alarm = true;
    if (a.key == "ekf_divergence") m.ekf_alarm = true;
  }
  m.rows[0].axis = "roll";
  m.rows[1].axis = "pitch";
  m.rows[2].axis = "yaw";
  m.limits_from_s = s.limits().settle_s();
  m.limits_watched = s.time() >= m.limits_from_s;
  const control::FrameRecord* f = s.latest();
  if (f == nullptr) return;
  m.have_frame = true;
  const control::FrameRecord& r = *f;
  m.frame_age_s = s.time() - r[control::kChT];
  m.stale = m.frame_age_s > kStaleFramePeriods * sc.sensors.telemetry_period_s;
  // Where a value is against its limit, as the alarm board classifies it (watched or not:
  // a value beyond its limit is coloured; the title says when the alarms begin).
  const auto level = [&](control::LimitId id, double v) {
    return s.limits().Classify(id, v, control::AlarmLevel::kNone);
  };
  struct Channels {
    int meas, est, ref, err, sigma, truth, truth_err;
  };
  constexpr std::array<Channels, 3> kAxes = {{
      {control::kChRollMeas, control::kChRollEst, control::kChRollRef, control::kChRollEstErr, control::kChRollSigma,
       control::kChRoll, control::kChRollErr},
      {control::kChPitchMeas, control::kChPitchEst, control::kChPitchRef, control::kChPitchEstErr,
       control::kChPitchSigma, control::kChPitch, control::kChPitchErr},
      {-1, control::kChYawEst, control::kChYawRef, control::kChYawEstErr, control::kChYawSigma, control::kChYaw,
       control::kChYawErr},
  }};
  auto at = [&](int ch) { return ch < 0 ? kNoValue : r[static_cast<size_t>(ch)]; };
  for (size_t i = 0; i < 3; ++i) {
    AttitudeRow& row = m.rows[i];
    row.meas = at(kAxes[i].meas);
    row.est = at(kAxes[i].est);
    row.ref = at(kAxes[i].ref);
    row.err = at(kAxes[i].err);
    row.sigma = at(kAxes[i].sigma);
    if (m.show_truth) {
      row.truth = at(kAxes[i].truth);
      row.truth_err = at(kAxes[i].truth_err);
    }
    constexpr std::array<control::LimitId, 3> kErrLimits = {control::kLimRollErr, control::kLimPitchErr,
                                                             control::kLimYawErr};
    row.err_level = level(kErrLimits[i], std::abs(row.err));
  }
  m.h_meas = r[control::kChHMeas];
  m.h_est = r[control::kChHEst];
  m.h_sigma = r[control::kChHSigma];
  if (m.show_truth) m.h_truth = r[control::kChH];
  m.pivot_deg = r[control::kChPivot];
  m.pivot_rate_deg_s = r[control::kChPivotRate];
  m.pivot_projected_deg = deg(s.ProjectedPivot());
  m.torquer_polarity = static_cast<int>(r[control::kChTorquer]);

  const control::TelemetryHistory& hist = s.history();
  m.duty_window_s = kChartWindows_s[static_cast<size_t>(std::clamp(ui.chart_window, 0, static_cast<int>(kChartWindows_s.size()) - 1))];
  m.torquer_duty = cache != nullptr ? cache->TorquerDuty(hist, m.duty_window_s)
                                    : TorquerDutyOver(hist, hist.LowerBound(r[control::kChT] - m.duty_window_s));
  m.pivot_level = level(control::kLimPivot, std::abs(m.pivot_deg));
  m.wheel_level = level(control::kLimWheel, std::min(m.h_max - m.h_meas, m.h_meas - m.h_min));
  if (!sc.estimator.enabled) return;
  m.nis_mean = hist.Stats(control::kChNis, 60.0).mean;
  if (std::isfinite(m.nis_mean)) {
    m.nis_level = level(control::kLimNis, m.nis_mean);  // DIVERGING? follows the NIS now, not the board
  } else if (m.stale) {
    m.ekf_note = "no NIS: no telemetry for " + FormatAge(m.frame_age_s);
  } else if (s.ekf().EarthSensorMasked(s.time())) {
    m.ekf_note = "no NIS: Earth sensor masked, wheel speed only";
  } else if (!std::isfinite(r[control::kChRollMeas]) || !std::isfinite(r[control::kChPitchMeas])) {
    const double es_age = s.alarm_board().value_of(control::kLimEarthSensorAge);
    m.ekf_note = "no NIS: Earth-sensor dropout" + (std::isfinite(es_age) ? " for " + FormatAge(es_age) : std::string()) +
                 ", wheel speed only";
  } else {
    m.ekf_note = "no NIS in the last 60 s";
  }
}

ViewCache::ChartKey ChartKeyOf(const UiState& ui, const BuildOptions& o) {
  ViewCache::ChartKey key;
  key.window = std::clamp(ui.chart_window, 0, static_cast<int>(kChartWindows_s.size()) - 1);
  key.columns = std::max(1, o.chart_columns);
  key.truth = ui.instructor && ui.show_truth;
  return key;
}

void BuildCharts(const control::Session& s, const UiState& ui, const BuildOptions& o, std::vector<ChartModel>& out) {
  if (o.cache != nullptr) {
    out = o.cache->Charts(s, ChartKeyOf(ui, o));
    return;
  }
  ViewCache::ChartState st;
  st.key = ChartKeyOf(ui, o);
  AdvanceCharts(s, st);
  out = std::move(st.charts);
}

void BuildSchedule(const control::Session& s, std::vector<ScheduleRow>& out) {
  const sim::Scenario& sc = s.scenario();
  const double now = s.time();
  std::vector<std::string> held;
  for (control::Axis a : {control::Axis::kPivot, control::Axis::kTorquer, control::Axis::kPitch}) {
    if (s.held(a)) held.emplace_back(control::ToString(a));
  }
  if (!held.empty()) {
    ScheduleRow r;
    r.kind = ScheduleRow::Kind::kHold;
    std::string axes;
    for (const std::string& a : held) axes += (axes.empty() ? "" : ", ") + a;
    r.text = "HELD " + axes + ": automatic " + axes + " commands are suspended (release " +
             (held.size() == 1 ? held[0] : std::string("all")) + " to resume)";
    out.push_back(std::move(r));
  }
  // Routine commands summarized on one row: the pitch reference every 20 s, the torquer
  // mode, and who schedules the pivot pairs.
  {
    ScheduleRow r;
    r.kind = ScheduleRow::Kind::kSummary;
    std::string text;
    if (sc.control.pitch.enabled) {
      text = fmt::format("pitch ref every {:.0f} s (ground loop){}", sc.control.pitch.update_s,
                         s.held(control::Axis::kPitch) ? " HELD" : "");
    }
    if (sc.control.torquer.enabled) {
      text += std::string(text.empty() ? "" : "; ") + "torquer " + (s.torquer_auto() ? "auto" : "manual") +
              fmt::format(" {:+d}", s.commanded_polarity());
    }
    if (sc.control.pivot.enabled) {
      text += std::string(text.empty() ? "" : "; ") +
              (!s.pivot_autoschedule() ? std::string("pivot pairs from the plan")
               : sc.control.pivot.mode == sim::PivotMode::kContinuous
                   ? fmt::format("pivot feed-forward every {:.0f} s (ground loop)", sc.control.pivot.update_s)
                   : fmt::format("pivot pairs every {:.0f} min (ground loop)", sc.control.pivot.interval_s / 60.0));
    }
    r.text = text;
    out.push_back(std::move(r));
  }
  for (const Command* c : s.queue().Upcoming()) {
    if (c->kind == CommandKind::kPitchReference) continue;
    ScheduleRow r;
    r.id = c->id;
    r.t_tag = c->t_tag;
    r.countdown = c->state == CommandState::kPlanned ? FormatCountdown(c->t_tag - now) : "now";
    r.at = FormatClock(c->t_tag);
    r.command = std::string(control::ToString(c->kind));
    r.planned = CommandValue(*c, c->planned);
    r.final_value = FinalValue(*c);
    r.source = std::string(control::ToString(c->source));
    r.origin = c->origin;
    r.suspended = c->state == CommandState::kPlanned && c->source != CommandSource::kOperator &&
                  s.held(control::AxisOf(c->kind));
    r.state = r.suspended ? "suspended" : std::string(control::ToString(c->state));
    r.why = c->why;
    if (s.reference().secular() != nullptr || s.orbit_updates() > 0) r.orbit = "K" + std::to_string(c->orbit_knowledge);
    out.push_back(std::move(r));
  }
}

HistoryRow HistoryRowOf(const Command& c) {
  HistoryRow r;
  r.t_s = std::isnan(c.t_closed) ? c.t_created : c.t_closed;
  r.time = FormatClock(r.t_s);
  r.id = c.id;
  r.command = std::string(control::ToString(c.kind));
  r.planned = CommandValue(c, c.planned);
  r.final_value = std::isnan(c.final_value) ? std::string() : CommandValue(c, c.final_value);
  r.source = std::string(control::ToString(c.source));
  r.origin = c.origin;
  r.state = std::string(control::ToString(c.state));
  r.verification = std::string(control::ToString(c.verification));
  r.reason = c.reason.empty() ? c.why : c.reason;
  if (c.verification == control::VerificationState::kFailed) r.reason = c.verification_reason;
  return r;
}

void BuildHistory(const control::Session& s, size_t limit, std::vector<HistoryRow>& out) {
  const auto& all = s.queue().retained();
  for (auto it = all.rbegin(); it != all.rend() && out.size() < limit; ++it) {
    const Command& c = *it;
    if (c.is_open()) continue;
    if (c.is_routine()) continue;
    out.push_back(HistoryRowOf(c));
  }
  // Older than the session keeps in memory (two days): from the journal, when it has one.
  if (out.size() < limit && s.queue().first_retained_id() > 1 && s.journal() != nullptr) {
    try {
      for (const auto& r : s.journal()->RetiredCommands(s.queue().first_retained_id(), limit - out.size())) {
        out.push_back(HistoryRowOf(r.command));
      }
    } catch (const std::runtime_error&) {
      // An unreadable journal: the history shows what memory holds (the journal's own
      // error is reported by its flush).
    }
  }
  // Commands close in time order except when ids and closing times interleave (a
  // planned pair closes after an operator step made later): newest closing first.
  std::stable_sort(out.begin(), out.end(), [](const HistoryRow& a, const HistoryRow& b) { return a.t_s > b.t_s; });
}


void BuildLog(const control::Session& s, size_t limit, ViewCache* cache, std::vector<LogRow>& log,
              std::vector<AlarmRow>& alarms) {
  const std::deque<control::Event>& ev = s.events().retained();
  // Older than memory keeps (EventLog::kRetained): from the journal, when it has one.
  if (limit > ev.size() && s.events().first_seq() > 1 && s.journal() != nullptr) {
    try {
      for (const control::Event& e : s.journal()->EventsBefore(s.events().first_seq(), limit - ev.size())) {
        log.push_back(LogRowOf(e));
      }
    } catch (const std::runtime_error&) {
      // An unreadable journal: the log shows what memory holds (the journal's own error is
      // reported by its flush).
    }
  }
  const size_t first = ev.size() > limit ? ev.size() - limit : 0;
  for (size_t i = first; i < ev.size(); ++i) log.push_back(cache != nullptr ? cache->LogRowFor(ev[i]) : LogRowOf(ev[i]));
  for (const control::Alarm& a : s.alarms()) {
    if (a.acknowledged && !a.active) continue;
    alarms.push_back({a.t_raised, FormatClock(a.t_raised), a.key, ScreenTimes(a.text), a.active, a.acknowledged, a.id,
                      a.level});
  }
}

}  // namespace

LogRow LogRowOf(const control::Event& e) {
  LogRow r;
  r.seq = e.seq;
  r.t_s = e.t_s;
  r.time = FormatClock(e.t_s);
  r.kind = std::string(control::ToString(e.kind));
  r.source = e.source;
  r.text = ScreenTimes(e.text);
  r.style = EventStyle(e.kind);
  if (e.kind == control::EventKind::kAlarm) r.style = LevelStyle(control::AlarmLevelOfText(e.text));  // yellow is yellow
  return r;
}

std::vector<HistoryRow> BuildHistoryRows(const control::Session& session, size_t limit) {
  std::vector<HistoryRow> rows;
  BuildHistory(session, limit, rows);
  return rows;
}

size_t LogReach(const control::Session& session) {
  return session.journal() != nullptr ? session.events().size() : session.events().retained().size();
}

std::vector<LogRow> BuildLogRows(const control::Session& session, size_t limit) {
  std::vector<LogRow> rows;
  std::vector<AlarmRow> alarms;
  BuildLog(session, limit, nullptr, rows, alarms);
  return rows;
}

namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsWordChar(char c) { return IsDigit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }

// The length of `-?[0-9]+(\.[0-9]+)? s\b` at message[at], 0 when it is not there.
size_t SessionSecondsAt(std::string_view m, size_t at) {
  size_t i = at;
  if (i < m.size() && m[i] == '-') ++i;
  const size_t digits = i;
  while (i < m.size() && IsDigit(m[i])) ++i;
  if (i == digits) return 0;
  if (i + 1 < m.size() && m[i] == '.' && IsDigit(m[i + 1])) {
    ++i;
    while (i < m.size() && IsDigit(m[i])) ++i;
  }
  if (i + 1 >= m.size() || m[i] != ' ' || m[i + 1] != 's') return 0;
  i += 2;
  if (i < m.size() && IsWordChar(m[i])) return 0;
  return i - at;
}

}  // namespace

// A scanner, not std::regex: every station's log goes through it every frame (issue 29's
// eight stations), and libstdc++'s regex cost more than the rest of the frame. The same
// language as `(t=|time tag |now |until |from |at )(-?[0-9]+(\.[0-9]+)?) s\b`, leftmost
// first (tests/console/console_controller_test.cpp holds it to that regex).
std::string ScreenTimes(const std::string& message) {
  static constexpr std::array<std::string_view, 6> kPrefixes{"t=", "time tag ", "now ", "until ", "from ", "at "};
  const std::string_view m(message);
  std::string out;
  size_t copied = 0;
  for (size_t at = 0; at < m.size();) {
    size_t prefix = 0, number = 0;
    for (const std::string_view p : kPrefixes) {
      if (m.substr(at, p.size()) != p) continue;
      number = SessionSecondsAt(m, at + p.size());
      if (number > 0) {
        prefix = p.size();
        break;
      }
    }
    if (number == 0) {
      ++at;
      continue;
    }
    out.append(m.substr(copied, at - copied));
    if (m.substr(at, prefix) != "t=") out.append(m.substr(at, prefix));  // "t=" goes; "at ", "until " ... stay
    out += FormatClock(std::stod(std::string(m.substr(at + prefix, number - 2))));
    at += prefix + number;
    copied = at;
  }
  out.append(m.substr(copied));
  return out;
}

Style LevelStyle(control::AlarmLevel level, Style normal) {
  switch (level) {
    case control::AlarmLevel::kRed: return Style::kAlarm;
    case control::AlarmLevel::kYellow: return Style::kCaution;
    case control::AlarmLevel::kNone: break;
  }
  return normal;
}

std::string FormatAge(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  if (seconds < 120.0) return fmt::format("{:.0f} s", seconds);
  if (seconds < 3600.0) return fmt::format("{:.0f} min", seconds / 60.0);
  if (seconds < 86400.0) {
    const long m = std::lround(seconds / 60.0);
    return fmt::format("{} h {:02d} min", m / 60, m % 60);
  }
  return FormatClock(seconds);
}

const char* PanelName(Panel p) {
  switch (p) {
    case Panel::kSchedule: return "Schedule";
    case Panel::kHistory: return "History";
    case Panel::kLog: return "Log";
    case Panel::kProcedure: return "Procedure";
    case Panel::kService: return "Service";
  }
  return "?";
}

std::string WindowName(double seconds) {
  if (seconds >= 86400.0) return fmt::format("{:.0f} d", seconds / 86400.0);
  return fmt::format("{:.0f} h", seconds / 3600.0);
}

std::string FormatCountdown(double seconds) {
  if (!std::isfinite(seconds)) return "--:--:--";
  if (std::abs(seconds) < 0.5) return "now";
  if (seconds < 0) return "-" + FormatClock(std::ceil(-seconds));
  return FormatClock(std::ceil(seconds));
}

std::string FormatUtc(double unix_s) {
  const auto t = static_cast<std::time_t>(std::floor(unix_s));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%SZ", &tm);
  return buf;
}

std::string FormatSigned(double v, int decimals) {
  if (!std::isfinite(v)) return {};
  if (v == 0.0) v = 0.0;  // no "-0.000"
  std::string s = fmt::format("{:+.{}f}", v, decimals);
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s[0] = '+';
  return s;
}

std::string FormatWarp(double warp) {
  if (warp >= 10.0) return fmt::format("{:.0f}x", warp);
  return fmt::format("{:.3g}x", warp);
}

std::string ProcedureStateName(scripting::ProcedureState s) {
  switch (s) {
    case scripting::ProcedureState::kNone: return "none";
    case scripting::ProcedureState::kRunning: return "running";
    case scripting::ProcedureState::kWaiting: return "waiting";
    case scripting::ProcedureState::kPaused: return "paused";
    case scripting::ProcedureState::kPrompting: return "asking";
    case scripting::ProcedureState::kFinished: return "finished";
    case scripting::ProcedureState::kFailed: return "failed";
    case scripting::ProcedureState::kAborted: return "aborted";
  }
  return "?";
}

ViewModel BuildViewModel(const control::Session& session, const scripting::ProcedureView* procedure,
                         const UiState& ui, const BuildOptions& options) {
  ViewModel vm;
  BuildHeader(session, procedure, ui, vm.header);
  BuildAttitude(session, ui, options.cache, vm.attitude);
  BuildCharts(session, ui, options, vm.charts);
  BuildSchedule(session, vm.schedule);
  BuildHistory(session, options.history_rows, vm.history);
  BuildLog(session, options.log_rows, options.cache, vm.log, vm.alarms);
  vm.service = BuildServicePanel(session, ui.instructor && ui.show_truth);  // issue 14
  vm.limits = control::LimitTable(session);  // issue 28
  if (ui.instructor && ui.show_instructor) vm.instructor = BuildInstructorModel(session);  // issue 11
  if (procedure != nullptr && procedure->state != scripting::ProcedureState::kNone) {
    vm.procedure.loaded = true;
    vm.procedure.view = *procedure;
    vm.procedure.state = procedure->state == scripting::ProcedureState::kFinished && !procedure->outcome.empty()
                             ? procedure->outcome  // issue 29: "finished, 1 check(s) failed"
                             : ProcedureStateName(procedure->state);
  }
  for (const control::CheckRecord& c : session.checks()) {
    vm.procedure.checks.push_back(c);
    (c.passed ? vm.procedure.passed : vm.procedure.failed) += 1;
  }
  return vm;
}

}  // namespace tiltops::console
