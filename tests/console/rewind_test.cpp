// Facts about rewind in the console (console/console_rewind.cpp), driven without a terminal:
// a console session rewound to a time (the `rewind` word, or --from/--at) and continued with
// different inputs is a new run whose telemetry up to the branch time is the parent's, byte
// for byte; a mark is a point to come back to; a procedure's prompt answered before the branch
// is answered again by the replay, and one open at the branch point is the operator's again;
// a bad rewind leaves the session as it was; the instructor's live faults are replayed in
// their place among the operator's inputs. Ctrl-R on the : line searches its history,
// which after a rewind holds the parent's lines.
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "console/console_controller.hpp"
#include "console/keys.hpp"
#include "scripting/branch_point.hpp"
#include "sim/faults.hpp"
#include "scratch_dir.hpp"

namespace tiltops::console {
namespace {

namespace fs = std::filesystem;

bool Contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

fs::path TempDir(const std::string& name) {
  const fs::path d = tiltops::testing::ProcessScratch("tiltops-rewind-test") / name;
  fs::remove_all(d);
  for (int n = 1; n < 4; ++n) fs::remove_all(d.string() + "-b" + std::to_string(n));
  fs::create_directories(d.parent_path());
  return d;
}

ConsoleOptions Options(const fs::path& out, const std::string& procedure = {}) {
  ConsoleOptions o;
  o.scenario_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";
  o.no_procedure = procedure.empty();
  o.procedure_path = procedure;
  o.out_dir = out.string();
  return o;
}

void Type(ConsoleController& c, const std::string& text) {
  for (const char ch : text) c.HandleKey(ch == '\n' ? key::kEnter : static_cast<unsigned char>(ch));
}

// telemetry.csv's header and rows with t <= cut (or t > cut).
std::vector<std::string> Rows(const fs::path& csv, double cut, bool after) {
  std::ifstream in(csv);
  std::vector<std::string> rows;
  std::string line;
  for (bool header = true; std::getline(in, line); header = false) {
    if (header) {
      rows.push_back(line);
      continue;
    }
    const double t = std::stod(line.substr(0, line.find(',')));
    if (after ? t > cut : t <= cut) rows.push_back(line);
  }
  return rows;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ConsoleRewind, ARewoundSessionHasTheParentsTelemetryUpToTheBranchThenItsOwn) {
  const fs::path dir = TempDir("session");
  ConsoleController c(Options(dir));
  c.AdvanceTo(1200.0);
  Type(c, ":pitch bias 0.02\n");
  c.AdvanceTo(2400.0);
  Type(c, ":mark before-node\n");
  EXPECT_TRUE(Contains(c.message(), "mark before-node at 00:40:00")) << c.message();
  c.AdvanceTo(4200.0);
  Type(c, ":pitch bias -0.03\n");
  c.AdvanceTo(7200.0);

  Type(c, ":rewind 01:00:00\n");
  const std::string b1 = dir.string() + "-b1";
  ASSERT_EQ(c.options().out_dir, b1) << c.message();
  EXPECT_DOUBLE_EQ(c.session().time(), 3600.0);
  EXPECT_FALSE(c.running()) << "handed over paused at the branch point";
  EXPECT_TRUE(Contains(c.message(), "rewound to 01:00:00")) << c.message();
  ASSERT_EQ(c.session().operator_inputs().size(), 2u) << "the bias and the mark, replayed";
  // The parent's run folder is complete, and says where the session went on.
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_TRUE(Contains(Slurp(dir / "events.csv"), "the session goes on in " + b1));

  // Other inputs from here: a bias at 1 h 10 min of another sign.
  c.AdvanceTo(4200.0);
  Type(c, ":pitch bias 0.05\n");
  c.AdvanceTo(7200.0);
  c.Finish(1.0);

  const std::vector<std::string> parent = Rows(dir / "telemetry.csv", 3600.0, false);
  ASSERT_GT(parent.size(), 1000u);
  EXPECT_EQ(Rows(b1 + "/telemetry.csv", 3600.0, false), parent) << "byte-identical up to the branch";
  const std::vector<std::string> parent_after = Rows(dir / "telemetry.csv", 4200.0, true);
  const std::vector<std::string> branch_after = Rows(b1 + "/telemetry.csv", 4200.0, true);
  ASSERT_EQ(branch_after.size(), parent_after.size());
  EXPECT_NE(branch_after, parent_after);
  const nlohmann::json summary = nlohmann::json::parse(Slurp(b1 + "/summary.json"));
  EXPECT_EQ(summary["branch"]["parent"], dir.string());
  EXPECT_DOUBLE_EQ(summary["branch"]["t_s"].get<double>(), 3600.0);

  // The branch's mark (replayed) is a point to come back to: a branch of the branch.
  Type(c, ":rewind before-node\n");
  ASSERT_EQ(c.options().out_dir, b1 + "-b1") << c.message();
  EXPECT_DOUBLE_EQ(c.session().time(), 2400.0);
  c.Finish(1.0);
  EXPECT_EQ(Rows(b1 + "-b1/telemetry.csv", 2400.0, false), Rows(dir / "telemetry.csv", 2400.0, false));
}

TEST(ConsoleRewind, TheInstructorsLiveFaultsAreReplayedInTheirPlace) {
  const fs::path dir = TempDir("live");
  ConsoleOptions o = Options(dir);
  o.instructor = true;
  ConsoleController c(o);
  c.AdvanceTo(1200.0);
  Type(c, ":fault earth_sensor bias roll 0.1\n");
  ASSERT_EQ(c.session().faults().size(), 1u) << c.message();
  Type(c, ":pitch bias 0.02\n");
  c.AdvanceTo(1800.0);
  Type(c, ":mark biased\n:fault pivot stuck for 2h\n");
  c.AdvanceTo(2400.0);
  Type(c, ":fault clear 1\n");
  c.AdvanceTo(3600.0);
  ASSERT_EQ(c.session().instructor_inputs().size(), 3u);

  // To a time: both faults and the clear, in their place; the telemetry is the parent's.
  Type(c, ":rewind 00:50:00\n");
  const std::string b1 = dir.string() + "-b1";
  ASSERT_EQ(c.options().out_dir, b1) << c.message();
  EXPECT_TRUE(Contains(c.message(), "2 input(s) replayed, 3 instructor line(s)")) << c.message();
  ASSERT_EQ(c.session().faults().size(), 2u);
  EXPECT_TRUE(c.session().faults()[0].cleared);
  EXPECT_EQ(c.session().faults()[1].kind, sim::FaultKind::kPivotStuck);
  for (const control::Event& e : c.session().events().retained()) {
    EXPECT_FALSE(Contains(e.text, "diverged")) << e.text;
    EXPECT_FALSE(Contains(e.text, "fault")) << "the operator's log shows: " << e.text;
  }
  c.AdvanceTo(3600.0);
  c.Finish(1.0);
  EXPECT_EQ(Rows(b1 + "/telemetry.csv", 3000.0, false), Rows(dir / "telemetry.csv", 3000.0, false));
  EXPECT_EQ(Rows(b1 + "/telemetry.csv", 3600.0, false), Rows(dir / "telemetry.csv", 3600.0, false))
      << "no other input after the branch: the same run";

  // To the mark: the bias (entered before it) is on, the stuck pivot (entered after) is not.
  Type(c, ":rewind biased\n");
  ASSERT_EQ(c.options().out_dir, b1 + "-b1") << c.message();
  ASSERT_EQ(c.session().faults().size(), 1u);
  EXPECT_EQ(c.session().faults()[0].kind, sim::FaultKind::kEarthSensorBias);
  EXPECT_FALSE(c.session().faults()[0].cleared);
  c.Finish(1.0);
  EXPECT_EQ(Rows(b1 + "-b1/telemetry.csv", 1800.0, false), Rows(dir / "telemetry.csv", 1800.0, false));
}

TEST(ConsoleRewind, ABadRewindLeavesTheSessionAsItWas) {
  const fs::path dir = TempDir("bad");
  ConsoleController c(Options(dir));
  c.AdvanceTo(600.0);
  for (const char* bad : {"rewind 02:00:00", "rewind 1x", "rewind nowhere", "rewind"}) {
    Type(c, std::string(":") + bad + "\n");
    EXPECT_EQ(c.options().out_dir, dir.string()) << bad;
    EXPECT_TRUE(c.message_error()) << bad << ": " << c.message();
    EXPECT_DOUBLE_EQ(c.session().time(), 600.0);
  }
  Type(c, ":rewind 02:00:00\n");
  EXPECT_TRUE(Contains(c.message(), "beyond the end of that run (00:10:00")) << c.message();
  Type(c, ":rewind nowhere\n");
  EXPECT_TRUE(Contains(c.message(), "it has no marks")) << c.message();
  ConsoleOptions no_folder = Options(dir);
  no_folder.out_dir.clear();
  ConsoleController d(no_folder);
  Type(d, ":rewind 0\n");
  EXPECT_TRUE(Contains(d.message(), "needs the session's journal")) << d.message();
}

TEST(ConsoleRewind, FromAtReplaysAProceduresAnswerAndGivesBackAPromptOpenAtTheBranch) {
  const std::string proc = std::string(TILTOPS_SOURCE_DIR) + "/tests/console/prompt_trim.lua";
  const fs::path dir = TempDir("prompt");
  {
    ConsoleController c(Options(dir, proc));
    c.AdvanceTo(600.0);
    ASSERT_EQ(c.dialog(), ConsoleController::DialogKind::kPrompt);
    c.HandleKey(key::kEnter);  // the default, 0.05
    c.AdvanceTo(2 * 3600.0);
    c.Finish(1.0);
  }
  // After the answer: replayed, the trim is the parent's.
  ConsoleOptions after = Options(TempDir("prompt-after"), proc);
  after.branch = std::make_shared<scripting::BranchPoint>(scripting::PlanBranch(dir.string(), "00:30:00"));
  {
    ConsoleController c(after);
    EXPECT_EQ(c.dialog(), ConsoleController::DialogKind::kNone) << "answered in the replay";
    c.AdvanceTo(2 * 3600.0);
    c.Finish(1.0);
  }
  EXPECT_EQ(Slurp(after.out_dir + "/telemetry.csv"), Slurp(dir / "telemetry.csv"));
  // Before it: the question is the operator's again, and another answer makes another run.
  ConsoleOptions before = Options(TempDir("prompt-before"), proc);
  before.branch = std::make_shared<scripting::BranchPoint>(scripting::PlanBranch(dir.string(), "00:05:00"));
  {
    ConsoleController c(before);
    c.Tick(ConsoleController::Clock::now());
    ASSERT_EQ(c.dialog(), ConsoleController::DialogKind::kPrompt);
    c.HandleKey(key::kTab);  // -0.05
    c.HandleKey(key::kEnter);
    c.AdvanceTo(2 * 3600.0);
    c.Finish(1.0);
  }
  EXPECT_EQ(Rows(before.out_dir + "/telemetry.csv", 300.0, false), Rows(dir / "telemetry.csv", 300.0, false));
  EXPECT_NE(Rows(before.out_dir + "/telemetry.csv", 3600.0, true), Rows(dir / "telemetry.csv", 3600.0, true));
}

// Issue 29: `--procedure` with `--from` starts that procedure at the branch point beside
// the parent's, as the operator line `proc run PATH` (recorded: the branch's replay starts
// it again); the replay before it is the parent's.
TEST(ConsoleRewind, AProcedureGivenWithFromStartsBesideTheParentsAtTheBranchPoint) {
  const std::string plan = std::string(TILTOPS_SOURCE_DIR) + "/procedures/daily_plan.lua";
  const std::string trim = std::string(TILTOPS_SOURCE_DIR) + "/procedures/pivot_trim.lua";
  const fs::path dir = TempDir("beside");
  {
    ConsoleController c(Options(dir, plan));
    c.AdvanceTo(2 * 3600.0);
    c.Finish(1.0);
  }
  ConsoleOptions o = Options(TempDir("beside-b"), plan);
  o.branch = std::make_shared<scripting::BranchPoint>(scripting::PlanBranch(dir.string(), "01:00:00"));
  o.branch_procedure = trim;
  {
    ConsoleController c(o);
    std::vector<std::string> names;
    for (const scripting::ProcedureView& v : c.engine()->Views()) names.push_back(v.name);
    ASSERT_EQ(names.size(), 2u) << "the parent's plan and the one given";
    EXPECT_EQ(names[0], "daily_plan");
    EXPECT_EQ(names[1], "pivot_trim");
    const auto& inputs = c.session().operator_inputs();
    ASSERT_FALSE(inputs.empty());
    EXPECT_EQ(inputs.back().first, 3600.0);
    EXPECT_EQ(inputs.back().second, "proc run " + trim);
    c.AdvanceTo(1.5 * 3600.0);
    c.Finish(1.0);
  }
  EXPECT_EQ(Rows(o.out_dir + "/telemetry.csv", 3600.0, false), Rows(dir / "telemetry.csv", 3600.0, false));
}

TEST(ConsoleRewind, CtrlRFindsTheParentsLinesAfterARewind) {
  const fs::path dir = TempDir("ctrl-r");
  ConsoleController c(Options(dir));
  c.AdvanceTo(600.0);
  Type(c, ":pitch bias 0.01\n:hold pivot\n:release pivot\n");
  c.AdvanceTo(1200.0);
  Type(c, ":rewind 00:15:00\n");
  ASSERT_EQ(c.options().out_dir, dir.string() + "-b1") << c.message();
  c.HandleKey(key::Ctrl('r'));
  ASSERT_TRUE(c.line().open());
  ASSERT_TRUE(c.line().reverse_search().active());
  Type(c, "bias");
  EXPECT_EQ(c.line().reverse_search().shown(), "pitch bias 0.01");
  c.HandleKey(key::kEnter);  // taken onto the line, not sent
  EXPECT_FALSE(c.line().reverse_search().active());
  EXPECT_EQ(c.line().text(), "pitch bias 0.01");
  EXPECT_EQ(c.session().operator_inputs().size(), 3u);
  c.HandleKey(key::kEnter);  // sent
  EXPECT_EQ(c.session().operator_inputs().size(), 4u);
}

}  // namespace
}  // namespace tiltops::console
