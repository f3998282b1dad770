// Facts about the debrief (debrief/, issue 29) on the journal of a short headless run with a
// scenario's fault (torquer_failed_off at 6 h, recovered by torquer_anomaly.lua) and an
// instructor's fault replayed from an inputs file (pivot stuck at 1 h, with the operator's
// lines around it): each fault is listed with its injection time; the detection latency is
// the first alarm after the onset; the response time is the operator's first input on the
// fault's axis (not an earlier note nor a line on another axis); the recovery is the
// procedure the alarm names; the impact numbers are those of telemetry.csv at the journal's
// minute rows; a hostile folder is refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "debrief/fault_debrief.hpp"
#include "debrief/markdown.hpp"
#include "debrief/report.hpp"
#include "debrief/session_record.hpp"
#include "scratch_dir.hpp"
#include "util/child_process.hpp"

namespace tiltops::debrief {
namespace {

namespace fs = std::filesystem;

const fs::path& Scratch() {
  static const fs::path d = tiltops::testing::ProcessScratch("tiltops-debrief-test");
  return d;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The drill's run folder, made once by the tiltops executable.
const fs::path& DrillRun() {
  static const fs::path run = [] {
    const fs::path dir = Scratch() / "drill";
    fs::create_directories(Scratch());
    std::ofstream(Scratch() / "drill.lua") << "return { extends = \"" TILTOPS_SOURCE_DIR
                                              "/procedures/scenarios/koreasat_i2.lua\", name = \"drill\",\n"
                                              "  faults = { { at = \"6h\", kind = \"torquer_failed_off\", duration = \"1h\" } } }\n";
    std::ofstream(Scratch() / "inputs.txt") << "3000 operator pivot step 0.01\n"
                                               "3600 instructor fault pivot stuck for 30m\n"
                                               "3650 operator note pivot looks odd\n"
                                               "3660 operator torquer auto\n"
                                               "3720 operator hold pivot\n"
                                               "5400 operator release pivot\n";
    const util::ChildResult r = util::RunCaptured(
        {TILTOPS_BINARY, "run", TILTOPS_SOURCE_DIR "/procedures/torquer_anomaly.lua", "--scenario",
         (Scratch() / "drill.lua").string(), "--duration", "10h", "--answer", "settle_s=3600", "--inputs",
         (Scratch() / "inputs.txt").string(), "--out", dir.string(), "--quiet"});
    EXPECT_TRUE(r.started) << r.output;
    EXPECT_TRUE(fs::exists(dir / "session.db")) << r.output;
    return dir;
  }();
  return run;
}

// telemetry.csv's column `name` at the journal's minute rows (t a multiple of 60 s) in [t0, t1].
std::vector<std::pair<double, double>> CsvMinuteRows(const fs::path& csv, const std::string& name, double t0, double t1) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream s(line); std::getline(s, line, ',');) header.push_back(line);
  size_t col = 0;
  while (col < header.size() && header[col] != name) ++col;
  EXPECT_LT(col, header.size()) << name;
  std::vector<std::pair<double, double>> out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream s(line); std::getline(s, line, ',');) cells.push_back(line);
    const double t = std::stod(cells[0]);
    if (t < t0 || t > t1 || std::fmod(t, 60.0) != 0.0 || col >= cells.size()) continue;
    out.emplace_back(t, std::stod(cells[col]));
  }
  return out;
}

double MaxAbs(const std::vector<std::pair<double, double>>& rows) {
  double m = 0.0;
  for (const auto& [t, v] : rows) m = std::max(m, std::abs(v));
  return m;
}

TEST(Debrief, ListsEveryFaultWithItsInjectionDetectionResponseAndRecovery) {
  const SessionRecord r = ReadSessionRecord(DrillRun().string());
  EXPECT_EQ(r.schema_version, 4);
  EXPECT_TRUE(r.has_service);
  const std::vector<FaultDebrief> faults = DebriefFaults(r);
  ASSERT_EQ(faults.size(), 2u);

  const FaultDebrief& scenario = faults[0];
  EXPECT_EQ(scenario.fault.kind, "torquer_failed_off");
  EXPECT_EQ(scenario.fault.origin, "scenario");
  EXPECT_DOUBLE_EQ(scenario.injected_s, 0.0) << "scheduled at the run's start";
  EXPECT_DOUBLE_EQ(scenario.fault.start_s, 21600.0);
  EXPECT_DOUBLE_EQ(scenario.end_s, 25200.0);
  ASSERT_NE(scenario.alarm, nullptr);
  // The first alarm at or after the onset, whatever it is: none between the onset and it.
  for (const TimedLine& a : r.alarms) EXPECT_FALSE(a.t_s >= 21600.0 && a.t_s < scenario.alarm->t_s) << a.text;
  EXPECT_DOUBLE_EQ(scenario.detection_s, scenario.alarm->t_s - 21600.0);
  EXPECT_GT(scenario.detection_s, 0.0);
  EXPECT_LE(scenario.detection_s, 60.0) << "the torquer's flag is watched every frame";
  EXPECT_EQ(scenario.procedure, "torquer_anomaly");
  EXPECT_GE(scenario.recovery_start_s, scenario.alarm->t_s);
  EXPECT_GT(scenario.recovery_end_s, 25200.0) << "the torquer answers only after the fault ends";
  EXPECT_EQ(scenario.recovery_end_text.rfind("procedure finished", 0), 0u) << scenario.recovery_end_text;
  ASSERT_FALSE(scenario.checks.empty());
  for (const CheckRecord* c : scenario.checks) EXPECT_EQ(c->procedure, "torquer_anomaly");
  EXPECT_EQ(scenario.response, nullptr) << "the operator commanded no torquer after 06:00";

  const FaultDebrief& live = faults[1];
  EXPECT_EQ(live.fault.kind, "pivot_stuck");
  EXPECT_EQ(live.fault.origin, "instructor");
  EXPECT_DOUBLE_EQ(live.injected_s, 3600.0);
  EXPECT_EQ(live.injected_line, "fault pivot stuck for 30m");
  EXPECT_DOUBLE_EQ(live.fault.start_s, 3600.0);
  EXPECT_DOUBLE_EQ(live.end_s, 5400.0);
  ASSERT_NE(live.response, nullptr);
  EXPECT_EQ(live.response->text, "hold pivot") << "not the note, nor the torquer line before it";
  EXPECT_DOUBLE_EQ(live.response_s, 120.0);
}

TEST(Debrief, TheImpactIsTelemetryCsvsAtTheJournalsMinuteRows) {
  const SessionRecord r = ReadSessionRecord(DrillRun().string());
  const std::vector<FaultDebrief> faults = DebriefFaults(r);
  ASSERT_EQ(faults.size(), 2u);
  const fs::path csv = DrillRun() / "telemetry.csv";
  for (const FaultDebrief& d : faults) {
    const double t0 = d.fault.start_s, t1 = d.end_s;
    const auto roll = CsvMinuteRows(csv, "roll_est_err_deg", t0, t1);
    const auto yaw = CsvMinuteRows(csv, "yaw_est_err_deg", t0, t1);
    const auto eirp = CsvMinuteRows(csv, "eirp_loss_est_dB", t0, t1);
    ASSERT_EQ(static_cast<long>(roll.size()), d.during.rows) << "fault #" << d.fault.id;
    EXPECT_GT(d.during.rows, 25);
    EXPECT_NEAR(d.during.roll.max_abs, MaxAbs(roll), 1e-6) << "telemetry.csv keeps 6 decimals";
    EXPECT_NEAR(d.during.yaw.max_abs, MaxAbs(yaw), 1e-6);
    EXPECT_NEAR(d.during.eirp_loss.max_abs, MaxAbs(eirp), 1e-5);
    // Stations without link: the CSV's <station>_link columns at those rows.
    long down_rows = 0;
    std::vector<std::vector<std::pair<double, double>>> links;
    for (const char* s : {"seoul_1m2_link", "seoul_4m5_link", "seoul_9m_link"}) links.push_back(CsvMinuteRows(csv, s, t0, t1));
    double most = 0.0;
    for (size_t i = 0; i < links[0].size(); ++i) {
      double down = 0.0;
      for (const auto& l : links) down += l[i].second == 0.0 ? 1.0 : 0.0;
      most = std::max(most, down);
      if (down > 0.0) ++down_rows;
    }
    EXPECT_EQ(d.during.station_rows_down, down_rows);
    EXPECT_DOUBLE_EQ(d.during.stations_down_max, most);
  }
  // The torquer off for an hour: the yaw error grows beyond what it was before.
  EXPECT_GT(faults[0].during.yaw.max_abs, faults[0].before.yaw.max_abs);
}

TEST(Debrief, InputAxesFollowTheOperatorLanguage) {
  const std::vector<CommandRecord> commands = {{7, "pivot_step", "operator", "operator", "planned", 0.0, NAN},
                                               {8, "torquer", "operator", "operator", "planned", 0.0, NAN}};
  using V = std::vector<std::string>;
  EXPECT_EQ(InputAxes("pivot step 0.1", commands), V{"pivot"});
  EXPECT_EQ(InputAxes("hold torquer", commands), V{"torquer"});
  EXPECT_EQ(InputAxes("release all", commands), V{"any"});
  EXPECT_EQ(InputAxes("pitch bias 0.02", commands), V{"pitch"});
  EXPECT_EQ(InputAxes("insert +00:10:00 torquer +", commands), V{"torquer"});
  EXPECT_EQ(InputAxes("cancel 7", commands), V{"pivot"});
  EXPECT_EQ(InputAxes("cancel 8", commands), V{"torquer"});
  EXPECT_EQ(InputAxes("schedule pivot off", commands), V{"pivot"});
  for (const char* none : {"ack", "note pivot", "mark a", "answer k v", "# not run: pivot x", "cancel 99", "cancel x"}) {
    EXPECT_TRUE(InputAxes(none, commands).empty()) << none;
  }
  EXPECT_EQ(FaultAxes("pivot_drift"), V{"pivot"});
  EXPECT_EQ(FaultAxes("geomagnetic_disturbance"), V{"torquer"});
  EXPECT_EQ(FaultAxes("wheel_torque_degradation"), V{"pitch"});
  EXPECT_EQ(FaultAxes("earth_sensor_bias").size(), 3u);
  EXPECT_EQ(FaultAxes("uplink_loss"), V{"any"});
}

TEST(Debrief, StartingTheRecoveryTheAlarmCalledForIsTheOperatorsResponse) {
  SessionRecord r;
  r.end_s = 7200.0;
  FaultRecord f;
  f.id = 1;
  f.kind = "pivot_stuck";
  f.origin = "instructor";
  f.start_s = 600.0;
  f.end_s = 4200.0;
  r.faults = {f};
  r.alarms = {{1900.0, "session", "#16 pivot_pair failed verification → procedure pivot_anomaly"}};
  r.operator_inputs = {{1000.0, "operator", "note looking"}, {2000.0, "operator", "proc run sensor_intrusion"},
                       {2100.0, "operator", "proc run pivot_anomaly"}, {2500.0, "operator", "hold pivot"}};
  r.procedure_events = {{2100.0, "pivot_anomaly", "procedure started"},
                        {3000.0, "pivot_anomaly", "procedure finished: 3 check(s) passed"}};
  const std::vector<FaultDebrief> d = DebriefFaults(r);
  ASSERT_EQ(d.size(), 1u);
  ASSERT_NE(d[0].response, nullptr);
  EXPECT_EQ(d[0].response->text, "proc run pivot_anomaly") << "not another procedure, nor the later hold";
  EXPECT_DOUBLE_EQ(d[0].response_s, 1500.0);
  EXPECT_DOUBLE_EQ(d[0].response_after_alarm_s, 200.0);
  EXPECT_EQ(d[0].procedure, "pivot_anomaly");
}

TEST(Debrief, TheReportNamesEachFaultAndItsFigures) {
  const fs::path out = Scratch() / "report" / "drill.md";
  const DebriefResult res = WriteDebrief(DrillRun().string(), out.string());
  const std::string md = Slurp(out);
  EXPECT_NE(md.find("### Fault #1: torquer\\_failed\\_off"), std::string::npos) << md.substr(0, 2000);
  EXPECT_NE(md.find("### Fault #2: pivot\\_stuck"), std::string::npos);
  EXPECT_NE(md.find("`fault pivot stuck for 30m`"), std::string::npos);
  EXPECT_NE(md.find("**Operator response** `hold pivot` at 01:02:00, **120 s** after the onset"), std::string::npos);
  EXPECT_NE(md.find("procedure torquer\\_anomaly from"), std::string::npos);
  if (res.warnings.empty()) {  // gnuplot there
    for (const char* png : {"drill_timeline.png", "drill_fault1.png", "drill_fault2.png"}) {
      EXPECT_GT(fs::file_size(out.parent_path() / png), 1000u) << png;
      EXPECT_NE(md.find(std::string("](") + png + ")"), std::string::npos) << png;
    }
  } else {
    EXPECT_NE(md.find("No figures: "), std::string::npos);
  }
}

TEST(Debrief, RefusesAFolderThatIsNotARunWithAJournal) {
  const auto refused = [](const fs::path& dir, const std::string& why) {
    try {
      (void)ReadSessionRecord(dir.string());
      ADD_FAILURE() << dir << " was read";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(dir.filename().string()), std::string::npos) << e.what();
    }
  };
  refused(Scratch() / "no-such-run", "no such run folder");
  fs::create_directories(Scratch() / "empty-run");
  refused(Scratch() / "empty-run", "no session.db");
  fs::create_directories(Scratch() / "text-run");
  std::ofstream(Scratch() / "text-run" / "session.db") << "this is not a database, it is a text file of some length\n";
  refused(Scratch() / "text-run", "not a readable tiltops journal");
  fs::create_directories(Scratch() / "link-run");
  fs::create_symlink(DrillRun() / "session.db", Scratch() / "link-run" / "session.db");
  refused(Scratch() / "link-run", "session.db");
  EXPECT_THROW(WriteDebrief(DrillRun().string(), (Scratch() / "report.txt").string()), std::invalid_argument)
      << "--out must be a .md file";
}

// A journal's text is hostile: markup, a table's '|', HTML, a newline and an escape sequence
// come out as literal text on one line, cut at a character boundary.
TEST(Debrief, JournalTextIsLiteralMarkdown) {
  EXPECT_EQ(Md("a|b <script> *x* [l](u) #1 `c`\n\x1b[31m"),
            "a\\|b \\<script\\> \\*x\\* \\[l\\](u) \\#1 \\`c\\`  \\[31m");
  EXPECT_EQ(Md("ééé", 2), "éé…") << "characters, never half of one";
  EXPECT_EQ(MdCode("hold `pivot`\n"), "hold 'pivot' ");
  EXPECT_EQ(Span(64.0), "64 s");
  EXPECT_EQ(Span(900.0), "15.0 min");
  EXPECT_EQ(Span(NAN), "—");
}

}  // namespace
}  // namespace tiltops::debrief
