// Issue 29 in the console (console/procedure_offer.cpp, console_input.cpp), driven without a
// terminal: `:proc run NAME` starts a procedure beside the daily plan and `:proc list` names
// both (through the one operator language, recorded for the replay); the Procedure panel
// lists every procedure; Enter on an alarm that suggests a procedure, in the Log panel or
// the Limits view, asks "start NAME? y/n" and y starts it.
#include "console/console_controller.hpp"

#include <gtest/gtest.h>

#include <string>

#include "console/keys.hpp"
#include "console_driver.hpp"

namespace tiltops::console {
namespace {

using testing_driver::Contains;
using testing_driver::Options;
using testing_driver::Type;

std::string Screen(ConsoleController& c) { return testing_driver::Screen(c, 120, 40); }

bool Started(const ConsoleController& c, const std::string& name) {
  for (const scripting::ProcedureView& v : c.engine()->Views()) {
    if (v.name == name) return true;
  }
  return false;
}

TEST(ConsoleLiveProcedures, ProcRunStartsOneBesideThePlanAndProcListNamesBoth) {
  ConsoleController c(Options(true));
  c.AdvanceTo(600.0);
  Type(c, ":proc run pivot_anomaly\n");
  ASSERT_FALSE(c.message_error()) << c.message();
  EXPECT_TRUE(Contains(c.message(), "procedure pivot_anomaly started")) << c.message();
  ASSERT_TRUE(Started(c, "pivot_anomaly"));
  EXPECT_TRUE(c.engine()->active()) << "the daily plan runs on";
  Type(c, ":proc list\n");
  EXPECT_TRUE(Contains(c.message(), "daily_plan: ")) << c.message();
  EXPECT_TRUE(Contains(c.message(), "pivot_anomaly: ")) << c.message();
  ASSERT_GE(c.session().operator_inputs().size(), 2u);
  EXPECT_EQ(c.session().operator_inputs()[0].second, "proc run pivot_anomaly") << "recorded: the replay starts it too";
  c.HandleKey('4');  // the Procedure panel: one row per procedure
  const std::string screen = Screen(c);
  EXPECT_TRUE(Contains(screen, "daily_plan: ")) << screen;
  EXPECT_TRUE(Contains(screen, "pivot_anomaly: ")) << screen;
  Type(c, ":proc run pivot_anomaly\n");
  EXPECT_TRUE(c.message_error());
  EXPECT_TRUE(Contains(c.message(), "already")) << c.message();
}

TEST(ConsoleLiveProcedures, TheHeaderAndPanelSayFinishedWithFailedChecks) {
  ConsoleOptions o = Options(false);
  o.no_procedure = false;
  o.procedure_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/tests/check_fails.lua";
  ConsoleController c(o);
  c.AdvanceTo(60.0);
  c.HandleKey('4');
  const std::string screen = Screen(c);
  EXPECT_TRUE(Contains(screen, "proc check_fails: finished, 1 check(s) failed")) << screen;
  EXPECT_TRUE(Contains(screen, "check_fails: finished, 1 check(s) failed, checks 2 passed 1 failed")) << screen;
}

// An ekf_divergence alarm (a NIS limit set below any NIS) suggests sensor_intrusion.
void RaiseSuggestingAlarm(ConsoleController& c) {
  c.AdvanceTo(300.0);
  Type(c, ":limit nis yellow 0.001\n");
  ASSERT_FALSE(c.message_error()) << c.message();
  c.AdvanceTo(900.0);
  bool raised = false;
  for (const control::Alarm& a : c.session().alarms()) raised = raised || a.procedure == "sensor_intrusion";
  ASSERT_TRUE(raised) << "no alarm suggesting sensor_intrusion";
}

TEST(ConsoleLiveProcedures, EnterOnAnAlarmInTheLogOffersItsProcedure) {
  ConsoleController c(Options(false));
  RaiseSuggestingAlarm(c);
  Type(c, "/procedure sensor_intrusion\n");  // the alarm's row becomes the selected one
  Screen(c);
  c.HandleKey(key::kEnter);
  ASSERT_EQ(c.dialog(), ConsoleController::DialogKind::kOfferProcedure) << c.message();
  EXPECT_TRUE(Contains(c.dialog_model().text, "start sensor_intrusion? y/n")) << c.dialog_model().text;
  c.HandleKey('n');
  EXPECT_FALSE(Started(c, "sensor_intrusion")) << "answered no: nothing starts";
  c.HandleKey(key::kEnter);
  ASSERT_EQ(c.dialog(), ConsoleController::DialogKind::kOfferProcedure);
  c.HandleKey('y');
  EXPECT_TRUE(Started(c, "sensor_intrusion")) << c.message();
  EXPECT_EQ(c.session().operator_inputs().back().second, "proc run sensor_intrusion");
}

TEST(ConsoleLiveProcedures, EnterOnAnAlarmInTheLimitsViewOffersItsProcedure) {
  ConsoleController c(Options(false));
  RaiseSuggestingAlarm(c);
  Type(c, ":limit nis\n");  // the Limits view on the nis row
  ASSERT_TRUE(c.limits_open());
  Screen(c);
  c.HandleKey(key::kEnter);
  ASSERT_EQ(c.dialog(), ConsoleController::DialogKind::kOfferProcedure) << c.message();
  EXPECT_TRUE(Contains(c.dialog_model().text, "start sensor_intrusion? y/n"));
  c.HandleKey('y');
  EXPECT_TRUE(Started(c, "sensor_intrusion")) << c.message();
}

}  // namespace
}  // namespace tiltops::console
