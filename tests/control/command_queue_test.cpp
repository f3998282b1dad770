// The one command queue: ids, the life cycle and its time stamps, the order of what is
// upcoming, when the next command needs attention, and holds.
#include "control/command_queue.hpp"

#include <gtest/gtest.h>

#include "sim/actuators.hpp"

namespace tiltops::control {
namespace {

Command At(double t_tag, CommandKind kind = CommandKind::kPivotStep) {
  Command c;
  c.kind = kind;
  c.t_tag = t_tag;
  return c;
}

TEST(CommandQueue, IdsAreOneBasedAndNeverReused) {
  CommandQueue q;
  EXPECT_EQ(q.Add(At(10.0)), 1);
  EXPECT_EQ(q.Add(At(5.0)), 2);
  q.Transition(1, CommandState::kCancelled, 3.0, "changed my mind");
  EXPECT_EQ(q.Add(At(7.0)), 3);
  EXPECT_EQ(q.retained().size(), 3u);
  EXPECT_EQ(q.Find(0), nullptr);
  EXPECT_EQ(q.Find(4), nullptr);
  EXPECT_EQ(q.Find(1)->reason, "changed my mind");
}

// Memory that does not grow with the run: closed, settled commands older than the
// retention leave, oldest first, through the sink; ids and counts stay whole.
TEST(CommandQueue, RetireHandsOldClosedCommandsToTheSinkAndKeepsTheCounts) {
  CommandQueue q;
  for (int i = 0; i < 5; ++i) q.Add(At(10.0 * i));
  q.Transition(1, CommandState::kExecuted, 10.0);
  q.Transition(2, CommandState::kCancelled, 20.0, "no");
  q.Find(3)->verification = VerificationState::kPending;
  q.Transition(3, CommandState::kExecuted, 30.0);
  q.Transition(5, CommandState::kExecuted, 50.0);
  std::vector<int> sunk;
  const auto sink = [&](const Command& c) { sunk.push_back(c.id); };
  q.Retire(15.0, sink);  // only #1 closed before 15
  EXPECT_EQ(sunk, std::vector<int>({1}));
  q.Retire(1e9, sink);   // #3 waits for its verification and holds the rest back
  EXPECT_EQ(sunk, std::vector<int>({1, 2}));
  EXPECT_EQ(q.Find(1), nullptr);
  EXPECT_EQ(q.Find(2), nullptr);
  ASSERT_NE(q.Find(3), nullptr);
  EXPECT_EQ(q.first_retained_id(), 3);
  q.Find(3)->verification = VerificationState::kVerified;
  q.Retire(1e9, sink);   // #4 is still open
  EXPECT_EQ(sunk, std::vector<int>({1, 2, 3}));
  EXPECT_EQ(q.retained().size(), 2u);
  EXPECT_EQ(q.Add(At(60.0)), 6) << "ids go on after retirement";
  const CommandQueue::Tally t = q.Count();
  EXPECT_EQ(t.total, 6);
  EXPECT_EQ(t.by_state[static_cast<size_t>(CommandState::kExecuted)], 3);
  EXPECT_EQ(t.by_state[static_cast<size_t>(CommandState::kCancelled)], 1);
  EXPECT_EQ(t.by_state[static_cast<size_t>(CommandState::kPlanned)], 2);
  EXPECT_EQ(t.by_verification[static_cast<size_t>(VerificationState::kVerified)], 1);
  EXPECT_EQ(q.Upcoming().size(), 2u);
  EXPECT_EQ(q.NextEventTime(0.0), 30.0);  // #4, tagged 30
}

TEST(CommandQueue, UpcomingIsOpenCommandsSoonestFirstThenById) {
  CommandQueue q;
  q.Add(At(30.0));
  q.Add(At(10.0));
  q.Add(At(10.0));
  q.Add(At(20.0));
  q.Transition(4, CommandState::kRejected, 1.0, "no");
  const auto up = q.Upcoming();
  ASSERT_EQ(up.size(), 3u);
  EXPECT_EQ(up[0]->id, 2);
  EXPECT_EQ(up[1]->id, 3);
  EXPECT_EQ(up[2]->id, 1);
}

TEST(CommandQueue, TransitionsStampTheirTimes) {
  CommandQueue q;
  q.Add(At(100.0));
  q.Transition(1, CommandState::kArmed, 100.0);
  q.Transition(1, CommandState::kSent, 100.5);
  const Command& c = *q.Find(1);
  EXPECT_DOUBLE_EQ(c.t_armed, 100.0);
  EXPECT_DOUBLE_EQ(c.t_sent, 100.5);
  EXPECT_TRUE(std::isnan(c.t_executed));
  EXPECT_TRUE(c.is_open());
  q.Transition(1, CommandState::kExecuted, 102.5);
  EXPECT_DOUBLE_EQ(q.Find(1)->t_executed, 102.5);
  EXPECT_DOUBLE_EQ(q.Find(1)->t_closed, 102.5);
  EXPECT_FALSE(q.Find(1)->is_open());
  EXPECT_TRUE(q.Upcoming().empty());
}

TEST(CommandQueue, NextEventTimeIsTheTagOrTheArrivalOfWhatWasSent) {
  CommandQueue q;
  EXPECT_EQ(q.NextEventTime(2.0), sim::kNever);
  q.Add(At(50.0));
  q.Add(At(40.0));
  EXPECT_DOUBLE_EQ(q.NextEventTime(2.0), 40.0);
  q.Transition(2, CommandState::kSent, 40.0);
  EXPECT_DOUBLE_EQ(q.NextEventTime(2.0), 42.0);   // sent at 40, executes after the uplink delay
  EXPECT_DOUBLE_EQ(q.NextEventTime(20.0), 50.0);  // a longer delay: the planned one is first
  q.Transition(2, CommandState::kExecuted, 42.0);
  q.Transition(1, CommandState::kCancelled, 42.0);
  EXPECT_EQ(q.NextEventTime(2.0), sim::kNever);
}

TEST(CommandQueue, HoldsAreKeptPerAxis) {
  CommandQueue q;
  q.Hold(Axis::kPivot, true);
  EXPECT_TRUE(q.held(Axis::kPivot));
  EXPECT_FALSE(q.held(Axis::kTorquer));
  EXPECT_FALSE(q.held(Axis::kPitch));
  q.Hold(Axis::kPivot, false);
  EXPECT_FALSE(q.held(Axis::kPivot));
}

}  // namespace
}  // namespace tiltops::control
