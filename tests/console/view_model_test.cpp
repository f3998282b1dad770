// Facts about console/view_model.cpp: what each panel of the console shows, built from a
// real Session without a terminal. The header's clocks, the schedule (countdowns, planned
// vs final, source, state, routine pitch updates summarized, held axes and suspended
// commands), the history, the attitude table (truth only for an instructor who asked for
// it), and the charts' data.
#include "console/view_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "console/view_cache.hpp"
#include "control/operator_language.hpp"
#include "control/session.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"

namespace tiltops::console {
namespace {

sim::Scenario DefaultScenario() {
  return scripting::LoadScenarioFile(std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua");
}

class ViewModelTest : public ::testing::Test {
 protected:
  control::Session session{DefaultScenario()};
  UiState ui;

  ViewModel Build(int chart_columns = 64) {
    BuildOptions o;
    o.chart_columns = chart_columns;
    return BuildViewModel(session, nullptr, ui, o);
  }
  std::vector<const ScheduleRow*> Commands(const ViewModel& vm) {
    std::vector<const ScheduleRow*> out;
    for (const ScheduleRow& r : vm.schedule) {
      if (r.kind == ScheduleRow::Kind::kCommand) out.push_back(&r);
    }
    return out;
  }
};

TEST(FormatTest, ClockReadsBackAsAnOperatorTimeTag) {
  EXPECT_EQ(FormatClock(0.0), "00:00:00");
  EXPECT_EQ(FormatClock(5400.9), "01:30:00");
  EXPECT_EQ(FormatClock(86400.0 + 3723.0), "1d01:02:03");
  for (double t : {0.0, 59.0, 5400.0, 86399.0, 2 * 86400.0 + 61.0}) {
    EXPECT_DOUBLE_EQ(control::ParseTimeTag(FormatClock(t), 0.0), t) << FormatClock(t);
  }
}

TEST(FormatTest, CountdownRoundsUpAndSaysNow) {
  EXPECT_EQ(FormatCountdown(0.2), "now");
  EXPECT_EQ(FormatCountdown(-0.4), "now");
  EXPECT_EQ(FormatCountdown(754.2), "00:12:35");  // never "00:00:00" before it is due
  EXPECT_EQ(FormatCountdown(0.6), "00:00:01");
  EXPECT_EQ(FormatCountdown(-5.0), "-00:00:05");
  EXPECT_EQ(FormatCountdown(90000.0), "1d01:00:00");
}

TEST(FormatTest, UtcSignedAndWarp) {
  const double epoch = DefaultScenario().orbit.epoch_unix_s;  // 2026-03-19T22:59:41Z (issue 14: at 116.0° E)
  EXPECT_EQ(FormatUtc(epoch), "2026-03-19 22:59:41Z");
  EXPECT_EQ(FormatUtc(epoch + 86400.0 + 3661.5), "2026-03-21 00:00:42Z");
  EXPECT_EQ(FormatSigned(0.12345, 4), "+0.1235");
  EXPECT_EQ(FormatSigned(-0.00001, 4), "+0.0000");  // no "-0.0000"
  EXPECT_EQ(FormatSigned(-1.5, 2), "-1.50");
  EXPECT_EQ(FormatSigned(kNoValue, 2), "");
  EXPECT_EQ(FormatWarp(10000.0), "10000x");
  EXPECT_EQ(FormatWarp(1.0), "1x");
  EXPECT_EQ(WindowName(3600.0), "1 h");
  EXPECT_EQ(WindowName(2 * 86400.0), "2 d");
}

TEST_F(ViewModelTest, HeaderShowsClocksOrbitPhaseRunStateAndHolds) {
  ASSERT_TRUE(session.AdvanceTo(3600.0).ok());
  ui.mode = RunMode::kRunning;
  ui.warp = 600.0;
  ViewModel vm = Build();
  const HeaderModel& h = vm.header;
  EXPECT_EQ(h.utc, "2026-03-19 23:59:41Z");
  EXPECT_EQ(h.elapsed, "T+01:00:00");
  EXPECT_EQ(h.scenario, "koreasat_i2");
  ASSERT_NE(session.latest(), nullptr);
  EXPECT_DOUBLE_EQ(h.since_node_s, (*session.latest())[control::kChTNode]);  // a frame at 3600 s
  EXPECT_NEAR(h.orbit_phase_deg, std::fmod(deg(kEarthRate_rad_s * h.since_node_s), 360.0), 1e-9);
  EXPECT_EQ(h.mode, RunMode::kRunning);
  EXPECT_EQ(h.warp, 600.0);
  EXPECT_TRUE(h.procedure.empty());
  EXPECT_EQ(h.alarms_unacknowledged, 0);
  EXPECT_TRUE(h.held.empty());

  session.Hold(control::Axis::kPivot, control::CommandSource::kOperator, "operator");
  vm = Build();
  ASSERT_EQ(vm.header.held.size(), 1u);
  EXPECT_EQ(vm.header.held[0], "pivot");
}

TEST_F(ViewModelTest, ScheduleListsPivotPairsWithCountdownsAndHidesRoutinePitchUpdates) {
  ASSERT_TRUE(session.AdvanceTo(600.0).ok());
  const ViewModel vm = Build();
  ASSERT_FALSE(vm.schedule.empty());
  // The routine commands on one summary row.
  EXPECT_EQ(vm.schedule[0].kind, ScheduleRow::Kind::kSummary);
  EXPECT_NE(vm.schedule[0].text.find("pitch ref every 20 s (ground loop)"), std::string::npos) << vm.schedule[0].text;
  EXPECT_NE(vm.schedule[0].text.find("torquer auto"), std::string::npos);
  const auto cmds = Commands(vm);
  ASSERT_GE(cmds.size(), 10u);  // the ground loop schedules 6 h of pairs ahead
  double last = 0.0;
  for (const ScheduleRow* r : cmds) {
    EXPECT_NE(r->command, "pitch_ref");
    EXPECT_GE(r->t_tag, last);  // soonest first
    last = r->t_tag;
  }
  const ScheduleRow& next = *cmds.front();
  const control::Command* c = session.queue().Find(next.id);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(next.command, "pivot_pair");
  EXPECT_EQ(next.countdown, FormatCountdown(c->t_tag - 600.0));
  EXPECT_EQ(next.at, FormatClock(c->t_tag));
  EXPECT_EQ(next.source, "ground_loop");
  EXPECT_EQ(next.state, "planned");
  EXPECT_FALSE(next.suspended);
  // Planned: the open-loop prediction; final: computed from the estimate when armed.
  EXPECT_EQ(next.planned, FormatSigned(deg(c->planned), 4) + " deg/s");
  EXPECT_EQ(next.final_value, "auto (Eq. 37)");
}

TEST_F(ViewModelTest, HeldAxisSuspendsAutomaticCommandsButNotTheOperators) {
  ASSERT_TRUE(session.AdvanceTo(600.0).ok());
  ASSERT_TRUE(control::ExecuteOperatorLine(session, "hold pivot", nullptr).ok);
  ASSERT_TRUE(control::ExecuteOperatorLine(session, "pivot step 0.1 at +10m", nullptr).ok);
  const ViewModel vm = Build();
  ASSERT_EQ(vm.schedule[0].kind, ScheduleRow::Kind::kHold);
  EXPECT_NE(vm.schedule[0].text.find("HELD pivot"), std::string::npos) << vm.schedule[0].text;
  int suspended = 0, operator_rows = 0;
  for (const ScheduleRow* r : Commands(vm)) {
    if (r->source == "ground_loop" && r->command == "pivot_pair") {
      EXPECT_TRUE(r->suspended);
      EXPECT_EQ(r->state, "suspended");
      ++suspended;
    }
    if (r->source == "operator") {
      ++operator_rows;
      EXPECT_FALSE(r->suspended);  // the operator's own commands go through a hold
      EXPECT_EQ(r->command, "pivot_step");
      EXPECT_EQ(r->state, "planned");
      EXPECT_EQ(r->countdown, "00:10:00");
      EXPECT_EQ(r->planned, "+0.1000 deg");
    }
  }
  EXPECT_GE(suspended, 10);
  EXPECT_EQ(operator_rows, 1);
}

TEST_F(ViewModelTest, HistoryShowsPlannedAndFinalValuesSourcesAndWhy) {
  ASSERT_TRUE(session.AdvanceTo(600.0).ok());
  ASSERT_TRUE(control::ExecuteOperatorLine(session, "hold pivot", nullptr).ok);
  ASSERT_TRUE(control::ExecuteOperatorLine(session, "pivot step 0.1", nullptr).ok);
  EXPECT_FALSE(control::ExecuteOperatorLine(session, "pivot step 9", nullptr).ok);  // beyond ±2×limit
  ASSERT_TRUE(session.AdvanceTo(2 * 3600.0).ok());
  const ViewModel vm = Build();
  bool executed_pair = false, operator_step = false, rejected = false, suspended = false;
  double last = 1e300;
  for (const HistoryRow& r : vm.history) {
    EXPECT_NE(r.command == "pitch_ref" && r.state == "executed", true);  // routine updates left out
    EXPECT_LE(r.t_s, last);  // newest first
    last = r.t_s;
    if (r.command == "pivot_pair" && r.state == "executed") {
      executed_pair = true;
      EXPECT_FALSE(r.planned.empty());
      EXPECT_FALSE(r.final_value.empty());
      EXPECT_NE(r.reason.find("roll est"), std::string::npos) << r.reason;  // why: the Eq. 37 inputs
    }
    if (r.source == "operator" && r.command == "pivot_step" && r.state == "executed") {
      operator_step = true;
      EXPECT_EQ(r.final_value, "+0.1000 deg");
    }
    if (r.state == "rejected") {
      rejected = true;
      EXPECT_FALSE(r.reason.empty());
    }
    if (r.state == "cancelled" && r.reason.find("suspended") != std::string::npos) suspended = true;
  }
  EXPECT_TRUE(executed_pair);  // the pair at 00:01:00, before the hold
  EXPECT_TRUE(operator_step);
  EXPECT_TRUE(rejected);
  EXPECT_TRUE(suspended);  // the ground loop's pairs that came due while held
}

TEST_F(ViewModelTest, AttitudeShowsWhatTheGroundSeesAndTruthOnlyToAnInstructorWhoAsked) {
  ASSERT_TRUE(session.AdvanceTo(1200.0).ok());
  const control::FrameRecord& f = *session.latest();
  for (bool instructor : {false, true}) {
    for (bool show : {false, true}) {
      ui.instructor = instructor;
      ui.show_truth = show;
      const AttitudeModel a = Build().attitude;
      const bool truth = instructor && show;
      EXPECT_EQ(a.show_truth, truth);
      for (const AttitudeRow& r : a.rows) {
        EXPECT_EQ(std::isnan(r.truth), !truth) << r.axis;
        EXPECT_EQ(std::isnan(r.truth_err), !truth) << r.axis;
      }
      EXPECT_EQ(std::isnan(a.h_truth), !truth);
    }
  }
  ui.instructor = false;
  const AttitudeModel a = Build().attitude;
  EXPECT_EQ(a.rows[0].meas, f[control::kChRollMeas]);
  EXPECT_EQ(a.rows[0].est, f[control::kChRollEst]);
  EXPECT_EQ(a.rows[0].ref, f[control::kChRollRef]);
  EXPECT_EQ(a.rows[0].err, f[control::kChRollEstErr]);
  EXPECT_TRUE(std::isnan(a.rows[2].meas));  // no yaw sensor: the yaw is estimated from roll
  EXPECT_EQ(a.rows[2].est, f[control::kChYawEst]);
  EXPECT_EQ(a.rows[2].sigma, f[control::kChYawSigma]);
  EXPECT_EQ(a.pivot_deg, f[control::kChPivot]);
  EXPECT_DOUBLE_EQ(a.pivot_max_deg, 4.0);
  EXPECT_EQ(a.torquer_polarity, static_cast<int>(f[control::kChTorquer]));
  EXPECT_GE(a.torquer_duty, 0.0);
  EXPECT_LE(a.torquer_duty, 1.0);
  EXPECT_EQ(a.h_meas, f[control::kChHMeas]);
}

TEST_F(ViewModelTest, ChartsHoldTheWindowsMinAndMaxPerColumnAndNoTruthForOperators) {
  ASSERT_TRUE(session.AdvanceTo(2 * 3600.0).ok());
  ui.chart_window = 0;  // 1 h
  const ViewModel vm = Build(50);
  ASSERT_EQ(vm.charts.size(), 3u);
  EXPECT_EQ(vm.charts[0].title, "roll");
  EXPECT_EQ(vm.charts[1].title, "yaw");
  EXPECT_EQ(vm.charts[2].title, "pivot");
  EXPECT_DOUBLE_EQ(vm.charts[2].limit, 4.0);
  EXPECT_DOUBLE_EQ(vm.charts[0].t_end - vm.charts[0].t_start, 3600.0);
  // The columns are 72-s cells from t = 0; the newest sample's is the last column.
  const control::TelemetryHistory& hist = session.history();
  const double t_last = hist.latest()[control::kChT];
  EXPECT_DOUBLE_EQ(vm.charts[0].t_start, (std::floor(t_last / 72.0) - 49) * 72.0);
  EXPECT_GT(vm.charts[0].t_end, t_last);
  // The reference: every sample from the chart's start on, read here.
  control::TelemetryHistory::WindowStats est;
  est.min = INFINITY;
  est.max = -INFINITY;
  for (size_t i = hist.LowerBound(vm.charts[0].t_start); i < hist.size(); ++i) {
    est.min = std::min(est.min, hist[i][control::kChRollEst]);
    est.max = std::max(est.max, hist[i][control::kChRollEst]);
  }
  for (const ChartModel& c : vm.charts) {
    for (const SeriesModel& s : c.series) {
      EXPECT_NE(s.style, Style::kTruth);
      ASSERT_EQ(s.lo.size(), 50u);
      for (size_t i = 0; i < s.lo.size(); ++i) {
        ASSERT_FALSE(std::isnan(s.lo[i])) << c.title << " " << s.name << " column " << i;  // 36 frames each
        EXPECT_LE(s.lo[i], s.hi[i]);
      }
    }
  }
  const SeriesModel& roll_est = vm.charts[0].series[1];
  EXPECT_EQ(roll_est.name, "est");
  EXPECT_DOUBLE_EQ(*std::min_element(roll_est.lo.begin(), roll_est.lo.end()), est.min);
  EXPECT_DOUBLE_EQ(*std::max_element(roll_est.hi.begin(), roll_est.hi.end()), est.max);

  ui.instructor = ui.show_truth = true;
  const ViewModel with_truth = Build(50);
  EXPECT_EQ(with_truth.charts[0].series.back().style, Style::kTruth);
}

// The charts (and the torquer's duty) a ViewCache keeps are moved on by each frame's new
// samples (issue 29: every station's screen shows them): at every frame they are the charts
// made afresh from the whole history, column by column, for each window, width and truth,
// while the window fills and after it scrolls, across steps shorter and longer than a column.
TEST_F(ViewModelTest, ChartsMovedOnFrameByFrameAreTheChartsMadeAfresh) {
  ViewCache cache;
  double t = 0.0;
  int frames = 0;
  for (const double step : {30.0, 61.0, 400.0, 5.0, 3000.0, 90.0}) {
    for (int k = 0; k < 12; ++k) {
      t += step;
      ASSERT_TRUE(session.AdvanceTo(t).ok());
      ++frames;
      for (const int window : {0, 1}) {
        for (const bool truth : {false, true}) {
          ui.chart_window = window;
          ui.instructor = ui.show_truth = truth;
          BuildOptions o;
          o.chart_columns = window == 0 ? 50 : 37;
          const ViewModel fresh = BuildViewModel(session, nullptr, ui, o);
          o.cache = &cache;
          const ViewModel kept = BuildViewModel(session, nullptr, ui, o);
          EXPECT_EQ(kept.attitude.torquer_duty, fresh.attitude.torquer_duty) << "t=" << t;  // slid on, the same
          ASSERT_EQ(kept.charts.size(), fresh.charts.size());
          for (size_t c = 0; c < fresh.charts.size(); ++c) {
            EXPECT_EQ(kept.charts[c].t_start, fresh.charts[c].t_start);
            ASSERT_EQ(kept.charts[c].series.size(), fresh.charts[c].series.size());
            for (size_t j = 0; j < fresh.charts[c].series.size(); ++j) {
              const SeriesModel &a = kept.charts[c].series[j], &b = fresh.charts[c].series[j];
              ASSERT_EQ(a.lo.size(), b.lo.size());
              for (size_t i = 0; i < a.lo.size(); ++i) {
                // Bit for bit (NaN where a column has no sample yet).
                ASSERT_TRUE(a.lo[i] == b.lo[i] || (std::isnan(a.lo[i]) && std::isnan(b.lo[i])))
                    << "t=" << t << " window " << window << " " << fresh.charts[c].title << "/" << b.name << " column " << i;
                ASSERT_TRUE(a.hi[i] == b.hi[i] || (std::isnan(a.hi[i]) && std::isnan(b.hi[i])));
              }
              EXPECT_TRUE(a.last == b.last || (std::isnan(a.last) && std::isnan(b.last)));
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(frames, 72);
  EXPECT_GT(t, 3 * 3600.0 + 3600.0);  // past the 3-h window: it scrolled
}

TEST_F(ViewModelTest, LogKeepsTheTailInOrderAndAlarmsStayUntilAcknowledged) {
  ASSERT_TRUE(session.AdvanceTo(3600.0).ok());
  ASSERT_TRUE(control::ExecuteOperatorLine(session, "note console test", nullptr).ok);
  BuildOptions o;
  o.log_rows = 5;
  const ViewModel vm = BuildViewModel(session, nullptr, ui, o);
  ASSERT_EQ(vm.log.size(), 5u);
  EXPECT_EQ(vm.log.back().text, "note: console test");
  EXPECT_EQ(vm.log.back().source, "operator");
  EXPECT_EQ(vm.log.back().style, Style::kOperator);
  for (size_t i = 1; i < vm.log.size(); ++i) EXPECT_LE(vm.log[i - 1].t_s, vm.log[i].t_s);

  // The pivot near its limit raises an alarm that stays until acknowledged (held, so
  // that no closed-loop pair brings it back meanwhile).
  ASSERT_TRUE(control::ExecuteOperatorLine(session, "hold pivot", nullptr).ok);
  const double pivot = (*session.latest())[control::kChPivot];
  ASSERT_TRUE(control::ExecuteOperatorLine(session, "pivot step " + std::to_string(3.8 - pivot), nullptr).ok);
  ASSERT_TRUE(session.AdvanceTo(session.time() + 120.0).ok());
  ViewModel a = Build();
  ASSERT_EQ(a.alarms.size(), 1u);
  EXPECT_EQ(a.alarms[0].key, "pivot_limit");
  EXPECT_FALSE(a.alarms[0].acknowledged);
  EXPECT_EQ(a.header.alarms_unacknowledged, 1);
  EXPECT_TRUE(a.attitude.pivot_alarm);
  ASSERT_TRUE(control::ExecuteOperatorLine(session, "ack", nullptr).ok);
  a = Build();
  ASSERT_EQ(a.alarms.size(), 1u);  // acknowledged, but the pivot is still there
  EXPECT_TRUE(a.alarms[0].acknowledged);
  EXPECT_EQ(a.header.alarms_unacknowledged, 0);
  EXPECT_EQ(a.header.alarms_active, 1);
  ASSERT_TRUE(control::ExecuteOperatorLine(session, "pivot step -3", nullptr).ok);
  ASSERT_TRUE(session.AdvanceTo(session.time() + 120.0).ok());
  EXPECT_TRUE(Build().alarms.empty());  // cleared after acknowledgement: gone
}

}  // namespace
}  // namespace tiltops::console
