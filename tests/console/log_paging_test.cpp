// Facts about the console's log past what the session keeps in memory (issue 10): memory keeps
// the newest control::EventLog::kRetained events; the Log panel, its Home key and its `/`
// search then read the older ones back from the session journal (Journal::EventsBefore), so
// a long session's memory does not grow with its events and its log still reaches t = 0.
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "console/view_model.hpp"
#include "persistence/journal.hpp"
#include "control/session.hpp"
#include "sim/koreasat_model.hpp"

namespace tiltops::console {
namespace {

namespace fs = std::filesystem;
using control::EventLog;

// `n` operator notes, with the journal flushed every 1000 (as its frames would).
void LogNotes(control::Session& s, int n) {
  for (int k = 1; k <= n; ++k) {
    s.Log(control::EventKind::kOperator, "operator", "note " + std::to_string(k));
    if (k % 1000 == 0 && s.journal() != nullptr) s.journal()->Flush(s);
  }
}

TEST(LogPaging, EventsThatLeftMemoryComeBackFromTheJournalInOrder) {
  const fs::path dir = fs::temp_directory_path() / ("tiltops-log-paging-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  control::Session s(testing::KoreasatScenario());
  persistence::JournalRunInfo info;
  info.scenario_name = "koreasat";
  info.mode = "test";
  s.AttachJournal(std::make_unique<persistence::Journal>((dir / "session.db").string(), info));
  const size_t before = s.events().size();  // the session's own opening events
  const int n = 3 * static_cast<int>(EventLog::kRetained) + 17;
  LogNotes(s, n);
  const size_t total = before + static_cast<size_t>(n);
  ASSERT_EQ(s.events().size(), total);
  // Memory is bounded: the newest kRetained, and at most what the journal has not yet taken.
  EXPECT_LE(s.events().retained().size(), EventLog::kRetained + 1000);
  EXPECT_GE(s.events().retained().size(), EventLog::kRetained);
  EXPECT_GT(s.events().first_seq(), 1);
  EXPECT_EQ(s.events().retained().back().seq, static_cast<long>(total));
  EXPECT_EQ(s.events().Find(1), nullptr);

  // The whole log, as Home and the search see it: every event once, in order.
  EXPECT_EQ(LogReach(s), total);
  const std::vector<LogRow> all = BuildLogRows(s, LogReach(s));
  ASSERT_EQ(all.size(), total);
  for (size_t k = 0; k < all.size(); ++k) ASSERT_EQ(all[k].seq, static_cast<long>(k + 1)) << "row " << k;
  EXPECT_EQ(all[before].text, "note 1");
  EXPECT_EQ(all[before].kind, "operator");
  EXPECT_EQ(all[before].source, "operator");
  EXPECT_EQ(all.back().text, "note " + std::to_string(n));

  // A page reaching ten rows past memory: those ten from the journal, then memory's.
  const size_t page = s.events().retained().size() + 10;
  const std::vector<LogRow> rows = BuildLogRows(s, page);
  ASSERT_EQ(rows.size(), page);
  for (size_t k = 0; k < rows.size(); ++k) EXPECT_EQ(rows[k].seq, all[total - page + k].seq);
  // The newest page, as the panel asks for it every frame: memory alone.
  const std::vector<LogRow> tail = BuildLogRows(s, 40);
  ASSERT_EQ(tail.size(), 40u);
  EXPECT_EQ(tail.front().seq, static_cast<long>(total - 39));

  // The journal holds every event after the session finishes.
  s.Finish(0.0);
  ASSERT_TRUE(s.journal()->error().empty()) << s.journal()->error();
  const std::vector<control::Event> journal = s.journal()->EventsBefore(static_cast<long>(total) + 1, total + 5);
  ASSERT_EQ(journal.size(), total);
  EXPECT_EQ(journal[before + 4].text, "note 5");
  EXPECT_EQ(journal[before + 4].kind, control::EventKind::kOperator);
  fs::remove_all(dir);
}

TEST(LogPaging, WithoutAJournalTheLogIsWhatMemoryKeeps) {
  control::Session s(testing::KoreasatScenario());
  LogNotes(s, static_cast<int>(EventLog::kRetained) + 500);
  EXPECT_EQ(s.events().retained().size(), EventLog::kRetained);
  EXPECT_EQ(LogReach(s), EventLog::kRetained);
  const std::vector<LogRow> all = BuildLogRows(s, LogReach(s));
  ASSERT_EQ(all.size(), EventLog::kRetained);
  EXPECT_EQ(all.front().seq, s.events().first_seq());
  EXPECT_EQ(all.back().seq, static_cast<long>(s.events().size()));
}

}  // namespace
}  // namespace tiltops::console
