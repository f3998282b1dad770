// Values that depend on the frame's time alone, computed ahead on a thread of their own
// (docs/design.md "The per-frame hot path"): the service's geometry (service_lookahead.hpp)
// and the reference attitude the ground tracks (Session, reference_lookahead_).
//
// Frames come at t = k·dt, so a worker can compute what they need for the frames to come
// while the session integrates, filters and records the present one. The worker runs the
// function the session would run inline, on its own copy of what it reads, so a frame's
// numbers are the same bits either way; a time off the grid, or one the worker has not
// reached, is computed inline by the caller. An exception on the worker stops it: what it
// computed before is still served, and every later frame is the caller's (where a failure is
// reported as any other).
#pragma once

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "util/cores.hpp"

namespace tiltops::util {

template <typename T>
class FrameLookahead {
 public:
  // compute(t, out) fills `out` for time t; it must be a pure function of t (it runs on the
  // worker, in increasing t, restarted wherever the session's frames jump).
  using Compute = std::function<void(double t_s, T& out)>;
  // Frames at k·dt_s, the first batch from the frame at or after t_first_s. `name`: the
  // worker thread's name (at most 15 characters; top -H shows it).
  FrameLookahead(double dt_s, double t_first_s, Compute compute, const char* name = "tiltops-ahead")
      : dt_(dt_s), compute_(std::move(compute)) {
    next_k_ = std::max(0L, static_cast<long>(std::ceil(t_first_s / dt_s)));
    thread_ = std::thread([this, thread_name = std::string(name)] {
      util::BecomeHelperThread(thread_name);
      Run();
    });
  }
  ~FrameLookahead() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    work_.notify_one();
    thread_.join();
  }
  FrameLookahead(const FrameLookahead&) = delete;
  FrameLookahead& operator=(const FrameLookahead&) = delete;

  // The value at t, or nullptr when t is not on the frame grid (then compute it inline).
  // Waits for the worker when it has not reached t yet. Valid until the next call.
  const T* Get(double t_s);

  // Frames served from the lookahead and frames that were not (tests, the design's numbers).
  long served() const { return served_; }
  long missed() const { return missed_; }

  static constexpr long kBatchFrames = 256;  // ≈ 8.5 min of 2-s frames a batch
  static constexpr size_t kBatchesAhead = 3;

 private:
  struct Batch {
    long k0 = 0;
    long generation = 0;
    std::vector<T> frames;
  };
  void Run();
  void Restart(long k);  // the worker starts again at frame k (lock held by the caller)

  const double dt_;
  const Compute compute_;
  Batch held_;  // the consumer's
  bool have_held_ = false;
  long served_ = 0, missed_ = 0;

  std::mutex mu_;
  std::condition_variable work_, ready_;
  std::deque<Batch> queue_;
  std::vector<Batch> spare_;  // batches done with, refilled by the worker (no allocation per batch)
  long next_k_ = 0;  // the worker's next batch starts here
  long under_way_k0_ = -1, under_way_generation_ = -1;  // the batch being computed, if any
  long generation_ = 0;
  bool stop_ = false;
  bool failed_ = false;  // the worker stopped on an exception: everything inline
  std::thread thread_;
};

template <typename T>
void FrameLookahead<T>::Restart(long k) {
  queue_.clear();
  next_k_ = k;
  ++generation_;  // a batch the worker is computing now is dropped when it is done
  work_.notify_one();
}

template <typename T>
void FrameLookahead<T>::Run() {
  for (;;) {
    Batch b;
    {
      std::unique_lock<std::mutex> lock(mu_);
      work_.wait(lock, [this] { return stop_ || queue_.size() < kBatchesAhead; });
      if (stop_) return;
      if (!spare_.empty()) {  // a batch the session is done with: its buffers again
        b = std::move(spare_.back());
        spare_.pop_back();
      }
      b.k0 = next_k_;
      b.generation = generation_;
      next_k_ += kBatchFrames;
      under_way_k0_ = b.k0;
      under_way_generation_ = b.generation;
    }
    try {
      b.frames.resize(static_cast<size_t>(kBatchFrames));
      for (long i = 0; i < kBatchFrames; ++i) {
        // The session's frame times are computed the same way: frame index × period.
        compute_(static_cast<double>(b.k0 + i) * dt_, b.frames[static_cast<size_t>(i)]);
      }
    } catch (...) {
      // The session computes inline from now on, where a failure is reported as any other.
      {
        std::lock_guard<std::mutex> lock(mu_);
        failed_ = true;
        under_way_k0_ = -1;
      }
      ready_.notify_one();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      under_way_k0_ = -1;
      if (b.generation != generation_) continue;  // restarted meanwhile
      queue_.push_back(std::move(b));
    }
    ready_.notify_one();
  }
}

template <typename T>
const T* FrameLookahead<T>::Get(double t_s) {
  const double kd = std::nearbyint(t_s / dt_);
  const long k = static_cast<long>(kd);
  if (!(kd >= 0.0) || static_cast<double>(k) * dt_ != t_s) {
    ++missed_;
    return nullptr;
  }
  auto in = [k](const Batch& b) { return k >= b.k0 && k < b.k0 + kBatchFrames; };
  if (!have_held_ || !in(held_)) {
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      while (!queue_.empty() && queue_.front().k0 + kBatchFrames <= k) {  // done with
        if (spare_.size() < kBatchesAhead) spare_.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
      if (!queue_.empty() && in(queue_.front())) break;
      if (failed_) {  // what the worker computed before it failed is served; nothing more
        ++missed_;
        return nullptr;
      }
      if (!queue_.empty()) {
        Restart(k);  // the first ready batch is past k: the frames jumped back
      } else {
        // The batches to come: the one under way (if of this generation) and those from
        // next_k_ on, as far as the worker may run ahead. A k elsewhere starts it again at k.
        const bool under_way = under_way_k0_ >= 0 && under_way_generation_ == generation_ &&
                               k >= under_way_k0_ && k < under_way_k0_ + kBatchFrames;
        const bool coming = k >= next_k_ && k < next_k_ + kBatchFrames * static_cast<long>(kBatchesAhead);
        if (!under_way && !coming) Restart(k);
      }
      work_.notify_one();  // the worker may be waiting for room that the loop above made
      ready_.wait(lock, [this] { return failed_ || !queue_.empty(); });
    }
    if (have_held_ && spare_.size() < kBatchesAhead) spare_.push_back(std::move(held_));
    held_ = std::move(queue_.front());
    queue_.pop_front();
    have_held_ = true;
    work_.notify_one();  // room for another batch
  }
  ++served_;
  const size_t i = static_cast<size_t>(k - held_.k0);
  // The next frame's value was written on the worker's core: ask for its lines now.
  if (i + 1 < held_.frames.size()) util::PrefetchLines(&held_.frames[i + 1], sizeof(T));
  return &held_.frames[i];
}

}  // namespace tiltops::util
