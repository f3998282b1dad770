// The session's event log (control/event_log.hpp): seqs run 1, 2, ... without a gap, memory
// keeps the newest events, and never one its reader (the journal) has not taken.
#include "control/event_log.hpp"

#include <gtest/gtest.h>

namespace tiltops::control {
namespace {

TEST(EventLog, KeepsTheNewestAndFindsThemBySeq) {
  EventLog log(8);
  for (int k = 1; k <= 20; ++k) {
    const Event& e = log.Add(2.0 * k, EventKind::kInfo, "test", "event " + std::to_string(k), k % 3);
    EXPECT_EQ(e.seq, k);
    log.Retire(k);
  }
  EXPECT_EQ(log.size(), 20u);
  ASSERT_EQ(log.retained().size(), 8u);
  EXPECT_EQ(log.first_seq(), 13);
  EXPECT_EQ(log.Find(12), nullptr);
  EXPECT_EQ(log.Find(0), nullptr);
  EXPECT_EQ(log.Find(21), nullptr);
  ASSERT_NE(log.Find(13), nullptr);
  EXPECT_EQ(log.Find(13)->text, "event 13");
  EXPECT_EQ(log.Find(20)->t_s, 40.0);
  EXPECT_EQ(log.Find(20)->command_id, 2);
  // Seqs go on after a retirement.
  EXPECT_EQ(log.Add(41.0, EventKind::kAlarm, "test", "next").seq, 21);
}

TEST(EventLog, RetiresNothingItsReaderHasNotTaken) {
  EventLog log(8);
  for (int k = 1; k <= 20; ++k) log.Add(k, EventKind::kInfo, "test", "e");
  log.Retire(5);  // the reader has taken 1..5
  EXPECT_EQ(log.retained().size(), 15u);
  EXPECT_EQ(log.first_seq(), 6);
  log.Retire(0);
  EXPECT_EQ(log.first_seq(), 6);
  log.Retire(100);
  EXPECT_EQ(log.retained().size(), 8u);
  EXPECT_EQ(log.first_seq(), 13);
}

TEST(EventLog, EmptyLogFindsNothing) {
  const EventLog log;
  EXPECT_EQ(log.size(), 0u);
  EXPECT_EQ(log.first_seq(), 1);
  EXPECT_EQ(log.Find(1), nullptr);
}

}  // namespace
}  // namespace tiltops::control
