// A scrolled schedule stays where the operator left it (issue 28, "reading back"): as the
// commands above its first row execute and leave the schedule, the rows shown stay the same
// commands, as the log and the history do, until Home goes back to the next command.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>

#include "console/canvas.hpp"
#include "console/console_controller.hpp"
#include "console/keys.hpp"

namespace tiltops::console {
namespace {

// The id of the first command row the Schedule panel shows.
int TopScheduleId(ConsoleController& c) {
  Canvas canvas(100, 30);
  c.Render(canvas);
  std::istringstream text(canvas.Text());
  std::string line;
  bool in_schedule = false;
  const std::regex row(R"(#(\d+)\s+pivot_pair)");
  while (std::getline(text, line)) {
    if (line.find("Schedule") != std::string::npos && line.find("─") != std::string::npos) {
      in_schedule = true;
      continue;
    }
    std::smatch m;
    if (in_schedule && std::regex_search(line, m, row)) return std::stoi(m[1]);
  }
  ADD_FAILURE() << "no schedule row in\n" << canvas.Text();
  return 0;
}

TEST(ScheduleScroll, AScrolledScheduleStaysOnItsCommandsUntilHome) {
  ConsoleOptions o;
  o.scenario_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";
  o.procedure_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/daily_plan.lua";
  ConsoleController c(o);
  c.AdvanceTo(600.0);  // the day's pivot pairs are planned, one every 30 min
  const int next = TopScheduleId(c);
  ASSERT_GT(next, 0);
  for (int k = 0; k < 4; ++k) c.HandleKey(key::kDown);
  const int left_at = TopScheduleId(c);
  ASSERT_GT(left_at, next) << "scrolled down past the next command";

  const auto scroll = [&c] { return c.ui().scroll[static_cast<size_t>(Panel::kSchedule)]; };
  const int scrolled = scroll();
  c.AdvanceTo(600.0 + 1.2 * 3600.0);  // two pairs execute and leave the schedule
  EXPECT_EQ(TopScheduleId(c), left_at) << "the view stays on the rows it was left at";
  EXPECT_LT(scroll(), scrolled) << "it moved up by the rows that left";
  c.AdvanceTo(600.0 + 1.6 * 3600.0);  // and a third
  EXPECT_EQ(TopScheduleId(c), left_at);

  c.HandleKey(key::kHome);  // back to following the next command (End goes to the last row)
  EXPECT_EQ(scroll(), 0);
  const int now_next = TopScheduleId(c);
  EXPECT_GT(now_next, next);
  EXPECT_LE(now_next, left_at);
}

}  // namespace
}  // namespace tiltops::console
