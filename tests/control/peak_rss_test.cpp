#include "control/peak_rss.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace tiltops::control {
namespace {

// 64 MiB touched page by page, then given back: the high-water mark holds it until reset.
void TouchAndFree() {
  constexpr size_t kBytes = size_t{64} << 20;
  std::unique_ptr<char[]> block(new char[kBytes]);
  for (size_t i = 0; i < kBytes; i += 4096) block[i] = static_cast<char>(i);
  volatile char sink = block[kBytes - 4096];
  (void)sink;
}

TEST(PeakRss, HoldsTheHighWaterMarkUntilReset) {
  const double before = PeakRssMegabytes();
  ASSERT_TRUE(std::isfinite(before));
  TouchAndFree();
  const double peak = PeakRssMegabytes();
  // (Within what this thread touches between two readings: the current set is read after.)
  EXPECT_GE(peak + 1.0, CurrentRssMegabytes());
  EXPECT_GE(peak, before);
  if (!ResetPeakRss()) GTEST_SKIP() << "no /proc/self/clear_refs here";
  const double after = PeakRssMegabytes(), now = CurrentRssMegabytes();
  // The mark starts again from what is resident now (within what this thread touches
  // between the two readings).
  EXPECT_LE(after, now + 1.0) << "peak " << peak << " MB, after the reset " << after << " MB";
  EXPECT_GE(after + 1.0, now);
  // Where the block went back to the kernel (not under AddressSanitizer, which keeps freed
  // memory in quarantine), the mark fell below the block's peak.
  if (now < peak - 48.0) {
    EXPECT_LT(after, peak - 32.0);
  }
}

}  // namespace
}  // namespace tiltops::control
