// One thread that runs `write(batch)` for every batch handed to it, in the order handed
// over: the output stages beside the session (telemetry.csv, persistence/telemetry_writer.hpp;
// the journal's transactions, persistence/journal.hpp). Until Start(), Submit writes at once.
// Bounded: Submit waits while `max_queued` batches are waiting. A written batch comes back
// through TakeWritten where asked for (contents and all, for the caller to clear): refilling its buffers
// instead of fresh ones saves the first-touch page faults of a new allocation, which cost
// about 16 µs per 4-KiB page on the project machine.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "util/cores.hpp"

namespace tiltops::persistence {

template <typename Batch>
class BatchWorker {
 public:
  // `name`: the thread's, as `top -H` and perf show it (at most 15 characters).
  // Inline until Start().
  // `keep_written`: how many written batches to keep for TakeWritten.
  BatchWorker(const char* name, size_t max_queued, std::function<void(Batch&)> write, size_t keep_written = 0)
      : name_(name), max_queued_(max_queued), keep_written_(keep_written), write_(std::move(write)) {}
  ~BatchWorker() { Stop(); }
  BatchWorker(const BatchWorker&) = delete;
  BatchWorker& operator=(const BatchWorker&) = delete;

  bool threaded() const { return thread_.joinable(); }
  void Start() {
    if (!threaded()) thread_ = std::thread([this] { Run(); });
  }

  void Submit(Batch batch) {
    if (!threaded()) {
      write_(batch);
      return;
    }
    {
      std::unique_lock<std::mutex> lock(mu_);
      done_.wait(lock, [this] { return queue_.size() < max_queued_; });
      queue_.push_back(std::move(batch));
      ++submitted_;
    }
    work_.notify_one();
  }

  // A batch that has been written, if one is waiting (false otherwise, and inline).
  bool TakeWritten(Batch& out) {
    if (!threaded()) return false;
    std::lock_guard<std::mutex> lock(mu_);
    if (written_.empty()) return false;
    out = std::move(written_.back());
    written_.pop_back();
    return true;
  }

  // Until every batch handed over is written.
  void Wait() const {
    if (!threaded()) return;
    std::unique_lock<std::mutex> lock(mu_);
    done_.wait(lock, [this] { return completed_ == submitted_; });
  }

  // Writes what is left and joins the thread (before what `write` uses goes away).
  void Stop() {
    if (!threaded()) return;
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    work_.notify_one();
    thread_.join();
  }

 private:
  void Run() {
    util::BecomeHelperThread(name_);
    for (;;) {
      Batch batch;
      {
        std::unique_lock<std::mutex> lock(mu_);
        work_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopped, and nothing left
        batch = std::move(queue_.front());
        queue_.pop_front();
      }
      done_.notify_all();  // room in the queue
      write_(batch);
      {
        std::lock_guard<std::mutex> lock(mu_);
        ++completed_;
        if (written_.size() < keep_written_) written_.push_back(std::move(batch));
      }
      done_.notify_all();
    }
  }

  const char* const name_;
  const size_t max_queued_;
  const size_t keep_written_;
  std::function<void(Batch&)> write_;
  mutable std::mutex mu_;
  mutable std::condition_variable work_, done_;
  std::deque<Batch> queue_;
  std::vector<Batch> written_;  // at most keep_written_, for TakeWritten
  long submitted_ = 0, completed_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace tiltops::persistence
