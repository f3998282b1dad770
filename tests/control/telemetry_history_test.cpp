// The bounded telemetry history: what it keeps, and that its statistics are the ones a loop
// over every frame gives.
#include "control/telemetry_history.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace tiltops::control {
namespace {

FrameRecord Frame(double t) {
  FrameRecord r{};
  r[kChT] = t;
  r[kChRollErr] = std::sin(t / 700.0) + 0.01 * std::cos(t / 3.0);
  r[kChTorquer] = std::fmod(t, 1000.0) < 300.0 ? 1.0 : 0.0;
  return r;
}

TelemetryHistory::WindowStats Naive(const std::vector<FrameRecord>& all, Channel c, double window) {
  TelemetryHistory::WindowStats s;
  const double t0 = all.back()[kChT] - window;
  double sum = 0.0, sum2 = 0.0;
  s.min = INFINITY;
  s.max = -INFINITY;
  for (const FrameRecord& r : all) {
    if (r[kChT] < t0) continue;
    const double v = r[static_cast<size_t>(c)];
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
    s.max_abs = std::max(s.max_abs, std::abs(v));
    sum += v;
    sum2 += v * v;
    ++s.count;
  }
  s.mean = sum / static_cast<double>(s.count);
  s.rms = std::sqrt(sum2 / static_cast<double>(s.count));
  return s;
}

TEST(TelemetryHistory, StatisticsEqualALoopOverEveryFrame) {
  TelemetryHistory h(3600.0, 86400.0);
  std::vector<FrameRecord> all;
  for (double t = 0.0; t <= 3 * 86400.0; t += 2.0) {
    all.push_back(Frame(t));
    h.Append(all.back());
  }
  for (double window : {60.0, 3600.0, 86400.0, 10 * 86400.0}) {
    const auto a = h.Stats(kChRollErr, window), b = Naive(all, kChRollErr, window);
    EXPECT_EQ(a.count, b.count) << window;
    EXPECT_EQ(a.min, b.min) << window;  // bit for bit: the same operations in the same order
    EXPECT_EQ(a.max, b.max) << window;
    EXPECT_EQ(a.mean, b.mean) << window;
    EXPECT_EQ(a.rms, b.rms) << window;
    EXPECT_EQ(a.max_abs, b.max_abs) << window;
  }
  long on = 0, changes = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    on += all[i][kChTorquer] != 0.0;
    changes += i > 0 && all[i][kChTorquer] != all[i - 1][kChTorquer];
  }
  EXPECT_EQ(h.nonzero_frames(kChTorquer), on);
  EXPECT_EQ(h.changes(kChTorquer), changes);
  EXPECT_EQ(h.size(), all.size());
}

TEST(TelemetryHistory, NanFramesCountAsALoopWithStdMinAndMaxWould) {
  // A channel with no value (NaN: no estimator, no beam intercept) in the first frame and
  // now and then: min/max/max_abs as std::min/std::max leave them, and every frame whose
  // value is NaN is a change, except the first (it has nothing before it).
  TelemetryHistory h(3600.0, 86400.0);
  std::vector<FrameRecord> all;
  for (int k = 0; k < 500; ++k) {
    FrameRecord f = Frame(2.0 * k);
    if (k == 0 || k % 7 == 3) f[kChRollErr] = std::numeric_limits<double>::quiet_NaN();
    all.push_back(f);
    h.Append(f);
  }
  double mn = INFINITY, mx = -INFINITY, ma = 0.0;
  long changes = 0, nonzero = 0;
  for (size_t i = 0; i < all.size(); ++i) {
    const double v = all[i][kChRollErr];
    mn = std::min(mn, v);
    mx = std::max(mx, v);
    ma = std::max(ma, std::abs(v));
    nonzero += v != 0.0;
    changes += i > 0 && v != all[i - 1][kChRollErr];
  }
  const auto run = h.RunStats(kChRollErr);
  EXPECT_EQ(run.min, mn);
  EXPECT_EQ(run.max, mx);
  EXPECT_EQ(run.max_abs, ma);
  EXPECT_TRUE(std::isnan(run.mean));  // a NaN in the sum
  EXPECT_EQ(h.changes(kChRollErr), changes);
  EXPECT_EQ(h.nonzero_frames(kChRollErr), nonzero);
}

TEST(TelemetryHistory, KeepsTheHeadAndTheWindowAndFindsFramesInBoth) {
  TelemetryHistory h(3600.0, 86400.0);
  for (double t = 0.0; t <= 3 * 86400.0; t += 2.0) h.Append(Frame(t));
  // Head: the first hour.
  const size_t i = h.LowerBound(1800.0);
  ASSERT_TRUE(h.retained(i));
  EXPECT_EQ(h[i][kChT], 1800.0);
  // Window: the last day.
  const size_t j = h.LowerBound(2 * 86400.0 + 1000.0);
  EXPECT_EQ(h[j][kChT], 2 * 86400.0 + 1000.0);
  EXPECT_EQ(h.latest()[kChT], 3 * 86400.0);
  for (size_t k = h.first_windowed(); k < h.size(); ++k) ASSERT_TRUE(h.retained(k));
  EXPECT_EQ(h[h.first_windowed()][kChT], 2 * 86400.0);
  // Between them nothing is kept: LowerBound gives the window's first frame, and AtOrBefore
  // says there is no frame there rather than inventing one.
  EXPECT_FALSE(h.retained(h.first_windowed() - 1));
  EXPECT_EQ(h.LowerBound(86400.0), h.first_windowed());
  EXPECT_EQ(h.AtOrBefore(86400.0), nullptr);
  ASSERT_NE(h.AtOrBefore(1801.0), nullptr);
  EXPECT_EQ((*h.AtOrBefore(1801.0))[kChT], 1800.0);
  EXPECT_EQ((*h.AtOrBefore(1e9))[kChT], 3 * 86400.0);
}

TEST(TelemetryHistory, MemoryDoesNotGrowWithTheRun) {
  TelemetryHistory h(3600.0, 6 * 3600.0);
  double t = 0.0;
  for (; t <= 86400.0; t += 2.0) h.Append(Frame(t));
  const size_t after_one_day = h.bytes_held();
  for (; t <= 20 * 86400.0; t += 2.0) h.Append(Frame(t));
  // The same, give or take the one block the window straddles.
  EXPECT_LE(h.bytes_held(), after_one_day + TelemetryHistory::kBlockBytes);
  // About the window and head, not the run: 6 h + 1 h of 2-s frames plus two blocks.
  EXPECT_LT(h.bytes_held(), 7 * 1800 * sizeof(FrameRecord) + 3 * TelemetryHistory::kBlockBytes);
}

}  // namespace
}  // namespace tiltops::control
