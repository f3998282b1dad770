// The session journal (persistence/journal.cpp): what the database holds is what the session
// did — every event, input, command with its final state, check, alarm — under a stable,
// versioned schema, and the minute telemetry carries no truth.
#include "persistence/journal.hpp"

#include <sqlite3.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "control/operator_language.hpp"
#include "control/session.hpp"
#include "sim/koreasat_model.hpp"

namespace tiltops::persistence {

using namespace control;  // the session whose record these tests read
namespace {

struct Db {
  explicit Db(const std::string& path) {
    EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  }
  ~Db() { sqlite3_close(db); }
  double Scalar(const std::string& sql) const {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql;
    double v = -1.0;
    if (sqlite3_step(s) == SQLITE_ROW) v = sqlite3_column_double(s, 0);
    sqlite3_finalize(s);
    return v;
  }
  std::string Text(const std::string& sql) const {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql;
    std::string v;
    if (sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0))
      v = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
    return v;
  }
  sqlite3* db = nullptr;
};

std::string TempDb(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("tiltops-journal-" + name);
  std::filesystem::create_directories(dir);
  return (dir / "session.db").string();
}

TEST(Journal, HashIsFnv1a64) {
  EXPECT_EQ(HashText(""), "cbf29ce484222325");
  EXPECT_EQ(HashText("a"), "af63dc4c8601ec8c");
}

// The journal commits on a thread of its own where there is a second core, inline
// otherwise: both ways are tested.
class JournalBothWays : public ::testing::TestWithParam<bool> {};
INSTANTIATE_TEST_SUITE_P(Journal, JournalBothWays, ::testing::Values(false, true),
                         [](const auto& p) { return p.param ? "Threaded" : "Inline"; });

TEST_P(JournalBothWays, HoldsWhatTheSessionDid) {
  const std::string path = TempDb(GetParam() ? "holds-threaded" : "holds-inline");
  Session session(testing::KoreasatScenario());
  JournalRunInfo info;
  info.scenario_name = "koreasat";
  info.scenario_text = "return {}";
  info.seed = 7;
  info.mode = "test";
  session.AttachJournal(std::make_unique<Journal>(path, info, GetParam()));
  ASSERT_TRUE(session.AdvanceTo(1800.0).ok());
  session.RecordOperatorInput("note hello");
  session.RecordCheck("t", true, "a check", false);
  ASSERT_TRUE(session.AdvanceTo(7200.0).ok());
  session.Finish(0.0);
  ASSERT_TRUE(session.journal()->error().empty()) << session.journal()->error();

  Db db(path);
  EXPECT_EQ(db.Scalar("PRAGMA user_version"), kJournalSchemaVersion);
  EXPECT_EQ(db.Text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(db.Text("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(db.Text("SELECT value FROM run WHERE key = 'scenario_hash'"), HashText("return {}"));
  EXPECT_EQ(db.Text("SELECT value FROM run WHERE key = 'seed'"), "7");
  EXPECT_EQ(db.Scalar("SELECT count(*) FROM events"), static_cast<double>(session.events().size()));
  EXPECT_EQ(db.Scalar("SELECT count(*) FROM commands"), static_cast<double>(session.queue().retained().size()));
  EXPECT_EQ(db.Scalar("SELECT count(*) FROM inputs WHERE line = 'note hello'"), 1.0);
  EXPECT_EQ(db.Scalar("SELECT t_s FROM inputs"), 1800.0);
  EXPECT_EQ(db.Scalar("SELECT count(*) FROM checks WHERE passed = 1"), 1.0);
  // Every command's final state, also the routine pitch updates that log no event.
  int executed = 0;
  for (const Command& c : session.queue().retained()) executed += c.state == CommandState::kExecuted;
  EXPECT_GT(executed, 300);  // 20-s pitch updates over 2 h
  EXPECT_EQ(db.Scalar("SELECT count(*) FROM commands WHERE state = 'executed'"), executed);
  // The transitions view: each command event names its command.
  EXPECT_GT(db.Scalar("SELECT count(*) FROM transitions"), 0.0);
  // One telemetry row a simulated minute, t = 0, 60, ..., 7200 s.
  EXPECT_EQ(db.Scalar("SELECT count(*) FROM telemetry"), 121.0);
  EXPECT_EQ(db.Scalar("SELECT max(t_s) FROM telemetry"), 7200.0);
  EXPECT_EQ(db.Scalar("SELECT value FROM run WHERE key = 'flushed_t_s'"), 7200.0);
  // No truth column in what the journal keeps.
  EXPECT_EQ(db.Scalar("SELECT count(*) FROM pragma_table_info('telemetry') WHERE name IN ('roll_deg', 'yaw_deg')"), 0.0);
}

// Inline and threaded, the same session leaves the same rows (the threaded journal's
// periodic flushes do not wait, its Flush does).
TEST(Journal, ThreadedAndInlineHoldTheSameRows) {
  auto run = [](bool threaded) {
    const std::string path = TempDb(threaded ? "same-threaded" : "same-inline");
    Session session(testing::KoreasatScenario());
    JournalRunInfo info;
    info.scenario_name = "koreasat";
    info.mode = "test";
    session.AttachJournal(std::make_unique<Journal>(path, info, threaded));
    EXPECT_TRUE(session.AdvanceTo(3 * 86400.0).ok());  // commands retire after two days
    session.Finish(0.0);
    EXPECT_TRUE(session.journal()->error().empty()) << session.journal()->error();
    Db db(path);
    std::string all;
    for (const char* sql : {
             "SELECT group_concat(id || ',' || state || ',' || ifnull(t_executed, '') || ',' || args, ';') FROM "
             "(SELECT * FROM commands ORDER BY id)",
             "SELECT group_concat(seq || ',' || t_s || ',' || text, ';') FROM (SELECT * FROM events ORDER BY seq)",
             "SELECT group_concat(t_s || ',' || roll_est_deg || ',' || nis, ';') FROM (SELECT * FROM telemetry ORDER BY t_s)",
             "SELECT group_concat(id || ',' || active || ',' || text, ';') FROM (SELECT * FROM alarms ORDER BY id)",
             "SELECT value FROM run WHERE key = 'flushed_t_s'"}) {
      all += db.Text(sql) + "\n";
    }
    EXPECT_GT(db.Scalar("SELECT count(*) FROM commands"), 12000.0);  // 4,320 pitch updates a day
    return all;
  };
  EXPECT_EQ(run(true), run(false));
}

TEST(Journal, RefusesAnUnwritablePathNamingIt) {
  JournalRunInfo info;
  try {
    Journal j("/proc/no-such-dir/session.db", info);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/no-such-dir/session.db"), std::string::npos) << e.what();
  }
}

TEST(Journal, ABurstOfRetiredCommandsReachesTheDatabaseWhole) {
  // A pivot step tagged for 12 h holds every command behind it in memory (the queue retires
  // from its front); kRetention_s after it executed, it and the 12 h of commands behind it
  // retire at once. The journal writes them a batch at a time
  // (kRetiringPerBatch), and every command of the run is in the database at the end.
  const std::string path = TempDb("burst");
  Session session(testing::KoreasatScenario());
  JournalRunInfo info;
  info.scenario_name = "koreasat";
  info.mode = "test";
  session.AttachJournal(std::make_unique<Journal>(path, info));
  ASSERT_TRUE(ExecuteOperatorLine(session, "pivot step 0.01 at 12:00:00", nullptr).ok);
  const double released = 12 * 3600.0 + CommandQueue::kRetention_s;
  ASSERT_TRUE(session.AdvanceTo(released - 60.0).ok());
  const int held = session.queue().first_retained_id();
  ASSERT_TRUE(session.AdvanceTo(released + 600.0).ok());
  const int burst = session.queue().first_retained_id() - held;
  EXPECT_GT(burst, 2 * 512) << "a burst of several batches";
  // While the batches drain, the history reads what memory no longer holds from the
  // journal and from the retired commands not yet written: each once, newest first.
  const std::vector<Journal::RetiredCommand> mid =
      session.journal()->RetiredCommands(session.queue().first_retained_id(), SIZE_MAX);
  for (size_t i = 1; i < mid.size(); ++i) ASSERT_LT(mid[i].command.id, mid[i - 1].command.id) << i;
  session.Finish(0.0);
  ASSERT_TRUE(session.journal()->error().empty()) << session.journal()->error();
  Db db(path);
  EXPECT_EQ(db.Scalar("SELECT count(*) FROM commands"), static_cast<double>(session.queue().last_id()));
  EXPECT_EQ(db.Scalar("SELECT max(id) FROM commands"), static_cast<double>(session.queue().last_id()));
  EXPECT_EQ(db.Scalar("SELECT count(*) FROM commands WHERE id < " + std::to_string(held + burst) +
                      " AND NOT (kind = 'pitch_ref' AND state = 'executed')"),
            static_cast<double>(mid.size()));
  // Each with its final state: none of the retired ones is left as it was when created.
  EXPECT_EQ(db.Scalar("SELECT count(*) FROM commands WHERE id < " + std::to_string(held + burst) +
                      " AND state IN ('planned', 'armed', 'sent')"), 0.0);
}

}  // namespace
}  // namespace tiltops::persistence
