#include "station/screen_worker.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <utility>

#include "station/canvas_codec.hpp"
#include "station/protocol.hpp"

namespace tiltops::station {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

ScreenWorker::ScreenWorker() {
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw std::runtime_error(std::string("serve: eventfd: ") + std::strerror(errno));
  thread_ = std::thread([this] { Run(); });
}

ScreenWorker::~ScreenWorker() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    jobs_.clear();
  }
  work_.notify_all();
  thread_.join();
  ::close(wake_fd_);
}

void ScreenWorker::Submit(std::vector<Job> jobs) {
  if (jobs.empty()) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (Job& j : jobs) jobs_.push_back(std::move(j));
  }
  work_.notify_one();
}

std::vector<ScreenWorker::Done> ScreenWorker::Collect() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(done_, {});
}

void ScreenWorker::ClearWake() {
  std::uint64_t n = 0;
  (void)!::read(wake_fd_, &n, sizeof n);  // EAGAIN when another read took it: fine
}

void ScreenWorker::WaitIdle() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return jobs_.empty() && !busy_; });
}

double ScreenWorker::cpu_seconds() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return cpu_s_;
}

void ScreenWorker::Run() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (stop_) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
      busy_ = true;
    }
    const double t0 = ThreadCpuSeconds();
    Done d;
    d.station = std::move(job.station);
    try {
      d.canvas = console::Canvas(job.frame.width, job.frame.height);
      d.metrics = console::ConsoleController::DrawFrame(job.frame, d.canvas);
      d.message = EncodeMessageText(EncodeFrameText(d.canvas, job.before ? &*job.before : nullptr, &d.rows));
    } catch (const std::exception& e) {  // a frame beyond the message bound, memory: that station only
      d.error = std::string("its screen: ") + e.what();
      d.rows = 0;
    }
    d.frame = std::move(job.frame);
    const double spent = ThreadCpuSeconds() - t0;
    bool idle = false;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      done_.push_back(std::move(d));
      busy_ = false;
      cpu_s_ += spent;
      idle = jobs_.empty();
    }
    if (idle) {  // the pass is drawn: one wake-up for the host, and for WaitIdle
      idle_.notify_all();
      const std::uint64_t one = 1;
      (void)!::write(wake_fd_, &one, sizeof one);
    }
  }
}

}  // namespace tiltops::station
