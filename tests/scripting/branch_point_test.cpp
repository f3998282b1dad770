// Facts about rewind and branch (scripting/branch_point.cpp, the headless branch of
// scripting/headless_run.cpp): a branch point is planned from the parent's journal alone;
// what cannot be replayed faithfully is refused with the option, the value and the reason; a
// headless branch continued with other inputs has the parent's telemetry, byte for byte, up
// to the branch time and its own after it; the branch names its parent in session.db and
// summary.json.
#include "scripting/branch_point.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "persistence/journal.hpp"
#include "scripting/headless_run.hpp"
#include "scratch_dir.hpp"

namespace tiltops::scripting {
namespace {

namespace fs = std::filesystem;

const std::string kScenario = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";

fs::path TempDir(const std::string& name) {
  const fs::path d = tiltops::testing::ProcessScratch("tiltops-branch-test") / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// Telemetry rows (header first) with t <= t_max, or > t_min when after is set.
std::vector<std::string> Rows(const fs::path& csv, double t_cut, bool after) {
  std::ifstream in(csv);
  std::vector<std::string> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      rows.push_back(line);
      header = false;
      continue;
    }
    const double t = std::stod(line.substr(0, line.find(',')));
    if (after ? t > t_cut : t <= t_cut) rows.push_back(line);
  }
  return rows;
}

bool Contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

// A 2-hour parent: pitch biases at 20 min and 1 h 10 min, a mark at 40 min.
struct Parent {
  fs::path dir;
  RunOutcome outcome;
};

Parent MakeParent(const std::string& name, const std::string& scenario = kScenario) {
  Parent p;
  p.dir = TempDir(name);
  fs::create_directories(p.dir.parent_path());
  const fs::path ops = p.dir.string() + "-ops.txt";
  Write(ops, "00:20:00 pitch bias 0.02\n00:40:00 mark before-node\n01:10:00 pitch bias -0.03\n");
  RunOptions o;
  o.scenario_path = scenario;
  o.duration_s = 7200.0;
  o.operator_path = ops.string();
  o.out_dir = p.dir.string();
  std::ostringstream log;
  p.outcome = RunHeadless(o, log);
  return p;
}

TEST(BranchPoint, ATimeReplaysTheInputsBeforeItAndAMarkEverythingUpToTheMark) {
  const Parent p = MakeParent("plan");
  ASSERT_EQ(p.outcome.exit_code, 0) << p.outcome.message;
  const ParentRun parent = ReadParentRun(p.dir.string());
  EXPECT_DOUBLE_EQ(parent.end_t_s, 7200.0);
  EXPECT_EQ(parent.mode, "headless");
  ASSERT_EQ(parent.inputs.size(), 3u);

  const BranchPoint at1h = PlanBranch(parent, "01:00:00");
  EXPECT_DOUBLE_EQ(at1h.t_s, 3600.0);
  ASSERT_EQ(at1h.replay.size(), 2u) << "the bias at 20 min and the mark at 40 min";
  EXPECT_EQ(at1h.replay[1].line, "mark before-node");
  EXPECT_EQ(at1h.label, "01:00:00");

  // An input at exactly the branch time is the branch's to make again: not replayed.
  EXPECT_EQ(PlanBranch(parent, "00:20:00").replay.size(), 0u);
  EXPECT_EQ(PlanBranch(parent, "20m").replay.size(), 0u) << "the one time grammar";

  const BranchPoint mark = PlanBranch(parent, "before-node");
  EXPECT_DOUBLE_EQ(mark.t_s, 2400.0);
  ASSERT_EQ(mark.replay.size(), 2u) << "the mark itself is replayed (the branch can rewind to it again)";
  EXPECT_EQ(mark.label, "mark before-node");
  EXPECT_EQ(MarksOf(parent).size(), 1u);
}

TEST(BranchPoint, WhatCannotBeReplayedIsRefusedNamingWhatAndWhy) {
  const Parent p = MakeParent("refuse");
  ASSERT_EQ(p.outcome.exit_code, 0) << p.outcome.message;
  const std::string dir = p.dir.string();
  const std::string beyond = Message([&] { PlanBranch(dir, "03:00:00"); });
  EXPECT_TRUE(Contains(beyond, "--from " + dir) && Contains(beyond, "beyond the end") && Contains(beyond, "02:00:00"))
      << beyond;
  const std::string malformed = Message([&] { PlanBranch(dir, "12:xx:00"); });
  EXPECT_TRUE(Contains(malformed, "at:") && Contains(malformed, "12:xx:00")) << malformed;
  const std::string negative = Message([&] { PlanBranch(dir, "-5m"); });
  EXPECT_TRUE(Contains(negative, "negative")) << negative;
  const std::string mark = Message([&] { PlanBranch(dir, "after-node"); });
  EXPECT_TRUE(Contains(mark, "after-node") && Contains(mark, "marks: before-node")) << mark;

  const std::string missing = Message([&] { ReadParentRun(dir + "-nope"); });
  EXPECT_TRUE(Contains(missing, "no such run folder")) << missing;
  const fs::path empty = TempDir("empty");
  fs::create_directories(empty);
  const std::string no_db = Message([&] { ReadParentRun(empty.string()); });
  EXPECT_TRUE(Contains(no_db, "no session.db")) << no_db;
  Write(empty / "session.db", "this is not an SQLite database, it is a text file of some length......\n");
  const std::string garbage = Message([&] { ReadParentRun(empty.string(), "rewind"); });
  EXPECT_TRUE(Contains(garbage, "rewind " + empty.string()) && Contains(garbage, "not a readable tiltops journal"))
      << garbage;
}

TEST(BranchPoint, AScenarioChangedSinceTheRunIsRefusedNamingBothHashes) {
  const fs::path copy = TempDir("scenario.lua");
  fs::copy_file(kScenario, copy);
  const Parent p = MakeParent("hash", copy.string());
  ASSERT_EQ(p.outcome.exit_code, 0) << p.outcome.message;
  const ParentRun parent = ReadParentRun(p.dir.string());
  EXPECT_NO_THROW(PlanBranch(parent, "1h"));
  Write(copy, Slurp(copy) + "\n-- edited after the run\n");
  const std::string why = Message([&] { PlanBranch(parent, "1h"); });
  EXPECT_TRUE(Contains(why, "has changed since that run") && Contains(why, parent.scenario_hash) &&
              Contains(why, persistence::HashText(Slurp(copy))))
      << why;
}

TEST(BranchPoint, AHeadlessBranchHasTheParentsTelemetryUpToTheBranchAndItsOwnAfter) {
  const Parent p = MakeParent("parent");
  ASSERT_EQ(p.outcome.exit_code, 0) << p.outcome.message;
  const fs::path b = TempDir("parent-b1");
  EXPECT_EQ(NextBranchDir(p.dir.string()), b.string());
  const fs::path ops = b.string() + "-ops.txt";
  Write(ops, "01:00:00 pitch bias 0.05\n");  // instead of the parent's -0.03 at 01:10:00
  RunOptions o;
  o.branch = PlanBranch(p.dir.string(), "01:00:00");
  o.scenario_path = o.branch->scenario_file;
  o.seed = o.branch->parent.seed;
  o.duration_s = 7200.0;
  o.operator_path = ops.string();
  o.out_dir = b.string();
  std::ostringstream log;
  const RunOutcome r = RunHeadless(o, log);
  ASSERT_EQ(r.exit_code, 0) << r.message << log.str();

  const std::vector<std::string> parent_before = Rows(p.dir / "telemetry.csv", 3600.0, false);
  const std::vector<std::string> branch_before = Rows(b / "telemetry.csv", 3600.0, false);
  ASSERT_GT(parent_before.size(), 1000u);
  EXPECT_EQ(branch_before, parent_before) << "byte-identical up to the branch time";
  const std::vector<std::string> parent_after = Rows(p.dir / "telemetry.csv", 3600.0, true);
  const std::vector<std::string> branch_after = Rows(b / "telemetry.csv", 3600.0, true);
  ASSERT_EQ(branch_after.size(), parent_after.size());
  EXPECT_NE(branch_after, parent_after) << "a different input after the branch gives a different history";

  // The branch names its parent: journal keys and summary.json.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2((b / "session.db").c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT key, value FROM run WHERE key IN ('parent', 'branch_t_s') ORDER BY key",
                               -1, &s, nullptr),
            SQLITE_OK);
  std::vector<std::string> kv;
  while (sqlite3_step(s) == SQLITE_ROW) {
    kv.push_back(std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, 0))) + "=" +
                 reinterpret_cast<const char*>(sqlite3_column_text(s, 1)));
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  EXPECT_EQ(kv, (std::vector<std::string>{"branch_t_s=3600.000", "parent=" + p.dir.string()}));
  const nlohmann::json summary = nlohmann::json::parse(Slurp(b / "summary.json"));
  EXPECT_EQ(summary["branch"]["parent"], p.dir.string());
  EXPECT_DOUBLE_EQ(summary["branch"]["t_s"].get<double>(), 3600.0);
  EXPECT_EQ(summary["branch"]["inputs_replayed"], 2);
  // The branch's operator.txt is its whole history: the parent's lines, then its own.
  const std::string own = Slurp(b / "operator.txt");
  EXPECT_TRUE(Contains(own, "pitch bias 0.02") && Contains(own, "mark before-node") && Contains(own, "pitch bias 0.05") &&
              !Contains(own, "pitch bias -0.03"))
      << own;
}

// A branch of `parent` at `at` for `duration_s`, into `name`: its log.
std::string Branch(const fs::path& parent, const std::string& at, double duration_s, const std::string& name,
                   int* exit_code = nullptr, std::vector<std::pair<std::string, std::string>> answers = {}) {
  RunOptions o;
  o.answers = std::move(answers);
  o.branch = PlanBranch(parent.string(), at);
  o.scenario_path = o.branch->scenario_file;
  o.seed = o.branch->parent.seed;
  o.procedure_path = o.branch->parent.procedure;
  o.duration_s = duration_s;
  o.out_dir = TempDir(name).string();
  std::ostringstream log;
  const int rc = RunHeadless(o, log).exit_code;
  if (exit_code != nullptr) *exit_code = rc;
  return log.str();
}

const std::string kOpm = std::string(TILTOPS_SOURCE_DIR) + "/procedures/orbits/koreasat_116e.opm";

TEST(BranchPoint, AParentsOpmOrbitIsTheBranchsAndAJournalWithoutItDivergesAndSaysSo) {
  // The parent's orbit from an OPM (--opm): the journal keeps the file's path and hash, and
  // the branch runs on it again, so the replay is the parent's history, to the bit.
  const fs::path dir = TempDir("opm");
  RunOptions po;
  po.scenario_path = kScenario;
  po.duration_s = 3600.0;
  po.opm_path = kOpm;
  po.out_dir = dir.string();
  std::ostringstream plog;
  ASSERT_EQ(RunHeadless(po, plog).exit_code, 0) << plog.str();
  const ParentRun parent = ReadParentRun(dir.string());
  EXPECT_EQ(parent.opm_path, kOpm);
  EXPECT_EQ(parent.opm_hash, persistence::HashText(Slurp(kOpm)));
  int rc = -1;
  const std::string faithful = Branch(dir, "00:30:00", 2400.0, "opm-b1", &rc);
  EXPECT_EQ(rc, 0) << faithful;
  EXPECT_FALSE(Contains(faithful, "diverged")) << faithful;
  EXPECT_EQ(Rows(dir.parent_path() / "opm-b1" / "telemetry.csv", 1800.0, false),
            Rows(dir / "telemetry.csv", 1800.0, false));

  // A journal that does not say it (one written before tiltops journaled --opm): the replay
  // runs on the scenario's own orbit, another history, and the branch must not pass for the
  // parent's continuation.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "session.db").string().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "DELETE FROM run WHERE key LIKE 'opm_%'", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  const std::string diverged = Branch(dir, "00:30:00", 2400.0, "opm-b2");
  EXPECT_TRUE(Contains(diverged, "the replay diverged from " + dir.string() + " at 00:0")) << diverged;
}

TEST(BranchPoint, AChangedOrGoneOpmFileIsRefused) {
  const fs::path dir = TempDir("opm-changed");
  const fs::path opm = dir.string() + "-orbit.opm";
  fs::create_directories(dir.parent_path());
  Write(opm, Slurp(kOpm));
  RunOptions po;
  po.scenario_path = kScenario;
  po.duration_s = 600.0;
  po.opm_path = opm.string();
  po.out_dir = dir.string();
  std::ostringstream plog;
  ASSERT_EQ(RunHeadless(po, plog).exit_code, 0) << plog.str();
  Write(opm, Slurp(kOpm) + "COMMENT edited after the run\n");
  std::string why = Message([&] { PlanBranch(dir.string(), "00:05:00"); });
  EXPECT_TRUE(Contains(why, opm.string() + " (--opm) has changed since that run (journal opm_hash")) << why;
  fs::remove(opm);
  why = Message([&] { PlanBranch(dir.string(), "00:05:00"); });
  EXPECT_TRUE(Contains(why, opm.string() + " (--opm) is gone") && Contains(why, "opm_text")) << why;
}

TEST(BranchPoint, AParentsAnswersAreTheBranchsAndItsOwnAnswerComesAfterThem) {
  // A procedure whose prompt decides a command: the parent answered it with --answer.
  const fs::path dir = TempDir("answers");
  const fs::path proc = dir.string() + "-bias.lua";
  fs::create_directories(dir.parent_path());
  Write(proc,
        "local v = tonumber(ask('bias', 'Pitch bias (deg)?', '0'))\n"
        "wait(600)\n"
        "cmd.pitch_bias{ deg = v }\n"
        "log('bias %.3f', v)\n"
        "wait(3600)\n");
  RunOptions po;
  po.scenario_path = kScenario;
  po.procedure_path = proc.string();
  po.answers = {{"bias", "0.04"}};
  po.instructor = true;
  po.duration_s = 3600.0;
  po.out_dir = dir.string();
  std::ostringstream plog;
  ASSERT_EQ(RunHeadless(po, plog).exit_code, 0) << plog.str();
  const ParentRun parent = ReadParentRun(dir.string());
  ASSERT_EQ(parent.answers.size(), 1u);
  EXPECT_EQ(parent.answers[0], (std::pair<std::string, std::string>{"bias", "0.04"}));
  EXPECT_TRUE(parent.instructor);
  // The branch at 30 min asks again at t = 0 in its replay: the parent's answer, not the
  // default, so the bias at 10 min is the parent's and the replay is its history.
  int rc = -1;
  const std::string log = Branch(dir, "00:30:00", 3600.0, "answers-b1", &rc);
  EXPECT_EQ(rc, 0) << log;
  EXPECT_FALSE(Contains(log, "diverged")) << log;
  const std::string events = Slurp(dir.parent_path() / "answers-b1" / "events.csv");
  EXPECT_TRUE(Contains(events, "bias 0.040")) << events;
  // The branch journals what it ran with: a branch of the branch replays the same.
  const ParentRun b1 = ReadParentRun((dir.parent_path() / "answers-b1").string());
  EXPECT_EQ(b1.answers, parent.answers);
  EXPECT_TRUE(b1.instructor);
  // The branch's own --answer for the same key comes after the parent's and wins: that
  // prompt was before the branch point, so this replay is another history, and it says so.
  const std::string own = Branch(dir, "00:30:00", 3600.0, "answers-b2", nullptr, {{"bias", "0.01"}});
  EXPECT_TRUE(Contains(own, "the replay diverged from " + dir.string())) << own;
  EXPECT_TRUE(Contains(Slurp(dir.parent_path() / "answers-b2" / "events.csv"), "bias 0.010"));
}

TEST(BranchPoint, AHeadlessBranchRefusesItsOwnLinesBeforeTheBranchPoint) {
  const Parent p = MakeParent("early");
  ASSERT_EQ(p.outcome.exit_code, 0) << p.outcome.message;
  const BranchPoint b = PlanBranch(p.dir.string(), "01:00:00");
  std::vector<control::TimedOperatorLine> own{{1800.0, "pitch bias 0.01", 3}};
  const std::string why = Message([&] { BranchOperatorLines(b, "new.txt", own); });
  EXPECT_TRUE(Contains(why, "operator new.txt:3") && Contains(why, "before the branch point 01:00:00")) << why;
  own[0].t_s = 3600.0;
  EXPECT_EQ(BranchOperatorLines(b, "new.txt", own).size(), 3u);
}

}  // namespace
}  // namespace tiltops::scripting
