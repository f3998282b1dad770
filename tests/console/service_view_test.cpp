// Facts about the console's Service panel (console/service_model.cpp, service_view.cpp and its
// place in layout.cpp): it shows what the session's ServiceMonitor computed from the estimate
// (the operator's view), the truth only to an instructor who asked for it, every station with
// its tracking mode, look angles and loss, and colours a value beyond its limit as the attitude
// limits are coloured; it has a column of its own in the wide layout and is the fourth lower
// tab in the narrow one, without costing the 80×24 screen anything.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <cmath>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "console/canvas.hpp"
#include "console/chart_view.hpp"
#include "console/layout.hpp"
#include "console/screen_view.hpp"
#include "console/service_view.hpp"
#include "console/view_model.hpp"
#include "control/operator_language.hpp"
#include "persistence/recorder.hpp"
#include "control/session.hpp"
#include "scripting/scenario_loader.hpp"
#include "scratch_dir.hpp"

namespace tiltops::console {
namespace {

bool Contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string Render(const control::Session& s, const UiState& ui, int w, int h, Canvas* out = nullptr) {
  const Layout layout = ComputeLayout(w, h, ui.instructor && ui.show_truth);
  BuildOptions o;
  o.chart_columns = ChartDataColumns(layout.charts, ui.utf8);
  const ViewModel vm = BuildViewModel(s, nullptr, ui, o);
  Canvas c(w, h);
  DrawScreen(c, layout, vm, ui, {});
  if (out != nullptr) *out = c;
  return c.Text();
}

// Where `what` starts on the canvas (column, row), or (-1, -1).
std::pair<int, int> Find(const Canvas& c, const std::string& what) {
  for (int y = 0; y < c.height(); ++y) {
    const std::u32string row = DecodeUtf8(c.RowText(y)), w = DecodeUtf8(what);
    if (const size_t x = row.find(w); x != std::u32string::npos) return {static_cast<int>(x), y};
  }
  return {-1, -1};
}

class ServiceViewTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(session.AdvanceTo(3 * 3600.0).ok()); }
  control::Session session{scripting::LoadScenarioFile(scripting::DefaultScenarioPath())};
  UiState ui;
};

TEST_F(ServiceViewTest, TheModelIsTheEstimatesServiceAndTruthOnlyForAnInstructorWhoAsked) {
  const service::ServiceMonitor& mon = session.service();
  const control::FrameRecord& f = *session.latest();
  ServicePanelModel m = BuildViewModel(session, nullptr, ui).service;
  ASSERT_TRUE(m.have_frame);
  EXPECT_EQ(m.est.beam_error_km, mon.estimate().beam_error_km);
  EXPECT_EQ(m.est.beam_error_km, f[control::kChBeamErrEst]);  // what telemetry.csv records
  EXPECT_EQ(m.est.eirp_loss_dB, f[control::kChEirpLossEst]);
  EXPECT_EQ(m.est.pol_error_deg, f[control::kChPolErrEst]);
  EXPECT_EQ(m.est.xpd_dB, mon.estimate().xpd_dB);
  EXPECT_GT(m.est.beam_error_km, 0.0);
  EXPECT_NE(m.est.pol_error_deg, f[control::kChPolErr]);  // the estimate's view is not the truth's
  EXPECT_TRUE(std::isnan(m.truth.beam_error_km));         // an operator never sees truth
  EXPECT_TRUE(std::isnan(m.truth.pol_error_deg));
  EXPECT_FALSE(m.target_given);
  EXPECT_NEAR(m.target_lon_deg, 116.0, 1e-9);  // the slot's sub-satellite point
  ASSERT_EQ(m.stations.size(), 3u);
  int kept = 0;
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(m.stations[i].az_deg, mon.stations()[i].az_deg);
    EXPECT_EQ(m.stations[i].loss_dB, mon.stations()[i].loss_dB);
    kept += mon.stations()[i].link ? 1 : 0;
  }
  EXPECT_EQ(m.links_kept, kept);
  EXPECT_EQ(m.stations[0].tracking, "fixed");
  EXPECT_EQ(m.stations[1].tracking, "step");
  EXPECT_EQ(m.stations[2].tracking, "program");
  EXPECT_NEAR(m.stations[2].beamwidth_deg, 70.0 * (299792458.0 / 12e9) / 9.0, 1e-9);  // 70 λ/D
  EXPECT_FALSE(m.watched);  // settle_s is 2 days: the limits are not watched yet

  ui.show_truth = true;  // asked for, not an instructor: nothing
  EXPECT_TRUE(std::isnan(BuildViewModel(session, nullptr, ui).service.truth.beam_error_km));
  ui.instructor = true;
  m = BuildViewModel(session, nullptr, ui).service;
  EXPECT_EQ(m.truth.beam_error_km, mon.truth().beam_error_km);
  EXPECT_EQ(m.truth.pol_error_deg, f[control::kChPolErr]);
}

// Issue 28: every number the panel shows is the one its frame's telemetry.csv row holds
// (the estimate's polarization losses were 0 on the screen and absent from the file).
TEST(ServiceFileTest, ThePanelsLossesAndXpdAreTheFramesTelemetryCsvColumns) {
  const std::filesystem::path dir = testing::ProcessScratch("service-file") / "run";
  control::Session s{scripting::LoadScenarioFile(scripting::DefaultScenarioPath())};
  auto recorder = std::make_unique<persistence::Recorder>(dir.string());
  recorder->SetThreadedWriter(false);
  persistence::Recorder& files = *recorder;
  s.AttachRecorder(std::move(recorder));
  ASSERT_TRUE(s.AdvanceTo(2 * 3600.0).ok());
  files.Flush();
  std::ifstream in(dir / "telemetry.csv");
  std::string header, line, last;
  ASSERT_TRUE(std::getline(in, header));
  while (std::getline(in, line)) last = line;
  const auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
    return out;
  };
  const std::vector<std::string> names = split(header), cells = split(last);
  ASSERT_EQ(names.size(), cells.size());
  std::map<std::string, double> row;
  for (size_t i = 0; i < names.size(); ++i) row[names[i]] = std::stod(cells[i]);
  ASSERT_EQ(row.at("t_s"), s.time());
  UiState ui;
  ui.instructor = ui.show_truth = true;
  const ServicePanelModel m = BuildViewModel(s, nullptr, ui).service;
  EXPECT_NEAR(m.est.pol_loss_dB, row.at("pol_loss_est_dB"), 5e-5);
  EXPECT_NEAR(m.est.xpd_dB, row.at("xpd_est_dB"), 5e-5);
  EXPECT_NEAR(m.truth.pol_loss_dB, row.at("pol_loss_dB"), 5e-5);
  EXPECT_NEAR(m.truth.xpd_dB, row.at("xpd_dB"), 5e-5);
  EXPECT_NEAR(m.est.pol_error_deg, row.at("pol_error_est_deg"), 5e-6);
  EXPECT_NEAR(m.est.eirp_loss_dB, row.at("eirp_loss_est_dB"), 5e-6);
  // Not the 0 they were: a polarization error costs something and the XPD is finite.
  EXPECT_GT(m.est.pol_loss_dB, 0.0);
  EXPECT_GT(m.est.xpd_dB, 0.0);
  EXPECT_NEAR(m.est.xpd_dB, std::min(99.0, -20.0 * std::log10(std::abs(std::tan(m.est.pol_error_deg * std::numbers::pi / 180.0)))),
              1e-6);
  // And the screen shows them, the truth's beside the estimate's for the instructor.
  const std::string text = Render(s, ui, 200, 60);  // the Service column, with the truth's losses
  EXPECT_TRUE(Contains(text, fmt::format("XPD {:.1f} dB", m.est.xpd_dB))) << text;
  EXPECT_TRUE(Contains(text, fmt::format("truth {:.3f} dB  XPD {:.1f} dB", m.truth.pol_loss_dB, m.truth.xpd_dB)))
      << text;
}

TEST_F(ServiceViewTest, BeforeTheFirstFrameThereIsNothingToShow) {
  control::Session fresh{scripting::LoadScenarioFile(scripting::DefaultScenarioPath())};
  const ServicePanelModel m = BuildViewModel(fresh, nullptr, ui).service;
  EXPECT_FALSE(m.have_frame);
  EXPECT_TRUE(std::isnan(m.est.beam_error_km));
  Canvas c(kServicePanelWidth, 14);
  DrawService(c, {0, 0, kServicePanelWidth, 14}, m, false, GlyphsFor(true));
  EXPECT_TRUE(Contains(c.Text(), "no telemetry yet")) << c.Text();
}

TEST(ServiceLayoutTest, AColumnBesideTheChartsInTheWideLayoutNothingTakenInTheNarrowOne) {
  for (auto [w, h] : {std::pair{80, 24}, {100, 30}, {120, 40}, {129, 40}, {130, 40}, {149, 50}, {150, 40}, {200, 50},
                       {200, 60}}) {
    for (bool truth : {false, true}) {
      const Layout l = ComputeLayout(w, h, truth);
      // A column where the charts keep 40 columns beside it (always in the wide layout).
      const int charts_alone = w - l.attitude.right() - 1;
      if (!l.wide && charts_alone - kServicePanelWidth - 1 < kMinChartsBesideService) {
        EXPECT_TRUE(l.service.empty()) << w << "x" << h;  // a tab of the lower panel instead
        EXPECT_EQ(l.charts.right(), w);
        continue;
      }
      ASSERT_FALSE(l.service.empty()) << w << "x" << h;
      EXPECT_EQ(l.service.w, kServicePanelWidth);
      EXPECT_EQ(l.service.right(), w);
      EXPECT_EQ(l.service.y, l.charts.y);
      EXPECT_EQ(l.service.h, l.charts.h);
      EXPECT_EQ(l.charts.right() + 1, l.service.x);  // one blank column between
      EXPECT_GE(l.charts.w, l.wide ? 30 : kMinChartsBesideService) << w << "x" << h << " the charts keep room";
      EXPECT_GE(l.service.h, 12) << "every line of the default scenario's panel";
      for (const Rect& o : {l.header, l.attitude, l.schedule, l.history, l.log, l.procedure, l.status}) {
        const bool apart = o.right() <= l.service.x || l.service.right() <= o.x || o.bottom() <= l.service.y ||
                           l.service.bottom() <= o.y;
        EXPECT_TRUE(apart) << w << "x" << h;
      }
    }
  }
  // 80×24 and 100×30 are as they were without the panel; 132 columns (a VT100's wide mode)
  // have the column, with the truth columns on they do not.
  EXPECT_EQ(ComputeLayout(80, 24, false).charts.right(), 80);
  EXPECT_TRUE(ComputeLayout(100, 30, false).service.empty());
  EXPECT_FALSE(ComputeLayout(132, 40, false).service.empty());
  EXPECT_TRUE(ComputeLayout(132, 40, true).service.empty());
}

TEST_F(ServiceViewTest, At132ColumnsThePanelHasItsColumnAndLeavesTheTabs) {
  const std::string text = Render(session, ui, 132, 40);
  EXPECT_TRUE(Contains(text, "─ Service ─ from the estimate")) << text;
  EXPECT_TRUE(Contains(text, "History [Log] Procedure ─")) << text;  // no Service tab
  EXPECT_FALSE(Contains(text, "[Service]"));
  ui.focus = Panel::kService;  // focused in its column: the tab shows the log
  ui.lower_tab = Panel::kService;
  const std::string focused = Render(session, ui, 132, 40);
  EXPECT_TRUE(Contains(focused, "History [Log] Procedure ─")) << focused;
  EXPECT_TRUE(Contains(focused, "seoul_9m"));
}

TEST_F(ServiceViewTest, At200x50ThePanelShowsBeamPolarizationAndEveryStation) {
  Canvas c(1, 1);
  const std::string text = Render(session, ui, 200, 50, &c);
  const ServicePanelModel m = BuildViewModel(session, nullptr, ui).service;
  EXPECT_TRUE(Contains(text, "─ Service ─ from the estimate")) << text;
  EXPECT_TRUE(Contains(text, fmt::format("{:.1f} km", m.est.beam_error_km))) << text;
  EXPECT_TRUE(Contains(text, fmt::format("{:.3f} dB", m.est.eirp_loss_dB)));
  EXPECT_TRUE(Contains(text, fmt::format("{:+.3f}°", m.est.pol_error_deg)));
  EXPECT_TRUE(Contains(text, fmt::format("XPD {:.1f} dB", m.est.xpd_dB)));
  for (const ServiceStationRow& s : m.stations) {
    const std::string row = fmt::format("{:<9} {:<7} {:6.2f} {:5.2f} {:5.2f}", s.name, s.tracking, s.az_deg, s.el_deg, s.loss_dB);
    EXPECT_TRUE(Contains(text, row)) << row << "\n" << text;
  }
  EXPECT_TRUE(Contains(text, "sub-satellite point 116.00°E"));
  EXPECT_TRUE(Contains(text, "limits from 2d00:00:00")) << text;
  EXPECT_FALSE(Contains(text, "truth"));
  // The panel sits at the right of the top band.
  const auto [x, y] = Find(c, "Service");
  EXPECT_EQ(y, 2);
  EXPECT_GE(x, 200 - kServicePanelWidth);
  for (const std::string& l : Lines(text)) EXPECT_LE(Columns(l), 200);
}

TEST_F(ServiceViewTest, At80x24ItIsTheFourthLowerTab) {
  ui.lower_tab = Panel::kService;
  const std::string text = Render(session, ui, 80, 24);
  const std::vector<std::string> lines = Lines(text);
  ASSERT_EQ(lines.size(), 24u);
  for (const std::string& l : lines) EXPECT_LE(Columns(l), 80) << l;
  EXPECT_TRUE(Contains(text, "History Log Procedure [Service]")) << text;
  const ServicePanelModel m = BuildViewModel(session, nullptr, ui).service;
  EXPECT_TRUE(Contains(text, "beam " + fmt::format("{:.1f} km", m.est.beam_error_km))) << text;
  EXPECT_TRUE(Contains(text, "links " + fmt::format("{}/3", m.links_kept)));
  // Each station's line is whole at 80 columns: mode, look angles, loss against its limit, link.
  for (const ServiceStationRow& st : m.stations) {
    const auto line = std::find_if(lines.begin(), lines.end(), [&](const std::string& l) { return Contains(l, st.name); });
    ASSERT_NE(line, lines.end()) << st.name << "\n" << text;
    EXPECT_TRUE(Contains(*line, st.tracking));
    EXPECT_TRUE(Contains(*line, fmt::format("az {:6.2f} el {:5.2f}", st.az_deg, st.el_deg))) << *line;
    EXPECT_TRUE(Contains(*line, fmt::format("loss {:5.2f} dB / {:.1f}", st.loss_dB, st.loss_limit_dB))) << *line;
    const std::string end = st.link ? "link" : "LOST";
    EXPECT_EQ(line->substr(line->size() - end.size()), end) << *line;
  }
  // Everything else an operator needs is still there.
  EXPECT_TRUE(Contains(text, "YAW"));
  EXPECT_TRUE(Contains(text, "Schedule"));
  // The default tab is still the log; the panel is reached with Tab or 5.
  ui.lower_tab = Panel::kLog;
  EXPECT_TRUE(Contains(Render(session, ui, 80, 24), "History [Log] Procedure Service"));
}

TEST_F(ServiceViewTest, TruthBesideTheEstimateForTheInstructorAndAsciiWithoutUtf8) {
  ui.instructor = ui.show_truth = true;
  const std::string text = Render(session, ui, 200, 50);
  const ServicePanelModel m = BuildViewModel(session, nullptr, ui).service;
  EXPECT_TRUE(Contains(text, "─ Service ─ TRUTH (instructor)")) << text;
  EXPECT_TRUE(Contains(text, fmt::format("{:.1f} km", m.truth.beam_error_km)));
  EXPECT_TRUE(Contains(text, fmt::format("{:+.3f}°", m.truth.pol_error_deg)));
  ui.lower_tab = Panel::kService;
  EXPECT_TRUE(Contains(Render(session, ui, 100, 30), "truth  beam "));
  ui = {};
  ui.utf8 = false;
  ui.lower_tab = Panel::kService;
  for (auto [w, h] : {std::pair{80, 24}, {200, 50}}) {
    const std::string t = Render(session, ui, w, h);
    EXPECT_TRUE(std::all_of(t.begin(), t.end(), [](char ch) { return static_cast<unsigned char>(ch) < 0x80; })) << t;
    EXPECT_TRUE(Contains(t, "seoul_9m"));
  }
}

TEST(ServiceLimitTest, AValueBeyondItsLimitIsColouredAsTheAttitudeLimitsAre) {
  // Limits are watched from settle_s on (10 min here); an operator's tight EIRP limit raises
  // its alarm, and the panel shows the value in the alarm's colour; a lost link is red.
  control::Session s{scripting::LoadScenarioString(
      "return { extends = 'koreasat_i2', tolerances = { settle_s = 600 } }", "child.lua")};
  ASSERT_TRUE(control::ExecuteOperatorLine(s, "limit eirp_loss yellow 0.0000001", nullptr).ok);
  ASSERT_TRUE(s.AdvanceTo(3600.0).ok());
  UiState ui;
  const ServicePanelModel m = BuildViewModel(s, nullptr, ui).service;
  ASSERT_TRUE(m.watched);
  ASSERT_GT(m.est.eirp_loss_dB, 1e-7);
  EXPECT_EQ(m.eirp_limit.level, control::AlarmLevel::kYellow);
  EXPECT_EQ(m.beam_limit.level, control::AlarmLevel::kNone);
  EXPECT_NEAR(m.eirp_limit.yellow, 1e-7, 1e-15);
  Canvas c(1, 1);
  const std::string text = Render(s, ui, 200, 50, &c);
  const auto [x, y] = Find(c, fmt::format("{:.3f} dB", m.est.eirp_loss_dB));
  ASSERT_GE(x, 0) << text;
  EXPECT_EQ(c.at(x, y).style, Style::kCaution);  // yellow as the alarm board draws yellow (issue 28)
  const auto [bx, by] = Find(c, fmt::format("{:.1f} km", m.est.beam_error_km));
  ASSERT_GE(bx, 0);
  EXPECT_EQ(c.at(bx, by).style, Style::kNormal);
  // The fixed 1.2-m dish loses the satellite for most of the day: its mark is red when lost.
  for (const ServiceStationRow& st : m.stations) {
    const auto [sx, sy] = Find(c, st.name);
    ASSERT_GE(sx, 0);
    const std::string row = c.RowText(sy);
    const int mark_x = Columns(row) - 1;
    EXPECT_EQ(c.at(mark_x, sy).style, st.link ? Style::kGood : Style::kAlarm) << row;
    EXPECT_EQ(c.at(mark_x, sy).ch, st.link ? U'✓' : U'✗') << row;
  }
}

TEST_F(ServiceViewTest, TheRecordHasEveryNumber) {
  ui.focus = Panel::kService;
  const ServicePanelModel m = BuildViewModel(session, nullptr, ui).service;
  const std::string r = ServiceRecordText(m);
  EXPECT_TRUE(Contains(r, fmt::format("beam error {:.3f} km", m.est.beam_error_km))) << r;
  EXPECT_TRUE(Contains(r, fmt::format("range {:.1f} km", m.stations[0].range_km))) << r;
  EXPECT_TRUE(Contains(r, "seoul_9m: program tracking, 9.00 m at 12.00 GHz")) << r;
  EXPECT_TRUE(Contains(r, "limits (watched from 2d00:00:00)")) << r;
  EXPECT_FALSE(Contains(r, "truth"));
}

}  // namespace
}  // namespace tiltops::console
