// The part of a frame's service that depends on the time alone, computed ahead on a thread of
// its own (docs/design.md "The per-frame hot path").
//
// With the scenario's two-body ephemeris, where the satellite is, the Earth's rotation, the
// line of sight to the target and every station's look angles are functions of t: nothing
// the session does changes them. They are a third of the service monitor's work. Frames come
// at t = k·dt, so a worker can compute them for the frames to come while the session
// integrates, filters and records the present one. The worker runs the same function the
// session would run inline (ServiceMonitor::TimeGeometryAt), so a frame's numbers are the same
// bits either way; a time off the grid, or one the worker has not reached, is computed
// inline.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "control/service.hpp"

namespace tiltops::control {

class ServiceLookahead {
 public:
  // compute(t, out) fills `out` for time t; it must be a pure function of t (it runs on the
  // worker, in increasing t, restarted wherever the session's frames jump).
  using Compute = std::function<void(double t_s, TimeGeometry& out)>;
  // Frames at k·dt_s, the first batch from the frame at or after t_first_s.
  ServiceLookahead(double dt_s, double t_first_s, Compute compute);
  ~ServiceLookahead();
  ServiceLookahead(const ServiceLookahead&) = delete;
  ServiceLookahead& operator=(const ServiceLookahead&) = delete;

  // The geometry at t, or nullptr when t is not on the frame grid (then compute it inline).
  // Waits for the worker when it has not reached t yet. Valid until the next call.
  const TimeGeometry* Get(double t_s);

  // Frames served from the lookahead and frames that were not (tests, the design's numbers).
  long served() const { return served_; }
  long missed() const { return missed_; }

  static constexpr long kBatchFrames = 256;  // ≈ 8.5 min of 2-s frames a batch
  static constexpr size_t kBatchesAhead = 3;

 private:
  struct Batch {
    long k0 = 0;
    long generation = 0;
    std::vector<TimeGeometry> frames;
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

}  // namespace tiltops::control
