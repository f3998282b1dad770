// Facts about the replay a console session prints (issue 29, console/replay_line.hpp): run as
// printed, headless, it gives the same session, the instructor's live faults included: the
// same telemetry.csv byte for byte, the same minute telemetry in the journal (the check a
// rewind makes, scripting::CheckReplay) and the same inputs, instructor lines, faults and fault
// events. The replay the console printed before (the operator's lines alone) does not.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "console/console_controller.hpp"
#include "console/keys.hpp"
#include "console/replay_line.hpp"
#include "persistence/journal_reader.hpp"
#include "scratch_dir.hpp"
#include "scripting/branch_point.hpp"
#include "util/child_process.hpp"

namespace tiltops::console {
namespace {

namespace fs = std::filesystem;

fs::path Dir(const std::string& name) {
  const fs::path d = tiltops::testing::ProcessScratch("tiltops-replay-test") / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

void Type(ConsoleController& c, const std::string& text) {
  for (const char ch : text) c.HandleKey(ch == '\n' ? key::kEnter : static_cast<unsigned char>(ch));
}

std::vector<std::string> Lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::string Query(const fs::path& db, const std::string& sql) {
  std::ostringstream out;
  persistence::QueryJournal(db.string(), sql, out);
  return out.str();
}

util::ChildResult RunTiltops(std::vector<std::string> args, const fs::path& out) {
  args[0] = TILTOPS_BINARY;
  args.insert(args.end(), {"--out", out.string(), "--quiet"});
  return util::RunCaptured(args);
}

TEST(ConsoleReplay, ThePrintedReplayGivesTheWholeSessionTheInstructorsFaultsIncluded) {
  const fs::path dir = Dir("session");
  ConsoleOptions o;
  o.scenario_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";
  o.no_procedure = true;
  o.instructor = true;
  o.out_dir = dir.string();
  ConsoleController c(o);
  c.AdvanceTo(1200.0);
  Type(c, ":pitch bias 0.02\n");
  c.AdvanceTo(1800.0);
  // At one instant, the instructor's fault before the operator's line: their order counts.
  Type(c, ":fault earth_sensor bias roll 0.1\n:hold pivot\n");
  c.AdvanceTo(2400.0);
  Type(c, ":fault pivot stuck for 20m\n");
  c.AdvanceTo(3000.0);
  Type(c, ":fault clear 1\n:release pivot\n");
  c.AdvanceTo(3900.5);
  ASSERT_EQ(c.session().instructor_inputs().size(), 3u) << c.message();
  ASSERT_EQ(c.session().operator_inputs().size(), 3u);
  c.Finish(1.0);

  const std::vector<std::string> args = ReplayArguments(c.options(), c.session());
  const std::string printed = ShellLine(args);
  EXPECT_EQ(printed, "tiltops run --scenario " + o.scenario_path + " --seed " +
                         std::to_string(c.session().scenario().seed) + " --instructor --inputs " + dir.string() +
                         "/inputs.txt --duration 3900.501");
  const std::vector<std::string> inputs = Lines(dir / "inputs.txt");
  const std::vector<std::string> lines(inputs.end() - 6, inputs.end());
  EXPECT_EQ(lines, (std::vector<std::string>{"1200 operator pitch bias 0.02", "1800 instructor fault earth_sensor bias roll 0.1",
                                             "1800 operator hold pivot", "2400 instructor fault pivot stuck for 20m",
                                             "3000 instructor fault clear 1", "3000 operator release pivot"}));

  const fs::path replay = Dir("replay");
  const util::ChildResult r = RunTiltops(args, replay);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> a = Lines(dir / "telemetry.csv"), b = Lines(replay / "telemetry.csv");
  ASSERT_GT(a.size(), 1900u);
  ASSERT_GE(b.size(), a.size()) << "the replay is not shorter than the session";
  EXPECT_EQ(std::vector<std::string>(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(a.size())), a)
      << "telemetry.csv byte-identical";

  scripting::BranchPoint whole;
  whole.parent = scripting::ReadParentRun(dir.string(), "replay test");
  whole.t_s = c.session().time() + 1.0;
  EXPECT_EQ(scripting::CheckReplay(whole, (replay / "session.db").string()), "") << "the journal's minute telemetry";
  for (const char* sql : {"SELECT t_s, line FROM inputs ORDER BY seq", "SELECT * FROM instructor_inputs ORDER BY seq",
                          "SELECT * FROM faults ORDER BY id", "SELECT * FROM fault_events ORDER BY seq"}) {
    const std::string console_rows = Query(dir / "session.db", sql);
    EXPECT_GT(console_rows.size(), 40u) << sql;
    EXPECT_EQ(Query(replay / "session.db", sql), console_rows) << sql;
  }
  EXPECT_EQ(Lines(replay / "inputs.txt"), inputs) << "the replay's inputs.txt is the session's";

  // The replay printed before issue 29 (the operator's lines alone) is another session.
  const fs::path old = Dir("operator-only");
  const util::ChildResult r_old = RunTiltops({"tiltops", "run", "--scenario", o.scenario_path, "--operator",
                                       (dir / "operator.txt").string(), "--duration", "3900.501"},
                                      old);
  ASSERT_EQ(r_old.exit_code, 0) << r_old.output;
  EXPECT_NE(Lines(old / "telemetry.csv"), b);
}

TEST(ConsoleReplay, ShellLineQuotesWhatAShellWouldSplitOrExpand) {
  EXPECT_EQ(ShellLine({"tiltops", "run", "a b.lua", "it's", "$HOME", "x;y", "plain/path-1.2_x:y=z"}),
            "tiltops run 'a b.lua' 'it'\\''s' '$HOME' 'x;y' plain/path-1.2_x:y=z");
  EXPECT_EQ(ShellLine({"tiltops", ""}), "tiltops ''");
  EXPECT_DOUBLE_EQ(ReplayDuration(3600.0), 3600.001);
}

}  // namespace
}  // namespace tiltops::console
