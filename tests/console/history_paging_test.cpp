// Facts about the console's history past what the session keeps in memory (issue 11): a
// command leaves memory two days after it closed (control/command_queue.hpp); the History
// panel, its `/` search and Enter's record then read it back from the session journal
// (persistence/journal_read.cpp). Three days of the ground loop: the history shows every
// closed command of the run that is not a routine pitch update, once, newest first.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "console/console_controller.hpp"
#include "console/record_view.hpp"
#include "console/view_model.hpp"

namespace tiltops::console {
namespace {

namespace fs = std::filesystem;

TEST(HistoryPaging, CommandsThatLeftMemoryComeBackFromTheJournal) {
  const fs::path dir = fs::temp_directory_path() / ("tiltops-history-paging-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ConsoleOptions o;
  o.scenario_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";
  o.no_procedure = true;
  o.out_dir = dir.string();
  ConsoleController c(o);
  c.AdvanceTo(3 * 86400.0);
  const control::Session& s = c.session();
  const int first = s.queue().first_retained_id();
  ASSERT_GT(first, 1000) << "commands have left memory";

  const std::vector<HistoryRow> rows = BuildHistoryRows(s, SIZE_MAX);
  std::set<int> ids;
  size_t from_journal = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_TRUE(ids.insert(rows[k].id).second) << "#" << rows[k].id << " twice";
    if (rows[k].id < first) ++from_journal;
    if (k > 0) {
      EXPECT_LE(rows[k].t_s, rows[k - 1].t_s) << "newest first";
    }
    EXPECT_NE(rows[k].command, "pitch_ref") << "a routine pitch update that executed is not history";
  }
  EXPECT_GT(from_journal, 20u);
  // A page as the panel asks for it: the newest rows, the same as the whole list's head.
  const std::vector<HistoryRow> page = BuildHistoryRows(s, 40);
  ASSERT_EQ(page.size(), 40u);
  for (size_t k = 0; k < page.size(); ++k) EXPECT_EQ(page[k].id, rows[k].id);

  // Every closed command of the run that is history, from commands.csv.
  c.Finish(1.0);
  std::ifstream csv(dir / "commands.csv");
  std::string line;
  std::getline(csv, line);
  std::set<int> expected;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    size_t start = 0;
    for (int k = 0; k < 5; ++k) {
      const size_t comma = line.find(',', start);
      f.push_back(line.substr(start, comma - start));
      start = comma + 1;
    }
    const bool open = f[4] == "planned" || f[4] == "armed" || f[4] == "sent";
    if (!open && !(f[1] == "pitch_ref" && f[4] == "executed")) expected.insert(std::stoi(f[0]));
  }
  EXPECT_EQ(ids, expected);

  // Enter on an old row: its whole record, from the journal.
  const HistoryRow& oldest = rows.back();
  ASSERT_LT(oldest.id, first);
  const std::string record = CommandRecordText(s, oldest.id);
  EXPECT_NE(record.find("#" + std::to_string(oldest.id) + " " + oldest.command), std::string::npos) << record;
  EXPECT_NE(record.find("arguments: "), std::string::npos) << record;
  EXPECT_EQ(record.find("no command"), std::string::npos) << record;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tiltops::console
