// The per-frame record of a session, bounded in memory whatever the run's length:
//   - the first `head_s` of the run (the filter's convergence, Fig. 8's 30 min / 1 h / 2 h),
//   - a rolling window of the last `window_s` (the console's charts up to 2 d, the
//     summary's last 24 h, procedures' windowed statistics),
//   - running whole-run statistics of every channel (min, max, mean, rms, max |x|, the
//     number of non-zero frames and of changes), accumulated in frame order so that they
//     equal a loop over every frame to the last bit.
// telemetry.csv (persistence/recorder.hpp) is the full-rate record; nothing needs it in memory.
// Channels marked `truth` come from the simulator's truth and are never shown to an
// operator (the instructor view and tests may read them).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <deque>
#include <future>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

namespace tiltops::control {

enum Channel : int {
  kChT = 0, kChTNode,
  kChRoll, kChPitch, kChYaw,                       // truth, deg
  kChRollMeas, kChPitchMeas,                       // telemetry, deg
  kChRollEst, kChPitchEst, kChYawEst,              // EKF, deg
  kChRollRef, kChPitchRef, kChYawRef,              // paper reference, deg
  kChRollErr, kChPitchErr, kChYawErr,              // truth − ref (pointing error), deg
  kChRollEstErr, kChPitchEstErr, kChYawEstErr,     // est − ref (what the operator sees), deg
  kChRollEkfErr, kChPitchEkfErr, kChYawEkfErr,     // est − truth, deg
  kChRollSigma, kChPitchSigma, kChYawSigma,        // EKF 1-σ, deg
  kChH, kChHMeas, kChHEst, kChHSigma,              // wheel momentum, N·m·s
  kChWheelTorque,                                  // N·m (truth)
  kChPivot, kChPivotRate,                          // deg, deg/s (telemetry / commanded)
  kChTorquer,                                      // −1/0/+1
  kChNis,                                          // EKF normalized innovation squared
  // Service at the target (issue 14, service/service.hpp): truth, then the estimate's view.
  kChBeamErr, kChEirpLoss, kChPolErr,              // truth: km, dB, deg
  kChBeamErrEst, kChEirpLossEst, kChPolErrEst,     // estimate: km, dB, deg
  kChannelCount
};

struct ChannelInfo {
  std::string_view name;
  std::string_view unit;
  bool truth;
  int decimals;  // in telemetry.csv
};

const ChannelInfo& InfoOf(Channel c);
std::optional<Channel> ParseChannel(std::string_view name);

using FrameRecord = std::array<double, kChannelCount>;

class TelemetryHistory {
 public:
  // Defaults: the first 3 h and the last 50 h (the longest chart window is 2 d):
  // 2 s frames × 272 B ≈ 26 MB at most.
  static constexpr double kDefaultHead_s = 3 * 3600.0;
  static constexpr double kDefaultWindow_s = 50 * 3600.0;
  explicit TelemetryHistory(double head_s = kDefaultHead_s, double window_s = kDefaultWindow_s);

  void Append(const FrameRecord& r);
  bool empty() const { return count_ == 0; }
  // Frames appended since the start (indices 0 .. size()−1; not all of them are kept).
  size_t size() const { return count_; }
  const FrameRecord& latest() const { return (*this)[count_ - 1]; }
  // Frame i; it must be retained (an invariant: use LowerBound's result, or retained(i)).
  const FrameRecord& operator[](size_t i) const;
  bool retained(size_t i) const { return i < head_.size() || (i >= first_windowed() && i < count_); }
  // Index of the first retained frame with t >= t0 (size() if none). Between the head and
  // the window (t0 older than the window, later than the head) it is the window's first.
  size_t LowerBound(double t0) const;
  // Index of the first frame of the rolling window (every index from it to size()−1 is kept).
  // The frame at or before t, nullptr when none is retained there.
  const FrameRecord* AtOrBefore(double t) const;
  size_t first_windowed() const { return count_ - ring_count_; }
  double window_s() const { return window_s_; }

  struct WindowStats {
    double min = 0.0, max = 0.0, mean = 0.0, rms = 0.0, max_abs = 0.0;
    long count = 0;
  };
  // Over frames with t in [t_end − window, t_end] (t_end = latest). A window that reaches
  // the first frame is the whole run (running statistics); one longer than the retained
  // window but not reaching the start covers the retained window only.
  WindowStats Stats(Channel c, double window_s) const;
  // The whole run.
  WindowStats RunStats(Channel c) const;
  long nonzero_frames(Channel c) const { return static_cast<long>(run_.nonzero[static_cast<size_t>(c)]); }
  long changes(Channel c) const { return static_cast<long>(run_.changes[static_cast<size_t>(c)]); }
  // The window's blocks: one 2-MiB (huge) page each (see Block below).
  static constexpr size_t kBlockBytes = size_t{2} << 20;
  static constexpr size_t kBlockFrames = kBlockBytes / sizeof(FrameRecord);  // 6553
  // Approximate bytes held (frames kept × record size), for tests and the summary.
  size_t bytes_held() const { return head_.capacity() * sizeof(FrameRecord) + (blocks_.size() + 1) * kBlockBytes; }

 private:
  // The whole run's statistics, a column per statistic (the compiler vectorizes each
  // statistic's loop over the channels; as a struct per channel it did not).
  template <typename T>
  using PerChannel = std::array<T, kChannelCount>;
  struct Running {
    Running() {
      min.fill(INFINITY);
      max.fill(-INFINITY);
    }
    PerChannel<double> min, max, max_abs{}, sum{}, sum2{};
    PerChannel<double> nonzero{}, changes{};  // counts (doubles: one vector type for all)
  };
  // The window is a queue of fixed-size blocks: it grows by one block, never by copying,
  // and a block that falls out of the window is reused. A block is one 2-MiB page, asked
  // for as a transparent huge page: a 50-h window (29 MB) was 7,000 first-touch page
  // faults in 4-KiB pages, 0.1 s of system time in a 3-day run on the project machine.
  struct FreeBlock {
    void operator()(FrameRecord* p) const noexcept;
  };
  using Block = std::unique_ptr<FrameRecord[], FreeBlock>;
  // `touch`: write the block once, so that its pages exist (see TakeBlock).
  static Block NewBlock(bool touch = false);
  // A touched block, made on a helper thread of its own.
  static std::future<Block> PrepareBlock();
  // The block the window grows by. A fresh block's first touch is ≈ 500 page faults, and a
  // page fault costs about 16 µs on the project machine (4-KiB pages; 0.12 s for a 50-h
  // window): where a second core is free the next block is allocated and touched on a
  // thread of its own while the window fills, if the window will need it.
  Block TakeBlock(double t_now);
  const FrameRecord& ring_at(size_t k) const {
    const size_t j = ring_start_ + k;
    return blocks_[j / kBlockFrames][j % kBlockFrames];
  }
  void PushRing(const FrameRecord& r);

  double head_s_, window_s_;
  std::vector<FrameRecord> head_;
  std::deque<Block> blocks_;
  Block spare_;
  const bool prepare_blocks_;
  std::future<Block> next_block_;  // being prepared (TakeBlock)
  size_t ring_start_ = 0, ring_count_ = 0;  // offset of the oldest frame in blocks_.front()
  size_t count_ = 0;
  Running run_;
};

}  // namespace tiltops::control
