// What every panel of the console shows, as plain data: built once per frame from the
// session (and the procedure engine's view) and the operator's UI choices, then drawn by
// the *_view renderers. Nothing here knows of curses; tests build it from a Session.
//
// The operator never sees truth: the truth columns are filled only when the console runs
// in instructor mode and the instructor has toggled them on.
#pragma once

#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "console/canvas.hpp"
#include "console/instructor_view.hpp"
#include "console/service_model.hpp"
#include "control/limits_table.hpp"
#include "control/session.hpp"
#include "scripting/procedure_engine.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::console {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

enum class Panel { kSchedule = 0, kHistory, kLog, kProcedure, kService };  // kService: issue 14
inline constexpr int kPanelCount = 5;
const char* PanelName(Panel p);

enum class RunMode { kPaused, kRunning, kToNextCommand };

// The strip charts' selectable windows (1 h to 2 days).
inline constexpr std::array<double, 6> kChartWindows_s = {3600.0, 3 * 3600.0, 6 * 3600.0, 12 * 3600.0, 86400.0,
                                                           2 * 86400.0};
std::string WindowName(double seconds);  // "1 h", "2 d"

// The time warp ladder of + and - (simulated seconds per wall second); above the top
// rung, "run to the next command".
inline constexpr std::array<double, 14> kWarpSteps = {1,   2,    5,    10,   30,    60,    120,
                                                      300, 600, 1200, 3000, 6000, 10000, 30000};

// What the operator chose (the console owns it; the views only read it).
struct UiState {
  RunMode mode = RunMode::kRunning;
  double warp = 60.0;             // requested
  double effective_warp = 60.0;   // achieved (lower when the machine cannot keep up)
  bool lagging = false;
  double run_to_s = kNoValue;     // kToNextCommand: where it stops
  std::string paused_by;          // issue 29: who paused the clock ("alice (instructor)"), "" unknown
  Panel focus = Panel::kSchedule;
  Panel lower_tab = Panel::kLog;  // the narrow layout's second lower panel
  std::array<int, kPanelCount> scroll{};  // rows scrolled (log: back from the newest)
  bool instructor = false;        // started with --instructor
  bool show_truth = false;        // the instructor toggled the truth columns on
  bool show_instructor = true;    // instructor mode: the Instructor panel in the charts' place (i)
  int chart_window = 1;           // index into kChartWindows_s (3 h)
  bool utf8 = true;
  long highlight_log_seq = -1;    // the `/` search's match in the log (event seq), -1 none
  int highlight_history_id = 0;   // ... in the history (command id), 0 none
};

struct HeaderModel {
  std::string scenario;
  double t_s = 0.0;
  std::string utc;                // "2026-03-20 01:23:45Z"
  std::string elapsed;            // "T+0d01:23:45"
  double since_node_s = kNoValue; // time since the last ascending node (Eq. 8)
  double orbit_phase_deg = kNoValue;
  double inclination_deg = kNoValue;  // issue 13: shown when the orbit drifts (secular) or was updated
  RunMode mode = RunMode::kRunning;
  double warp = 0.0, effective_warp = 0.0;
  bool lagging = false;
  double run_to_s = kNoValue;
  std::string paused_by;          // issue 29
  std::string procedure;          // name, empty when none
  std::string procedure_state;    // "running", "waiting", "paused", ...
  std::string procedure_step;
  int alarms_unacknowledged = 0;
  int alarms_active = 0;
  std::vector<std::string> held;  // axes held by an operator
};

struct AttitudeRow {
  std::string axis;               // "roll", "pitch", "yaw"
  double meas = kNoValue;         // telemetry (no yaw sensor: NaN)
  double est = kNoValue;          // EKF
  double ref = kNoValue;          // paper reference
  double err = kNoValue;          // est − ref: what the operator can see of the pointing
  double sigma = kNoValue;        // EKF 1σ
  double truth = kNoValue;        // instructor only
  double truth_err = kNoValue;    // truth − ref, instructor only
  control::AlarmLevel err_level = control::AlarmLevel::kNone;  // est − ref against its limit (roll_err, ...)
};

struct AttitudeModel {
  bool have_frame = false;
  bool show_truth = false;
  std::array<AttitudeRow, 3> rows;  // roll, pitch, yaw
  double h_meas = kNoValue, h_est = kNoValue, h_sigma = kNoValue, h_truth = kNoValue;
  double h_min = 0.0, h_max = 0.0, h_nominal = 0.0;
  double pivot_deg = kNoValue, pivot_max_deg = 0.0, pivot_projected_deg = kNoValue, pivot_rate_deg_s = 0.0;
  int torquer_polarity = 0;
  bool torquer_auto = true;
  std::string torquer_law;        // "momentum" / "Eq. 32"
  double torquer_duty = kNoValue; // fraction of the window with the dipole on
  double duty_window_s = 0.0;
  double nis_mean = kNoValue;
  bool pivot_held = false, torquer_held = false, pitch_held = false;
  bool pivot_alarm = false, wheel_alarm = false, ekf_alarm = false;  // their alarm is on the board, unacknowledged or active
  // Issue 28: where each value is against its limit now (yellow/red as the alarm board draws them).
  control::AlarmLevel pivot_level = control::AlarmLevel::kNone, wheel_level = control::AlarmLevel::kNone,
                      nis_level = control::AlarmLevel::kNone;
  // Staleness: the values are the latest frame's; older than a frame (a telemetry gap) they
  // are marked, with their age.
  double frame_age_s = 0.0;       // now − the latest frame's time
  bool stale = false;             // frame_age_s beyond 1.5 telemetry periods
  std::string ekf_note;           // why the NIS is blank: "Earth-sensor dropout 2 min: wheel speed only"
  bool limits_watched = true;     // the pointing limits are watched (from settle_s on)
  double limits_from_s = 0.0;     // settle_s
};

// Stale values: dim and "?" (issue 28); a frame more than this many periods old is stale.
inline constexpr double kStaleFramePeriods = 1.5;
// "12 s", "5 min", "2 h 03 min", "1d02:03:04" (an age for a stale mark or a note).
std::string FormatAge(double seconds);

struct SeriesModel {
  std::string name;
  Style style = Style::kNormal;
  std::vector<double> lo, hi;     // per chart column (NaN: no data there)
  double last = kNoValue;
  control::Channel channel = control::kChT;  // the telemetry channel it shows
};

struct ChartModel {
  std::string title;              // "roll", "yaw", "pivot"
  std::string unit;
  double t_start = 0.0, t_end = 0.0;
  std::vector<SeriesModel> series;
  double limit = kNoValue;        // ± a hard limit to mark (pivot), NaN none
};

struct ScheduleRow {
  enum class Kind { kCommand, kSummary, kHold };
  Kind kind = Kind::kCommand;
  int id = 0;
  double t_tag = 0.0;
  std::string countdown;          // "00:12:34", "now"
  std::string at;                 // the time tag, "0d01:30:00"
  std::string command;            // "pivot_pair"
  std::string planned, final_value;
  std::string source;             // plan, procedure, operator, ground_loop
  std::string origin;
  std::string state;              // planned, armed, sent, suspended
  bool suspended = false;         // its axis is held: it will be cancelled when due
  std::string why;
  std::string orbit;              // issue 13: "K1", the orbit knowledge it was planned with (empty: only K0 exists)
  std::string text;               // kSummary / kHold rows
};

struct HistoryRow {
  double t_s = 0.0;               // closed at
  std::string time;
  int id = 0;
  std::string command, planned, final_value, source, origin, state, reason;
  std::string verification;       // "-", "pending", "verified", "failed" (issue 11)
};

struct LogRow {
  long seq = 0;                   // the event's place in the session's log
  double t_s = 0.0;
  std::string time;
  std::string kind, source, text;
  Style style = Style::kNormal;
};

struct AlarmRow {
  double t_s = 0.0;
  std::string time, key, text;
  bool active = true, acknowledged = false;
  int id = 0;                     // Alarm::id (`ack ID`, Enter on it)
  control::AlarmLevel level = control::AlarmLevel::kRed;
};

// The style of a value or an alarm at `level`: red on the board's red, yellow on yellow
// (issue 28: a yellow alarm is not drawn red); kNone: `normal`.
Style LevelStyle(control::AlarmLevel level, Style normal = Style::kNormal);

struct ProcedureModel {
  bool loaded = false;
  scripting::ProcedureView view;
  std::vector<scripting::ProcedureView> all;  // issue 29: every procedure started (plan first, then live ones)
  std::string state;              // ProcedureState as text
  std::vector<control::CheckRecord> checks;
  int passed = 0, failed = 0;
};

struct ViewModel {
  HeaderModel header;
  AttitudeModel attitude;
  std::vector<ChartModel> charts;       // roll, yaw, pivot
  std::vector<ScheduleRow> schedule;
  std::vector<HistoryRow> history;      // newest first
  std::vector<LogRow> log;              // oldest first (the tail of the event log)
  std::vector<AlarmRow> alarms;         // unacknowledged or still active
  ProcedureModel procedure;
  ServicePanelModel service;            // issue 14 (console/service_model.hpp)
  InstructorModel instructor;           // instructor mode only (issue 11)
  std::vector<control::LimitRow> limits;  // issue 28: every limit (the Limits view)
};

class ViewCache;  // view_cache.hpp: what the terminals of one session share

struct BuildOptions {
  int chart_columns = 64;         // data columns of a chart (braille: 2 per cell)
  size_t history_rows = 300;
  size_t log_rows = 600;
  ViewCache* cache = nullptr;     // the session's, shared by its terminals (none: made here)
};

// The newest `limit` closed commands (newest first) and events (oldest first), as the
// history and log panels show them (the search looks through all of them).
std::vector<HistoryRow> BuildHistoryRows(const control::Session& session, size_t limit);
// The newest `limit` events, oldest first: from memory, and past what memory keeps from the
// session's journal when it has one.
std::vector<LogRow> BuildLogRows(const control::Session& session, size_t limit);
// One event's row of the log.
LogRow LogRowOf(const control::Event& e);
// How many events the log can show: all of them with a journal, else those memory keeps.
size_t LogReach(const control::Session& session);

// Reads of `ui` only what ViewCache::ModelKey holds (terminals share models by that key).
ViewModel BuildViewModel(const control::Session& session, const scripting::ProcedureView* procedure,
                         const UiState& ui, const BuildOptions& options = {});

// --- formatting shared by the views (tested) ---
// "[Nd]HH:MM:SS" as the operator language reads it: "01:23:45", "1d02:03:04" (the one
// clock format, util's).
using util::FormatClock;
// Time to go: "00:12:34", "1d 02:03", "now" (less than half a second), "-00:00:05" late.
std::string FormatCountdown(double seconds);
std::string FormatUtc(double unix_s);  // "2026-03-20 01:23:45Z"
std::string FormatSigned(double v, int decimals);  // "+0.123", "-1.000", "" for NaN
std::string FormatWarp(double warp);   // "60x", "10000x", "1.5x"
// A session message with its times as the screen shows them: "t=5400.0 s" and
// "time tag 5400.0 s" become "01:30:00", "now 90.0 s" "now 00:01:30".
std::string ScreenTimes(const std::string& message);
std::string ProcedureStateName(scripting::ProcedureState s);

}  // namespace tiltops::console
