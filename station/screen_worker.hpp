// The stations' screens drawn off the session's thread (issue 29). The host prepares each
// station's frame on its own thread (ConsoleController::PrepareFrame: everything the screen
// shows, copied or shared read-only); this worker draws it into a canvas and writes the
// frame message (the rows that changed since the station's last screen), one job at a
// time, and wakes the host's poll through an eventfd when a screen is ready. The
// simulation's frame never waits for a station's drawing: a station whose last screen is
// still being drawn skips the next (StationHost::Frame).
#pragma once

#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "console/canvas.hpp"
#include "console/console_controller.hpp"

namespace tiltops::station {

class ScreenWorker {
 public:
  struct Job {
    std::string station;  // its id
    console::ConsoleController::PreparedFrame frame;
    std::optional<console::Canvas> before;  // what the station shows (none: a full frame)
  };
  struct Done {
    std::string station;
    console::ConsoleController::PreparedFrame frame;
    console::PanelMetrics metrics;
    console::Canvas canvas{1, 1};
    std::string message;  // the frame message, framed for the socket (protocol.hpp)
    int rows = 0;         // rows in it (0: nothing changed)
    std::string error;    // the screen could not be drawn or sent (the station is closed)
  };

  // Throws std::runtime_error when the eventfd cannot be made.
  ScreenWorker();
  ~ScreenWorker();  // the jobs not drawn are dropped
  ScreenWorker(const ScreenWorker&) = delete;
  ScreenWorker& operator=(const ScreenWorker&) = delete;

  void Submit(std::vector<Job> jobs);  // one wake-up for a pass's jobs
  // The screens drawn so far.
  std::vector<Done> Collect();
  // Reads the eventfd down (when the host's poll found it readable).
  void ClearWake();
  // Waits until every job submitted is drawn (tests, the benchmark, the host's goodbye).
  void WaitIdle();
  // Readable when a screen is ready (for the host's poll).
  int wake_fd() const { return wake_fd_; }
  // Seconds of this worker's thread CPU so far (the benchmark reports it).
  double cpu_seconds() const;

 private:
  void Run();

  int wake_fd_ = -1;
  mutable std::mutex mutex_;
  std::condition_variable work_, idle_;
  std::deque<Job> jobs_;
  std::vector<Done> done_;
  bool busy_ = false, stop_ = false;
  double cpu_s_ = 0.0;
  std::thread thread_;
};

}  // namespace tiltops::station
