// Issue 28: what the operator sees must be true, and say when it is stale or not watched.
// Facts of the view model and the panels drawn from it (no curses): stale values marked
// during a telemetry gap, alarm texts that follow their value, the EKF row's reason when
// blank, DIVERGING? from the NIS now, the pointing limits' start, yellow drawn yellow,
// values coloured by their limit, every limit listed, one alarm acknowledged at a time,
// times in the clock format, and the console's own verdict on Ctrl-C/SIGTERM/SIGHUP.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "console/attitude_view.hpp"
#include "console/canvas.hpp"
#include "console/chart_view.hpp"
#include "console/console_controller.hpp"
#include "console/help_view.hpp"
#include "console/keys.hpp"
#include "console/layout.hpp"
#include "console/limits_view.hpp"
#include "console/log_view.hpp"
#include "console/screen_view.hpp"
#include "console/service_view.hpp"
#include "console/view_model.hpp"
#include "control/instructor_language.hpp"
#include "control/limits_table.hpp"
#include "control/operator_language.hpp"
#include "persistence/recorder.hpp"
#include "control/run_verdict.hpp"
#include "control/session.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/fault_spec.hpp"

namespace tiltops::console {
namespace {

bool Contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

sim::Scenario Scenario(std::vector<sim::FaultSpec> faults = {}) {
  sim::Scenario s = scripting::LoadScenarioFile(std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua");
  s.faults = std::move(faults);
  return s;
}

sim::FaultSpec Fault(sim::FaultKind kind, double at_s, double duration_s) {
  sim::FaultSpec f;
  f.kind = kind;
  f.at_s = at_s;
  f.duration_s = duration_s;
  return f;
}

ViewModel Build(const control::Session& s, const UiState& ui = {}) { return BuildViewModel(s, nullptr, ui); }

Canvas DrawAttitudePanel(const AttitudeModel& m, int w = 60, int h = 9) {
  Canvas c(w, h);
  DrawAttitude(c, {0, 0, w, h}, m, GlyphsFor(true));
  return c;
}

// The style of the first cell of `what` on the canvas (kCount when it is not there).
Style StyleOf(const Canvas& c, const std::string& what) {
  const std::u32string w = DecodeUtf8(what);
  for (int y = 0; y < c.height(); ++y) {
    const std::u32string row = DecodeUtf8(c.RowText(y));
    if (const size_t x = row.find(w); x != std::u32string::npos) return c.at(static_cast<int>(x), y).style;
  }
  return Style::kCount;
}

// The style of `what` on the row that starts with `label` (kCount when it is not there).
Style StyleInRow(const Canvas& c, const std::string& label, const std::string& what) {
  const std::u32string l = DecodeUtf8(label), w = DecodeUtf8(what);
  for (int y = 0; y < c.height(); ++y) {
    const std::u32string row = DecodeUtf8(c.RowText(y));
    if (row.rfind(l, 0) != 0) continue;
    if (const size_t x = row.find(w, l.size()); x != std::u32string::npos) return c.at(static_cast<int>(x), y).style;
  }
  return Style::kCount;
}

const control::Alarm* AlarmOf(const control::Session& s, const std::string& key) {
  for (const control::Alarm& a : s.alarms()) {
    if (a.key == key) return &a;
  }
  return nullptr;
}

TEST(StaleOnScreen, DuringATelemetryGapTheValuesAreMarkedAndTheAlarmTextFollowsTheAge) {
  control::Session s(Scenario({Fault(sim::FaultKind::kTelemetryGap, 3600.0, 600.0)}));
  ASSERT_TRUE(s.AdvanceTo(3000.0).ok());
  ViewModel vm = Build(s);
  EXPECT_FALSE(vm.attitude.stale);
  EXPECT_LE(vm.attitude.frame_age_s, s.scenario().sensors.telemetry_period_s);
  EXPECT_FALSE(Contains(DrawAttitudePanel(vm.attitude).Text(), "?"));

  ASSERT_TRUE(s.AdvanceTo(3600.0 + 300.0).ok());
  vm = Build(s);
  EXPECT_TRUE(vm.attitude.stale);
  EXPECT_NEAR(vm.attitude.frame_age_s, 300.0, 2.5);
  Canvas c = DrawAttitudePanel(vm.attitude);
  std::string text = c.Text();
  EXPECT_TRUE(Contains(text, "telemetry 5 min old?")) << text;
  const std::string roll = FormatSigned(vm.attitude.rows[0].est, 4) + "?";
  EXPECT_TRUE(Contains(text, roll)) << text;
  EXPECT_EQ(StyleInRow(c, "roll", roll), Style::kDim);
  // The Service panel's values are the same frame's: marked the same way on the screen.
  Canvas screen(200, 60);
  {
    const Layout l = ComputeLayout(200, 60, false);
    DrawScreen(screen, l, vm, UiState{}, {});
  }
  EXPECT_TRUE(Contains(screen.Text(), "Service ─ telemetry 5 min old?")) << screen.Text();
  EXPECT_EQ(StyleOf(screen, fmt::format("{:.1f} km", vm.service.est.beam_error_km)), Style::kDim);
  const control::Alarm* age = AlarmOf(s, "tlm_age");
  ASSERT_NE(age, nullptr);
  const std::string at_300 = age->text;
  EXPECT_TRUE(Contains(at_300, fmt::format("telemetry {:.0f} s old", age->value))) << at_300;

  ASSERT_TRUE(s.AdvanceTo(3600.0 + 580.0).ok());
  age = AlarmOf(s, "tlm_age");
  ASSERT_NE(age, nullptr);
  EXPECT_NE(age->text, at_300);  // not "22 s old" through the whole gap
  EXPECT_TRUE(Contains(age->text, fmt::format("telemetry {:.0f} s old", age->value))) << age->text;
  EXPECT_GT(age->value, 570.0);
  vm = Build(s);
  ASSERT_FALSE(vm.alarms.empty());
  EXPECT_TRUE(Contains(DrawAttitudePanel(vm.attitude).Text(), "telemetry 10 min old?"));

  ASSERT_TRUE(s.AdvanceTo(3600.0 + 700.0).ok());  // frames again
  vm = Build(s);
  EXPECT_FALSE(vm.attitude.stale);
  EXPECT_FALSE(Contains(DrawAttitudePanel(vm.attitude).Text(), "?"));
}

TEST(StaleOnScreen, TheEkfRowSaysWhyItIsBlankInAnEarthSensorDropout) {
  control::Session s(Scenario({Fault(sim::FaultKind::kEarthSensorDropout, 3600.0, 1200.0)}));
  ASSERT_TRUE(s.AdvanceTo(3500.0).ok());
  ViewModel vm = Build(s);
  EXPECT_TRUE(std::isfinite(vm.attitude.nis_mean));
  EXPECT_TRUE(vm.attitude.ekf_note.empty());
  ASSERT_TRUE(s.AdvanceTo(3600.0 + 300.0).ok());
  vm = Build(s);
  ASSERT_TRUE(std::isnan(vm.attitude.nis_mean));
  EXPECT_TRUE(Contains(vm.attitude.ekf_note, "Earth-sensor dropout")) << vm.attitude.ekf_note;
  const std::string text = DrawAttitudePanel(vm.attitude, 80).Text();
  EXPECT_TRUE(Contains(text, "EKF   no NIS: Earth-sensor dropout for")) << text;
  EXPECT_TRUE(Contains(text, "wheel speed only")) << text;
}

TEST(StaleOnScreen, DivergingFollowsTheNisNowNotAnUnacknowledgedAlarm) {
  control::Session s(Scenario());
  ASSERT_TRUE(s.AdvanceTo(1800.0).ok());
  ViewModel vm = Build(s);
  ASSERT_TRUE(std::isfinite(vm.attitude.nis_mean));
  EXPECT_FALSE(Contains(DrawAttitudePanel(vm.attitude).Text(), "DIVERGING?"));
  // A limit below the NIS now: the alarm and DIVERGING? both.
  ASSERT_TRUE(control::ExecuteOperatorLine(s, "limit nis yellow 0.01", nullptr).ok);
  ASSERT_TRUE(control::ExecuteOperatorLine(s, "limit nis red 0.02", nullptr).ok);
  ASSERT_TRUE(s.AdvanceTo(1900.0).ok());
  vm = Build(s);
  ASSERT_NE(AlarmOf(s, "ekf_divergence"), nullptr);
  Canvas c = DrawAttitudePanel(vm.attitude);
  EXPECT_TRUE(Contains(c.Text(), "DIVERGING?")) << c.Text();
  EXPECT_EQ(StyleOf(c, "NIS "), Style::kAlarm);
  // The limit back: the NIS is fine now, the alarm still waits for its acknowledgement.
  ASSERT_TRUE(control::ExecuteOperatorLine(s, "limit nis red 30", nullptr).ok);
  ASSERT_TRUE(control::ExecuteOperatorLine(s, "limit nis yellow 12", nullptr).ok);
  ASSERT_TRUE(s.AdvanceTo(2000.0).ok());
  const control::Alarm* a = AlarmOf(s, "ekf_divergence");
  ASSERT_NE(a, nullptr);
  EXPECT_FALSE(a->acknowledged);
  vm = Build(s);
  EXPECT_TRUE(vm.attitude.ekf_alarm);
  c = DrawAttitudePanel(vm.attitude);
  EXPECT_FALSE(Contains(c.Text(), "DIVERGING?")) << c.Text();
  EXPECT_EQ(StyleOf(c, "NIS "), Style::kDim);
}

TEST(StaleOnScreen, BeforeTheLimitsAreWatchedTheAttitudePanelSaysWhenTheyStart) {
  control::Session s(Scenario());
  ASSERT_TRUE(s.AdvanceTo(3600.0).ok());
  ViewModel vm = Build(s);
  EXPECT_FALSE(vm.attitude.limits_watched);
  EXPECT_EQ(vm.attitude.limits_from_s, s.limits().settle_s());
  const std::string text = DrawAttitudePanel(vm.attitude).Text();
  EXPECT_TRUE(Contains(text, "limits from " + FormatClock(s.limits().settle_s()))) << text;
  // The Limits table says the same, with the value the limit is not yet watching.
  const std::vector<control::LimitRow> rows = control::LimitTable(s);
  const control::LimitRow& yaw = rows[control::kLimYawErr];
  EXPECT_FALSE(yaw.watched);
  EXPECT_EQ(yaw.state, "not watched");
  EXPECT_DOUBLE_EQ(yaw.value, std::abs((*s.latest())[control::kChYawEstErr]));
}

TEST(ColoursOnScreen, YellowIsYellowAndValuesAreColouredByTheirLimit) {
  control::Session s(Scenario());
  ASSERT_TRUE(s.AdvanceTo(1800.0).ok());
  const double pivot = std::abs((*s.latest())[control::kChPivot]);
  ASSERT_TRUE(control::ExecuteOperatorLine(s, fmt::format("limit pivot yellow {:.4f}", pivot / 2), nullptr).ok);
  ASSERT_TRUE(s.AdvanceTo(1900.0).ok());
  const control::Alarm* a = AlarmOf(s, "pivot_limit");
  ASSERT_NE(a, nullptr);
  ASSERT_EQ(a->level, control::AlarmLevel::kYellow);
  ViewModel vm = Build(s);
  ASSERT_EQ(vm.alarms.size(), 1u);
  EXPECT_EQ(vm.alarms[0].level, control::AlarmLevel::kYellow);
  EXPECT_EQ(vm.attitude.pivot_level, control::AlarmLevel::kYellow);
  // The board: yellow on yellow, and so is the log's line of its raising.
  Canvas log_canvas(100, 12);
  DrawLog(log_canvas, {0, 0, 100, 12}, vm.log, vm.alarms, 0, false, GlyphsFor(true), {}, -1);
  EXPECT_EQ(StyleOf(log_canvas, "CAUTION"), Style::kCaution) << log_canvas.Text();
  EXPECT_EQ(StyleOf(log_canvas, "pivot " + FormatSigned(a->value, 2)), Style::kCaution) << log_canvas.Text();
  bool raised_line = false;
  for (const LogRow& r : vm.log) {
    if (r.kind == "alarm" && Contains(r.text, "beyond yellow")) {
      EXPECT_EQ(r.style, Style::kCaution);
      raised_line = true;
    }
  }
  EXPECT_TRUE(raised_line);
  // The pivot's value in the Attitude panel: yellow. The estimated yaw: not on yellow.
  Canvas c = DrawAttitudePanel(vm.attitude);
  EXPECT_EQ(StyleInRow(c, "pivot", FormatSigned(vm.attitude.pivot_deg, 3)), Style::kCaution) << c.Text();
  EXPECT_EQ(StyleInRow(c, "YAW", FormatSigned(vm.attitude.rows[2].est, 4)), Style::kEst);
  EXPECT_EQ(StyleOf(c, "YAW"), Style::kBold);
  // A red limit under the value: red, and the alarm escalates to red on red.
  ASSERT_TRUE(control::ExecuteOperatorLine(s, fmt::format("limit pivot red {:.4f}", pivot / 1.5), nullptr).ok);
  ASSERT_TRUE(s.AdvanceTo(2000.0).ok());
  vm = Build(s);
  EXPECT_EQ(vm.attitude.pivot_level, control::AlarmLevel::kRed);
  EXPECT_EQ(vm.alarms[0].level, control::AlarmLevel::kRed);
  c = DrawAttitudePanel(vm.attitude);
  EXPECT_EQ(StyleInRow(c, "pivot", FormatSigned(vm.attitude.pivot_deg, 3)), Style::kAlarm);
  // An error beyond its limit is coloured too (yaw_err below the estimate − reference now).
  const double yaw_err = std::abs(vm.attitude.rows[2].err);
  ASSERT_TRUE(control::ExecuteOperatorLine(s, fmt::format("limit yaw_err red {:.6f}", 2 * yaw_err + 10), nullptr).ok);
  ASSERT_TRUE(control::ExecuteOperatorLine(s, fmt::format("limit yaw_err yellow {:.6f}", yaw_err / 4), nullptr).ok);
  vm = Build(s);
  EXPECT_EQ(vm.attitude.rows[2].err_level, control::AlarmLevel::kYellow);
  c = DrawAttitudePanel(vm.attitude);
  EXPECT_EQ(StyleInRow(c, "YAW", FormatSigned(vm.attitude.rows[2].err, 4)), Style::kCaution) << c.Text();
}

TEST(LimitsOnScreen, LimitListsEveryLimitByEveryRoute) {
  control::Session s(Scenario());
  ASSERT_TRUE(s.AdvanceTo(600.0).ok());
  for (const char* line : {"limit", "limit list", "limit  list "}) {
    const control::OperatorResult r = control::ExecuteOperatorLine(s, line, nullptr);
    ASSERT_TRUE(r.ok) << line << ": " << r.message;
    for (const control::LimitDef& d : control::LimitDefinitions()) {
      EXPECT_TRUE(Contains(r.message, std::string(d.name) + " ")) << line << " lacks " << d.name << "\n" << r.message;
    }
    EXPECT_TRUE(Contains(r.message, "yellow")) << r.message;
    EXPECT_TRUE(Contains(r.message, "not yet: from " + FormatClock(s.limits().settle_s()))) << r.message;
    EXPECT_FALSE(Contains(r.message, "limit needs")) << r.message;
  }
  const control::OperatorResult one = control::ExecuteOperatorLine(s, "limit roll_err", nullptr);
  ASSERT_TRUE(one.ok) << one.message;
  EXPECT_TRUE(Contains(one.message, "roll_err"));
  EXPECT_FALSE(Contains(one.message, "pitch_err"));
  const std::vector<control::LimitRow> rows = control::LimitTable(s);
  EXPECT_TRUE(Contains(one.message, control::LimitValueText(rows[control::kLimRollErr].yellow, "deg")));
  EXPECT_TRUE(Contains(one.message, control::LimitValueText(rows[control::kLimRollErr].value, "deg")));
  const control::OperatorResult bad = control::ExecuteOperatorLine(s, "limit roll_error", nullptr);
  EXPECT_FALSE(bad.ok);
  EXPECT_TRUE(Contains(bad.message, "unknown limit 'roll_error'")) << bad.message;
  // The view: a row per limit, each with its value, yellow and red.
  const ViewModel vm = Build(s);
  ASSERT_EQ(vm.limits.size(), static_cast<size_t>(control::kLimitCount));
  Canvas c(200, 30);
  DrawLimits(c, {0, 0, 200, 30}, vm, 0, GlyphsFor(true));
  const std::string text = c.Text();
  for (const control::LimitRow& r : vm.limits) EXPECT_TRUE(Contains(text, r.name)) << r.name << "\n" << text;
  EXPECT_TRUE(Contains(text, "not yet: from " + FormatClock(s.limits().settle_s()))) << text;
  Canvas narrow(60, 15);
  DrawLimits(narrow, {0, 0, 60, 14}, vm, 3, GlyphsFor(true));
  for (int y = 0; y < 15; ++y) EXPECT_LE(Columns(narrow.RowText(y)), 60);
  EXPECT_TRUE(Contains(narrow.Text(), "pivot"));
}

TEST(LimitsOnScreen, OneAlarmIsAcknowledgedAtATime) {
  control::Session s(Scenario());
  ASSERT_TRUE(s.AdvanceTo(1800.0).ok());
  const double pivot = std::abs((*s.latest())[control::kChPivot]);
  ASSERT_TRUE(control::ExecuteOperatorLine(s, fmt::format("limit pivot yellow {:.4f}", pivot / 2), nullptr).ok);
  ASSERT_TRUE(control::ExecuteOperatorLine(s, "limit nis yellow 0.01", nullptr).ok);
  ASSERT_TRUE(s.AdvanceTo(1900.0).ok());
  const control::Alarm* p = AlarmOf(s, "pivot_limit");
  const control::Alarm* n = AlarmOf(s, "ekf_divergence");
  ASSERT_NE(p, nullptr);
  ASSERT_NE(n, nullptr);
  const int pivot_id = p->id, nis_id = n->id;
  ASSERT_EQ(s.unacknowledged_alarms(), 2);
  const control::OperatorResult r = control::ExecuteOperatorLine(s, "ack " + std::to_string(pivot_id), nullptr);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(AlarmOf(s, "pivot_limit")->acknowledged);
  EXPECT_FALSE(AlarmOf(s, "ekf_divergence")->acknowledged);
  EXPECT_EQ(s.unacknowledged_alarms(), 1);
  // Again, or an id that is not there: refused, nothing changes.
  EXPECT_FALSE(control::ExecuteOperatorLine(s, "ack " + std::to_string(pivot_id), nullptr).ok);
  EXPECT_FALSE(control::ExecuteOperatorLine(s, "ack 999", nullptr).ok);
  EXPECT_FALSE(control::ExecuteOperatorLine(s, "ack x", nullptr).ok);
  EXPECT_EQ(s.unacknowledged_alarms(), 1);
  // The Limits view's rows carry the alarm Enter acknowledges.
  const std::vector<LimitsViewRow> rows = LimitsViewRows(Build(s));
  EXPECT_EQ(rows[control::kLimNis].alarm_id, nis_id);
  EXPECT_FALSE(rows[control::kLimNis].acknowledged);
  EXPECT_TRUE(rows[control::kLimPivot].acknowledged);
  // A cleared alarm acknowledged alone leaves the board.
  ASSERT_TRUE(control::ExecuteOperatorLine(s, "limit nis yellow 12", nullptr).ok);
  ASSERT_TRUE(s.AdvanceTo(2000.0).ok());
  ASSERT_FALSE(AlarmOf(s, "ekf_divergence")->active);
  ASSERT_TRUE(control::ExecuteOperatorLine(s, "ack " + std::to_string(nis_id), nullptr).ok);
  EXPECT_EQ(AlarmOf(s, "ekf_divergence"), nullptr);
  EXPECT_NE(AlarmOf(s, "pivot_limit"), nullptr);
  EXPECT_EQ(s.unacknowledged_alarms(), 0);
}

TEST(TimesOnScreen, MessagesGiveTimesInTheClockFormat) {
  EXPECT_EQ(ScreenTimes("pivot would reach +4.000 deg at t=264311.6 s, beyond"), "pivot would reach +4.000 deg at 3d01:25:11, beyond");
  EXPECT_EQ(ScreenTimes("watched from 172800 s"), "watched from 2d00:00:00");
  EXPECT_EQ(ScreenTimes("masked from t=3600 s to t=4200 s (10 min)"), "masked from 01:00:00 to 01:10:00 (10 min)");
  EXPECT_EQ(ScreenTimes("pulse duration 30.0 s must be"), "pulse duration 30.0 s must be");  // a duration stays
  // The log shows its events so, whatever the session wrote.
  control::Session s(Scenario());
  ASSERT_TRUE(s.AdvanceTo(600.0).ok());
  s.Log(control::EventKind::kInfo, "session", "something at t=5400.0 s");
  EXPECT_EQ(Build(s).log.back().text, "something at 01:30:00");
}

// The console's verdict comes from the same decision as a headless run's: a signal is
// "interrupted" with 128 + its number in summary.json.
TEST(ConsoleVerdict, ASignalGivesInterruptedAndItsExitCode) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    control::Session s(Scenario());
    ASSERT_TRUE(s.AdvanceTo(900.0).ok());
    control::RunFacts facts;
    facts.simulated_s = s.time();
    facts.signal = sig;
    const control::RunVerdict v = control::DecideVerdict(facts, s);
    EXPECT_EQ(v.result, "interrupted");
    EXPECT_EQ(v.exit_code, 128 + sig);
    EXPECT_EQ(v.reason, "interrupted by " + control::SignalName(sig) + " at 00:15:00");
    const std::string json = s.SummaryJson(1.0, nlohmann::ordered_json::object(), v, facts);
    EXPECT_TRUE(Contains(json, "\"result\": \"interrupted\"")) << json.substr(json.size() - 600);
    EXPECT_TRUE(Contains(json, fmt::format("\"exit_code\": {}", 128 + sig)));
    EXPECT_TRUE(Contains(json, "\"interrupted\": \"" + control::SignalName(sig) + "\""));
    EXPECT_TRUE(Contains(json, "\"verdict\": \"INTERRUPTED\""));
  }
}

}  // namespace
}  // namespace tiltops::console

namespace tiltops::console {
namespace {

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The real route: the console's Finish with the signal the frame loop saw (console_app.cpp).
TEST(ConsoleVerdict, AnInterruptedConsoleWritesInterruptedAndReturnsItsExitCode) {
  for (const int sig : {SIGINT, SIGTERM, SIGHUP, 0}) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / fmt::format("tiltops-console-verdict-{}-{}", ::getpid(), sig);
    ConsoleOptions o;
    o.scenario_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";
    o.no_procedure = true;
    o.out_dir = dir.string();
    {
      ConsoleController c(o);
      c.AdvanceTo(1200.0);
      EXPECT_EQ(c.Finish(1.0, sig), sig == 0 ? 0 : 128 + sig);
      EXPECT_EQ(c.Finish(1.0, 0), sig == 0 ? 0 : 128 + sig) << "once: later calls say the same";
    }
    const std::string json = Slurp(dir / "summary.json");
    if (sig == 0) {
      EXPECT_TRUE(Contains(json, "\"result\": \"pass\"")) << json.substr(json.size() - 400);
      EXPECT_TRUE(Contains(json, "\"exit_code\": 0"));
    } else {
      EXPECT_TRUE(Contains(json, "\"result\": \"interrupted\"")) << json.substr(json.size() - 400);
      EXPECT_TRUE(Contains(json, fmt::format("\"exit_code\": {}", 128 + sig)));
      EXPECT_TRUE(Contains(json, "\"interrupted\": \"" + control::SignalName(sig) + "\""));
      EXPECT_TRUE(Contains(Slurp(dir / "events.csv"), "interrupted by " + control::SignalName(sig)));
    }
    std::filesystem::remove_all(dir);
  }
}

}  // namespace
}  // namespace tiltops::console

namespace tiltops::console {
namespace {

// Issue 28: from 60×15 up, panels are dropped, never drawn over one another; the header's
// clocks are whole beside the alarm badge; the schedule never says "rows 1-0".
TEST(LayoutDegrades, DownTo60x15PanelsAreDroppedNeverOverwritten) {
  control::Session s(Scenario());
  ASSERT_TRUE(s.AdvanceTo(3600.0).ok());
  // Two alarms unacknowledged: the badge at its longest.
  ASSERT_TRUE(control::ExecuteOperatorLine(s, "limit nis yellow 0.01", nullptr).ok);
  ASSERT_TRUE(control::ExecuteOperatorLine(s, fmt::format("limit pivot yellow {:.4f}",
                                                          std::abs((*s.latest())[control::kChPivot]) / 2), nullptr).ok);
  ASSERT_TRUE(s.AdvanceTo(3700.0).ok());
  ASSERT_EQ(s.unacknowledged_alarms(), 2);
  for (auto [w, h] : {std::pair{60, 15}, {64, 16}, {70, 20}, {80, 24}, {100, 30}, {132, 40}, {200, 60}}) {
    const Layout l = ComputeLayout(w, h, false);
    std::vector<Rect> rects = {l.header, l.attitude, l.charts, l.schedule, l.status, l.service};
    if (l.wide) {
      rects.insert(rects.end(), {l.history, l.log, l.procedure});
    } else {
      rects.push_back(l.tabbed);
    }
    for (size_t i = 0; i < rects.size(); ++i) {
      for (size_t j = i + 1; j < rects.size(); ++j) {
        const Rect &a = rects[i], &b = rects[j];
        if (a.empty() || b.empty()) continue;
        EXPECT_TRUE(a.right() <= b.x || b.right() <= a.x || a.bottom() <= b.y || b.bottom() <= a.y)
            << w << "x" << h << " panels " << i << " and " << j;
      }
    }
    EXPECT_GE(l.schedule.h, 3) << w << "x" << h << ": a schedule row";
    EXPECT_GE(l.wide ? l.log.h : l.tabbed.h, 4) << w << "x" << h << ": three log rows";
    UiState ui;
    BuildOptions o;
    o.chart_columns = ChartDataColumns(l.charts, true);
    const ViewModel vm = BuildViewModel(s, nullptr, ui, o);
    Canvas c(w, h);
    DrawScreen(c, l, vm, ui, {});
    const std::string header = c.RowText(0);
    EXPECT_TRUE(Contains(header, vm.header.elapsed)) << w << "x" << h << ": " << header;
    EXPECT_TRUE(Contains(header, "ALARMS 2")) << w << "x" << h << ": " << header;
    if (w >= 80) {
      EXPECT_TRUE(Contains(header, vm.header.utc + "  " + vm.header.elapsed)) << header;
      EXPECT_TRUE(Contains(header, "ALARMS 2 (a: ack)")) << header;
    }
    const std::string text = c.Text();
    EXPECT_FALSE(Contains(text, "rows 1-0")) << text;
    EXPECT_TRUE(Contains(text, "─ Schedule ─")) << text;
    EXPECT_TRUE(Contains(text, l.wide ? "─ Log ─" : "[Log]")) << w << "x" << h << "\n" << text;
    // Every lower panel's title line ends in its rule (nothing drawn over it).
    for (int y = 0; y < h; ++y) {
      const std::string row = c.RowText(y);
      if (row.rfind("─ Schedule", 0) == 0 || row.rfind("─ History", 0) == 0 || row.rfind("─ [", 0) == 0) {
        EXPECT_EQ(row.substr(row.size() - 3), "─") << w << "x" << h << " row " << y << ": " << row;
      }
      EXPECT_LE(Columns(row), w);
    }
  }
}

// Help laid out per width: no item cut mid-phrase. Each folded row of a command's
// description is as full as the width allows (the next row's first word would not have
// fitted), and the limit command's two-line description reads on as one.
TEST(LayoutDegrades, HelpIsLaidOutPerWidth) {
  for (const int w : {60, 80, 120, 200}) {
    Canvas c(w, 400);
    DrawHelp(c, {0, 0, w, 400}, HelpLines(true), 0, GlyphsFor(true));
    const std::string text = c.Text();
    std::vector<std::string> rows;
    for (int y = 0; y < 400; ++y) rows.push_back(c.RowText(y));
    for (const std::string& r : rows) EXPECT_LE(Columns(r), w);
    const auto find = [&](const std::string& what) {
      return std::find_if(rows.begin(), rows.end(), [&](const std::string& r) { return Contains(r, what); }) - rows.begin();
    };
    const long from = find("OPERATOR COMMANDS"), to = find("CONSOLE COMMANDS");
    ASSERT_LT(from, to) << text;
    for (long y = from + 1; y + 1 < to; ++y) {
      const std::string& next = rows[static_cast<size_t>(y + 1)];
      const size_t lead = next.find_first_not_of(' ');
      // Rows of one description share their indent; another indent begins a new part.
      if (lead == std::string::npos || lead < 6 || rows[static_cast<size_t>(y)].find_first_not_of(' ') != lead) continue;
      const std::string word = next.substr(lead, next.find(' ', lead) - lead);
      EXPECT_GT(Columns(rows[static_cast<size_t>(y)]) + 1 + Columns(word), w - 2)
          << w << " columns: row " << y << " ends short of the width, mid-phrase:\n" << rows[static_cast<size_t>(y)]
          << "\n" << next;
    }
    std::string flat;
    for (const std::string& r : rows) {
      const size_t b = r.find_first_not_of(' ');
      flat += (b == std::string::npos ? std::string() : r.substr(b)) + " ";
    }
    EXPECT_TRUE(Contains(flat, "yaw_err deg; pivot deg; wheel N·m·s margin; nis;")) << w << "\n" << text;
    EXPECT_TRUE(Contains(flat, "INSTRUCTOR COMMANDS")) << "the instructor's commands";
  }
}

}  // namespace
}  // namespace tiltops::console

namespace tiltops::console {
namespace {

// Issue 28: operator.txt and the journal's inputs hold every input; a line that did not run
// is there as a comment ("# not run: LINE  (REASON)"), which a replay reads and does nothing
// with, as the session did.
TEST(EveryInputRecorded, ALineThatDidNotRunIsRecordedAsAComment) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / fmt::format("tiltops-not-run-{}", ::getpid());
  ConsoleOptions o;
  o.scenario_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";
  o.no_procedure = true;
  o.out_dir = dir.string();
  const std::vector<std::string> bad = {"pivto step 1", "pivot step x", "proc pause", "limit roll_err red"};
  {
    ConsoleController c(o);
    c.AdvanceTo(600.0);
    const auto type = [&](const std::string& line) {
      c.HandleKey(':');
      for (const char ch : line) c.HandleKey(static_cast<unsigned char>(ch));
      c.HandleKey(key::kEnter);
    };
    type("note before");
    for (const std::string& b : bad) {
      type(b);
      const auto& inputs = c.session().operator_inputs();
      ASSERT_FALSE(inputs.empty());
      EXPECT_EQ(inputs.back().second.rfind("# not run: " + b + "  (", 0), 0u) << inputs.back().second;
    }
    // Refused by the session after it parsed: recorded as typed (a replay refuses it too).
    type("cancel 999");
    EXPECT_EQ(c.session().operator_inputs().back().second, "cancel 999");
    EXPECT_EQ(c.session().operator_inputs().size(), 6u);
    c.Finish(1.0);
  }
  // The comment is one line of text whatever was typed.
  const std::string nasty = control::NotRunComment("pivot\x01step " + std::string(5000, 'x'), "why");
  EXPECT_LT(nasty.size(), 400u);
  EXPECT_EQ(nasty.find('\x01'), std::string::npos);
  // The file loads as an --operator file, the journal's inputs hold the same lines, and a
  // replay runs the comments as nothing.
  const std::vector<control::TimedOperatorLine> lines = control::LoadOperatorFile((dir / "operator.txt").string());
  ASSERT_EQ(lines.size(), 6u);
  for (size_t i = 0; i < bad.size(); ++i) EXPECT_EQ(lines[i + 1].line.rfind("# not run: " + bad[i], 0), 0u);
  control::Session replay(Scenario());
  ASSERT_TRUE(replay.AdvanceTo(600.0).ok());
  for (size_t i = 0; i + 1 < lines.size(); ++i) {
    const control::OperatorResult r = control::ExecuteOperatorLine(replay, lines[i].line, nullptr);
    EXPECT_TRUE(r.ok) << lines[i].line << ": " << r.message;
  }
  EXPECT_EQ(replay.operator_inputs().size(), 5u);  // recorded again, as they were
  std::filesystem::remove_all(dir);
}

// Issue 28: the same fault twice over the same time is refused, with the one it repeats;
// the refused line is not the instructor's record.
TEST(EveryInputRecorded, AnIdenticalOverlappingFaultIsRefused) {
  control::Session s(Scenario());
  ASSERT_TRUE(s.AdvanceTo(600.0).ok());
  ASSERT_TRUE(control::ExecuteInstructorLine(s, "fault pivot_stuck for 1h").ok);
  const control::OperatorResult again = control::ExecuteInstructorLine(s, "fault pivot_stuck at 00:30:00 for 1h");
  EXPECT_FALSE(again.ok);
  EXPECT_TRUE(Contains(again.message, "repeats fault #1")) << again.message;
  EXPECT_TRUE(Contains(again.message, "fault clear 1 first")) << again.message;
  EXPECT_EQ(s.faults().size(), 1u);
  EXPECT_EQ(s.instructor_inputs().size(), 1u);
  // After it (not overlapping), or another kind: accepted.
  EXPECT_TRUE(control::ExecuteInstructorLine(s, "fault pivot_stuck at 02:00:00 for 1h").ok);
  EXPECT_TRUE(control::ExecuteInstructorLine(s, "fault telemetry_gap for 10m").ok);
  EXPECT_EQ(s.faults().size(), 3u);
  sim::FaultSpec same;
  same.kind = sim::FaultKind::kTelemetryGap;
  same.at_s = 700.0;
  same.duration_s = 60.0;
  EXPECT_THROW(s.InjectFault(same, "test"), std::invalid_argument);
  // Cleared, the same fault may come again.
  ASSERT_TRUE(s.ClearFault(3));
  EXPECT_NO_THROW(s.InjectFault(same, "test"));
}

}  // namespace
}  // namespace tiltops::console
