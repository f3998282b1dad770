#include "control/telemetry_history.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>

#include "util/cores.hpp"
#include "util/demand.hpp"

namespace tiltops::control {
namespace {

constexpr std::array<ChannelInfo, kChannelCount> kChannels = {{
    {"t_s", "s", false, 3},
    {"t_node_s", "s", false, 3},
    {"roll_deg", "deg", true, 6},
    {"pitch_deg", "deg", true, 6},
    {"yaw_deg", "deg", true, 6},
    {"roll_meas_deg", "deg", false, 6},
    {"pitch_meas_deg", "deg", false, 6},
    {"roll_est_deg", "deg", false, 6},
    {"pitch_est_deg", "deg", false, 6},
    {"yaw_est_deg", "deg", false, 6},
    {"roll_ref_deg", "deg", false, 6},
    {"pitch_ref_deg", "deg", false, 6},
    {"yaw_ref_deg", "deg", false, 6},
    {"roll_err_deg", "deg", true, 6},
    {"pitch_err_deg", "deg", true, 6},
    {"yaw_err_deg", "deg", true, 6},
    {"roll_est_err_deg", "deg", false, 6},
    {"pitch_est_err_deg", "deg", false, 6},
    {"yaw_est_err_deg", "deg", false, 6},
    {"roll_ekf_err_deg", "deg", true, 6},
    {"pitch_ekf_err_deg", "deg", true, 6},
    {"yaw_ekf_err_deg", "deg", true, 6},
    {"roll_sigma_deg", "deg", false, 6},
    {"pitch_sigma_deg", "deg", false, 6},
    {"yaw_sigma_deg", "deg", false, 6},
    {"h_Nms", "N·m·s", true, 6},
    {"h_meas_Nms", "N·m·s", false, 6},
    {"h_est_Nms", "N·m·s", false, 6},
    {"h_sigma_Nms", "N·m·s", false, 6},
    {"wheel_torque_Nm", "N·m", true, 8},
    {"pivot_deg", "deg", false, 6},
    {"pivot_rate_deg_s", "deg/s", false, 6},
    {"torquer", "", false, 0},
    {"nis", "", false, 3},
    {"beam_error_km", "km", true, 4},
    {"eirp_loss_dB", "dB", true, 5},
    {"pol_error_deg", "deg", true, 5},
    {"beam_error_est_km", "km", false, 4},
    {"eirp_loss_est_dB", "dB", false, 5},
    {"pol_error_est_deg", "deg", false, 5},
}};

}  // namespace

const ChannelInfo& InfoOf(Channel c) { return kChannels[static_cast<size_t>(c)]; }

std::optional<Channel> ParseChannel(std::string_view name) {
  for (int i = 0; i < kChannelCount; ++i) {
    if (kChannels[static_cast<size_t>(i)].name == name) return static_cast<Channel>(i);
  }
  return std::nullopt;
}

TelemetryHistory::Block TelemetryHistory::NewBlock(bool touch) {
  void* p = std::aligned_alloc(kBlockBytes, kBlockBytes);
  if (p == nullptr) throw std::bad_alloc();
  ::madvise(p, kBlockBytes, MADV_HUGEPAGE);  // advice only: 4-KiB pages where refused
  if (touch) std::memset(p, 0, kBlockBytes);
  return Block(static_cast<FrameRecord*>(p));  // FrameRecord is an implicit-lifetime type
}

TelemetryHistory::Block TelemetryHistory::TakeBlock(double t_now) {
  Block b = next_block_.valid() ? next_block_.get() : NewBlock();
  // Another block is needed if, at the rate the window has filled so far, this one fills
  // before the window spans window_s (a wrong guess costs one block, or one inline fault).
  // At the first block the rate is not known yet: the second is prepared too (a 50-h window
  // fills a block in 3.6 h of 2-s frames; a run shorter than that wastes one 2-MiB block).
  bool another = prepare_blocks_ && ring_count_ <= 1;
  if (prepare_blocks_ && ring_count_ > 1) {
    const double span = t_now - ring_at(0)[kChT];
    const double per_frame = span / static_cast<double>(ring_count_ - 1);
    another = span + per_frame * static_cast<double>(kBlockFrames) < window_s_;
  }
  if (another) next_block_ = PrepareBlock();
  return b;
}

std::future<TelemetryHistory::Block> TelemetryHistory::PrepareBlock() {
  return std::async(std::launch::async, [] {
    util::BecomeHelperThread("tiltops-block");
    return NewBlock(/*touch=*/true);
  });
}

void TelemetryHistory::FreeBlock::operator()(FrameRecord* p) const noexcept { std::free(p); }

TelemetryHistory::TelemetryHistory(double head_s, double window_s)
    : head_s_(head_s), window_s_(window_s), prepare_blocks_(util::SecondCoreFree()) {
  TILTOPS_DEMAND(head_s >= 0.0 && window_s > 0.0);
  // The first block, made ready while the session starts.
  if (prepare_blocks_) next_block_ = PrepareBlock();
}

const FrameRecord& TelemetryHistory::operator[](size_t i) const {
  TILTOPS_DEMAND_MSG(retained(i), "telemetry frame older than the retained window (check retained(i))");
  if (i >= first_windowed()) return ring_at(i - first_windowed());
  return head_[i];
}

void TelemetryHistory::PushRing(const FrameRecord& r) {
  const size_t end = ring_start_ + ring_count_;
  if (end == blocks_.size() * kBlockFrames) {
    if (!spare_) spare_ = TakeBlock(r[kChT]);
    blocks_.push_back(std::move(spare_));
  }
  blocks_[end / kBlockFrames][end % kBlockFrames] = r;
  // The next slot's lines (a block made ready on another core, or reused), for writing.
  if ((end + 1) % kBlockFrames != 0) {
    util::PrefetchLines(&blocks_[end / kBlockFrames][end % kBlockFrames + 1], sizeof(FrameRecord), /*for_write=*/true);
  }
  ++ring_count_;
  const double t_oldest = r[kChT] - window_s_;
  while (ring_count_ > 1 && ring_at(0)[kChT] < t_oldest) {
    ++ring_start_;
    --ring_count_;
    if (ring_start_ == kBlockFrames) {  // the oldest block left the window
      spare_ = std::move(blocks_.front());
      blocks_.pop_front();
      ring_start_ = 0;
    }
  }
}

void TelemetryHistory::Append(const FrameRecord& r) {
  // The same operations, in the same order, as a loop over every frame would do.
  constexpr size_t kN = static_cast<size_t>(kChannelCount);
  Running& s = run_;
  const FrameRecord v = r;  // local copies: the loop need not allow for them aliasing run_
  const FrameRecord previous = count_ > 0 ? latest() : r;
  const double after_first = count_ > 0 ? 1.0 : 0.0;  // the first frame changes nothing
  // One pass, two channels a step (the compiler vectorizes it); std::min/std::max spelled
  // out, so that a NaN leaves the statistic as it was, as they do.
  for (size_t c = 0; c < kN; ++c) {
    const double x = v[c], a = std::abs(x);
    s.min[c] = x < s.min[c] ? x : s.min[c];
    s.max[c] = s.max[c] < x ? x : s.max[c];
    s.max_abs[c] = s.max_abs[c] < a ? a : s.max_abs[c];
    s.sum[c] += x;
    s.sum2[c] += x * x;
    s.nonzero[c] += x != 0.0 ? 1.0 : 0.0;
    s.changes[c] += x != previous[c] ? after_first : 0.0;
  }
  if (count_ == 0 || r[kChT] - head_.front()[kChT] <= head_s_) {
    // The head's size from the first frame interval, asked for once: growing by doubling
    // copied it a dozen times and touched every copy's pages (≈ 16 µs a page here).
    if (count_ == 1 && r[kChT] > head_.front()[kChT]) {
      const double frames = head_s_ / (r[kChT] - head_.front()[kChT]) + 2.0;
      head_.reserve(static_cast<size_t>(std::min(frames, 1e6)));
    }
    head_.push_back(r);
  }
  PushRing(r);
  ++count_;
}

size_t TelemetryHistory::LowerBound(double t0) const {
  auto by_time = [](const FrameRecord& r, double t) { return r[kChT] < t; };
  if (count_ == 0) return 0;
  const size_t f = first_windowed();
  if (f > 0 && !head_.empty() && t0 <= head_.back()[kChT]) {
    return static_cast<size_t>(std::lower_bound(head_.begin(), head_.end(), t0, by_time) - head_.begin());
  }
  // Binary search over the ring's logical order.
  size_t lo = 0, hi = ring_count_;
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    if (ring_at(mid)[kChT] < t0) lo = mid + 1; else hi = mid;
  }
  return f + lo;
}

const FrameRecord* TelemetryHistory::AtOrBefore(double t) const {
  if (count_ == 0 || (*this)[0][kChT] > t) return nullptr;
  size_t i = LowerBound(t);
  if (i >= count_ || (*this)[i][kChT] > t) {
    if (i == 0 || !retained(i - 1)) return nullptr;
    --i;
  }
  return &(*this)[i];
}

TelemetryHistory::WindowStats TelemetryHistory::RunStats(Channel c) const {
  WindowStats s;
  if (count_ == 0) return s;
  const size_t k = static_cast<size_t>(c);
  s.min = run_.min[k];
  s.max = run_.max[k];
  s.max_abs = run_.max_abs[k];
  s.count = static_cast<long>(count_);
  s.mean = run_.sum[k] / static_cast<double>(count_);
  s.rms = std::sqrt(run_.sum2[k] / static_cast<double>(count_));
  return s;
}

TelemetryHistory::WindowStats TelemetryHistory::Stats(Channel c, double window_s) const {
  WindowStats s;
  if (count_ == 0) return s;
  const double t_end = latest()[kChT];
  const double t0 = t_end - window_s;
  if (t0 <= head_.front()[kChT]) return RunStats(c);
  double sum = 0.0, sum2 = 0.0;
  s.min = INFINITY;
  s.max = -INFINITY;
  const size_t ch = static_cast<size_t>(c);
  const size_t f = first_windowed();
  for (size_t i = std::max(LowerBound(t0), f); i < count_; ++i) {
    const double v = ring_at(i - f)[ch];
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
    s.max_abs = std::max(s.max_abs, std::abs(v));
    sum += v;
    sum2 += v * v;
    ++s.count;
  }
  if (s.count > 0) {
    s.mean = sum / static_cast<double>(s.count);
    s.rms = std::sqrt(sum2 / static_cast<double>(s.count));
  }
  return s;
}

}  // namespace tiltops::control
