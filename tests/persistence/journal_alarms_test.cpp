// Issue 28: the journal's alarms table changes in the same flush as the board — an alarm
// acknowledged, cleared, dropped from the board (acknowledged and cleared) or with a new
// text (its value now) has that state in the next flush, by either route of acknowledging.
#include <sqlite3.h>

#include <gtest/gtest.h>
#include <fmt/format.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "persistence/journal.hpp"
#include "control/operator_language.hpp"
#include "control/session.hpp"
#include "sim/koreasat_model.hpp"

namespace tiltops::persistence {

using namespace control;  // the session whose record these tests read
namespace {

std::string Query(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql;
  std::string out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    for (int i = 0; i < sqlite3_column_count(s); ++i) {
      const unsigned char* t = sqlite3_column_text(s, i);
      out += (i ? "|" : "") + std::string(t ? reinterpret_cast<const char*>(t) : "");
    }
    out += "\n";
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

const Alarm* AlarmOf(const Session& s, const std::string& key) {
  for (const Alarm& a : s.alarms()) {
    if (a.key == key) return &a;
  }
  return nullptr;
}

TEST(JournalAlarms, TheTableIsInStepWithTheBoardAfterAckAndClear) {
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("tiltops-journal-alarms-{}", ::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "session.db").string();
  Session s(testing::KoreasatScenario());
  JournalRunInfo info;
  info.scenario_name = "koreasat";
  info.mode = "test";
  s.AttachJournal(std::make_unique<Journal>(path, info, false));
  ASSERT_TRUE(s.AdvanceTo(1800.0).ok());
  const double pivot = std::abs((*s.latest())[kChPivot]);
  ASSERT_TRUE(ExecuteOperatorLine(s, fmt::format("limit pivot yellow {:.4f}", pivot / 2), nullptr).ok);
  ASSERT_TRUE(ExecuteOperatorLine(s, "limit nis yellow 0.01", nullptr).ok);
  ASSERT_TRUE(s.AdvanceTo(1900.0).ok());
  const int pivot_id = AlarmOf(s, "pivot_limit")->id, nis_id = AlarmOf(s, "ekf_divergence")->id;
  s.journal()->Flush(s);
  const auto row = [&](int id) {
    return Query(path, fmt::format("SELECT active, acknowledged FROM alarms WHERE id = {}", id));
  };
  EXPECT_EQ(row(pivot_id), "1|0\n");
  EXPECT_EQ(row(nis_id), "1|0\n");
  // One acknowledged: the next flush has it.
  ASSERT_TRUE(ExecuteOperatorLine(s, "ack " + std::to_string(pivot_id), nullptr).ok);
  s.journal()->Flush(s);
  EXPECT_EQ(row(pivot_id), "1|1\n");
  EXPECT_EQ(row(nis_id), "1|0\n");
  // The other clears (still unacknowledged: on the board, inactive).
  ASSERT_TRUE(ExecuteOperatorLine(s, "limit nis yellow 12", nullptr).ok);
  ASSERT_TRUE(s.AdvanceTo(2000.0).ok());
  ASSERT_FALSE(AlarmOf(s, "ekf_divergence")->active);
  s.journal()->Flush(s);
  EXPECT_EQ(row(nis_id), "0|0\n");
  // Acknowledged after clearing: the board drops it, the table says acknowledged and cleared.
  ASSERT_TRUE(ExecuteOperatorLine(s, "ack", nullptr).ok);
  ASSERT_EQ(AlarmOf(s, "ekf_divergence"), nullptr);
  s.journal()->Flush(s);
  EXPECT_EQ(row(nis_id), "0|1\n");
  // The pivot's alarm clears after its acknowledgement: dropped at once, and so in the table.
  ASSERT_TRUE(ExecuteOperatorLine(s, "limit pivot yellow off", nullptr).ok);
  ASSERT_TRUE(s.AdvanceTo(2100.0).ok());
  ASSERT_EQ(AlarmOf(s, "pivot_limit"), nullptr);
  s.journal()->Flush(s);
  EXPECT_EQ(row(pivot_id), "0|1\n");
  EXPECT_EQ(Query(path, "SELECT count(*) FROM alarms WHERE active = 1 OR acknowledged = 0"), "0\n");
  s.Finish(0.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tiltops::persistence
