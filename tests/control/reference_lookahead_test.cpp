// The reference at each frame computed ahead on a second core (Session, util/frame_lookahead.hpp):
// every frame's record is the same bits as a session that computes it inline, also across an
// orbit-knowledge update (the lookahead, computed from the old knowledge, starts again).
#include <gtest/gtest.h>

#include <cstring>

#include "control/session.hpp"
#include "sim/koreasat_model.hpp"

namespace tiltops::control {
namespace {

TEST(ReferenceLookahead, FramesAreTheInlineBitsAcrossAKnowledgeUpdate) {
  const sim::Scenario sc = testing::KoreasatScenario();
  Session ahead(sc), inline_(sc);
  ahead.set_reference_ahead(true);
  inline_.set_reference_ahead(false);
  // A knowledge product 0.01° off in inclination at 3 h, then the frames go on for 3 h more.
  sim::OrbitParams od = sc.orbit;
  od.elements.i_rad += 0.01 * kDegToRad;
  for (Session* s : {&ahead, &inline_}) {
    ASSERT_TRUE(s->AdvanceTo(3 * 3600.0).ok());
    s->UpdateOrbitKnowledge(od, "test");
    ASSERT_TRUE(s->AdvanceTo(6 * 3600.0).ok());
  }
  EXPECT_GT(ahead.reference_ahead_served(), 10000 / 2);  // 2-s frames: most of the 10,800
  EXPECT_EQ(inline_.reference_ahead_served(), 0);
  ASSERT_EQ(ahead.history().size(), inline_.history().size());
  size_t compared = 0;
  for (size_t i = 0; i < ahead.history().size(); ++i) {
    if (!ahead.history().retained(i)) continue;
    const FrameRecord& a = ahead.history()[i];
    const FrameRecord& b = inline_.history()[i];
    ASSERT_EQ(std::memcmp(a.data(), b.data(), sizeof a), 0) << "frame " << i << " at t = " << a[kChT];
    ++compared;
  }
  EXPECT_GT(compared, 5000u);
  // The update changed the reference: the two knowledges really differ.
  EXPECT_NE(ahead.reference().PaperAt(5 * 3600.0).yaw_rad, Session(sc).reference().PaperAt(5 * 3600.0).yaw_rad);
}

}  // namespace
}  // namespace tiltops::control
