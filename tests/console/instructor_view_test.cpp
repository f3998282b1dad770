// The Instructor panel and the instructor's `:fault` lines (issue 11): shown and accepted
// only in instructor mode; a fault never reaches the operator's log.
#include "console/instructor_view.hpp"

#include <gtest/gtest.h>

#include <string>

#include "console/chart_view.hpp"
#include "console/console_controller.hpp"
#include "console/keys.hpp"
#include "console/layout.hpp"
#include "console/screen_view.hpp"
#include "console/view_model.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"

namespace tiltops::console {
namespace {

bool Contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

sim::Scenario WithFaults() {
  sim::Scenario s = scripting::LoadScenarioFile(std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua");
  sim::FaultSpec stuck;
  stuck.kind = sim::FaultKind::kPivotStuck;
  stuck.at_s = 600.0;
  stuck.duration_s = 7200.0;
  sim::FaultSpec gap;
  gap.kind = sim::FaultKind::kTelemetryGap;
  gap.at_s = 86400.0;
  s.faults = {stuck, gap};
  return s;
}

std::string Screen(const control::Session& s, const UiState& ui, int w, int h) {
  const Layout layout = ComputeLayout(w, h, ui.instructor && ui.show_truth, ui.instructor && ui.show_instructor);
  BuildOptions o;
  o.chart_columns = ChartDataColumns(layout.charts, ui.utf8);
  Canvas c(w, h);
  DrawScreen(c, layout, BuildViewModel(s, nullptr, ui, o), ui, {});
  return c.Text();
}

TEST(InstructorView, ModelHasTruthBesideTheGroundAndTheFaultsActiveFirst) {
  control::Session s(WithFaults());
  ASSERT_TRUE(s.AdvanceTo(1200.0).ok());
  const InstructorModel m = BuildInstructorModel(s);
  ASSERT_EQ(m.rows.size(), 4u);
  EXPECT_EQ(m.rows[0].name, "roll");
  EXPECT_DOUBLE_EQ(m.rows[0].truth, deg(s.truth().state()(sim::kRoll)));
  EXPECT_DOUBLE_EQ(m.rows[0].est, deg(s.ekf().x()(sim::kRoll)));
  EXPECT_DOUBLE_EQ(m.rows[3].est, (*s.latest())[control::kChPivot]);
  ASSERT_EQ(m.faults.size(), 2u);
  EXPECT_EQ(m.faults[0].state, "ACTIVE");
  EXPECT_EQ(m.faults[0].text, "pivot_stuck");
  EXPECT_EQ(m.faults[0].window, "00:10:00-02:10:00");
  EXPECT_EQ(m.faults[1].state, "scheduled");
  EXPECT_EQ(m.faults[1].window, "1d00:00:00-open");
}

TEST(InstructorView, PanelOnlyInInstructorMode) {
  control::Session s(WithFaults());
  ASSERT_TRUE(s.AdvanceTo(1200.0).ok());
  UiState ui;
  for (auto [w, h] : {std::pair{80, 24}, {100, 30}, {200, 50}}) {
    ui.instructor = false;
    const std::string op = Screen(s, ui, w, h);
    EXPECT_FALSE(Contains(op, "Instructor")) << op;
    EXPECT_FALSE(Contains(op, "pivot_stuck")) << op;
    ui.instructor = true;
    const std::string in = Screen(s, ui, w, h);
    EXPECT_TRUE(Contains(in, "Instructor")) << in;
    EXPECT_TRUE(Contains(in, "ACTIVE")) << in;
    if (w >= 150) {
      EXPECT_TRUE(Contains(in, "last 3 h")) << "wide: the charts keep their left part\n" << in;
    }
    ui.show_instructor = false;
    EXPECT_FALSE(Contains(Screen(s, ui, w, h), "Instructor"));
    ui.show_instructor = true;
  }
}

TEST(LayoutTest, InstructorPanelInsideTheScreenBesideOrInPlaceOfTheCharts) {
  for (auto [w, h] : {std::pair{80, 24}, {100, 30}, {149, 50}, {150, 40}, {200, 60}}) {
    const Layout l = ComputeLayout(w, h, false, true);
    EXPECT_FALSE(l.instructor.empty());
    EXPECT_LE(l.instructor.right(), w);
    EXPECT_EQ(l.instructor.y, l.attitude.y);
    EXPECT_GE(l.instructor.x, l.attitude.right());
    if (!l.charts.empty()) {
      EXPECT_LE(l.charts.right(), l.instructor.x);
    }
    EXPECT_TRUE(ComputeLayout(w, h, false, false).instructor.empty());
  }
}

ConsoleOptions Options(bool instructor) {
  ConsoleOptions o;
  o.scenario_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";
  o.no_procedure = true;
  o.instructor = instructor;
  return o;
}

void Type(ConsoleController& c, const std::string& text) {
  for (const char ch : text) c.HandleKey(ch == '\n' ? key::kEnter : static_cast<unsigned char>(ch));
}

TEST(InstructorLine, RefusedToAnOperator) {
  ConsoleController c(Options(false));
  Type(c, ":fault pivot stuck for 2h\n");
  EXPECT_TRUE(c.session().faults().empty());
  EXPECT_TRUE(Contains(c.message(), "instructor")) << c.message();
}

TEST(InstructorLine, InjectsListsAndClearsOutOfTheOperatorsLog) {
  ConsoleController c(Options(true));
  Type(c, ":fault earth_sensor bias roll 0.1\n");
  ASSERT_EQ(c.session().faults().size(), 1u) << c.message();
  EXPECT_EQ(c.session().faults()[0].kind, sim::FaultKind::kEarthSensorBias);
  EXPECT_TRUE(c.session().faults()[0].active);
  Type(c, ":fault pivot stuck for 2h\n");
  ASSERT_EQ(c.session().faults().size(), 2u) << c.message();
  EXPECT_EQ(c.session().faults()[1].end - c.session().faults()[1].start, 7200.0);
  Type(c, ":fault list\n");
  EXPECT_TRUE(Contains(c.message(), "#2 pivot_stuck")) << c.message();
  Type(c, ":fault clear 1\n");
  EXPECT_TRUE(c.session().faults()[0].cleared) << c.message();
  Type(c, ":fault clear 7\n");
  Type(c, ":fault pivot wobble\n");
  EXPECT_EQ(c.session().faults().size(), 2u);
  for (const control::Event& e : c.session().events().retained()) {
    EXPECT_FALSE(Contains(e.text, "fault")) << "the operator's log shows: " << e.text;
  }
  EXPECT_TRUE(c.session().operator_inputs().empty()) << "fault lines are not operator inputs";
}

}  // namespace
}  // namespace tiltops::console
