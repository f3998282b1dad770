#include "control/service_lookahead.hpp"

#include <pthread.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace tiltops::control {

ServiceLookahead::ServiceLookahead(double dt_s, double t_first_s, Compute compute)
    : dt_(dt_s), compute_(std::move(compute)) {
  next_k_ = std::max(0L, static_cast<long>(std::ceil(t_first_s / dt_s)));
  thread_ = std::thread([this] { Run(); });
}

ServiceLookahead::~ServiceLookahead() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  work_.notify_one();
  thread_.join();
}

void ServiceLookahead::Restart(long k) {
  queue_.clear();
  next_k_ = k;
  ++generation_;  // a batch the worker is computing now is dropped when it is done
  work_.notify_one();
}

void ServiceLookahead::Run() {
  pthread_setname_np(pthread_self(), "tiltops-geom");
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

const TimeGeometry* ServiceLookahead::Get(double t_s) {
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
  return &held_.frames[static_cast<size_t>(k - held_.k0)];
}

}  // namespace tiltops::control
