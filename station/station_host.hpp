// The host's side of the stations (issue 29): a Unix-domain socket in the run folder
// (station.sock, mode 0660: the owner and its group only) and one ConsoleController per
// attached station over the one ConsoleSession, with the role the host's AccessPolicy grants
// the peer. Everything is non-blocking and polled (the simulation never waits for a
// station): a station's keys go through its controller like the console's own; its screen is
// prepared on the host's thread (one view model for the stations that would make the same
// one), drawn on the screen worker's (screen_worker.hpp) at its size and sent as the rows
// that changed (canvas_codec.hpp), only when the previous frame has left (a station that
// does not read skips frames, never fills the host's memory). Garbage, an oversized length, a station that hangs up or is
// killed: that station is closed, and only it.
#pragma once

#include <poll.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "console/canvas.hpp"
#include "console/console_controller.hpp"
#include "station/access.hpp"
#include "station/protocol.hpp"
#include "station/screen_worker.hpp"

namespace tiltops::station {

// The socket's path: RUN_DIR/station.sock.
std::string SocketPathFor(const std::string& run_dir);

class StationHost {
 public:
  using Clock = std::chrono::steady_clock;

  // A station's screen goes out at most this often (10 a second; the session's frames come
  // 20 a second): a screen is for a person, and eight of them rendered every frame would
  // cost the host more than its simulation. A station's own key is answered at once.
  static constexpr std::chrono::milliseconds kScreenPeriod{100};

  // Listens on socket_path (a stale socket there is replaced; anything else is an error).
  // Throws std::invalid_argument for a path too long for a Unix socket, std::runtime_error
  // when the socket cannot be made. `clock` is the wall clock (the benchmark's is simulated).
  StationHost(console::ConsoleSession& session, std::string socket_path, AccessPolicy policy,
              std::function<Clock::time_point()> clock = [] { return Clock::now(); });
  // Stations are told the session ended; the socket is removed.
  ~StationHost();
  StationHost(const StationHost&) = delete;
  StationHost& operator=(const StationHost&) = delete;

  // Waits up to timeout_ms for a station's input (or `extra_fd` readable, -1 none), accepts,
  // reads and writes what is ready, then lets every station's console follow the session and
  // sends each changed screen. Returns true when extra_fd is readable.
  bool Poll(int timeout_ms, int extra_fd = -1);
  // Every station's console follows the session and gets its new screen (after a frame).
  void Refresh(Clock::time_point now);
  // Waits for the screens being drawn and sends them (tests, the benchmark).
  void Flush();
  // Seconds of CPU the screen worker's thread has spent drawing (the benchmark).
  double drawing_cpu_seconds() const { return worker_.cpu_seconds(); }
  // Says goodbye to every station (the session is over) and closes them.
  void CloseAll(const std::string& why);

  size_t stations() const;  // attached (past the hello)
  const std::string& socket_path() const { return path_; }

  struct Station;  // station_host.cpp

 private:
  void Accept();
  void Read(Station& s);
  void Write(Station& s);
  void Handle(Station& s, const nlohmann::json& m);
  void Hello(Station& s, const nlohmann::json& m);
  void Send(Station& s, const nlohmann::json& m);
  void SendFramed(Station& s, std::string message);  // a message framed (EncodeMessageText)
  void Close(Station& s, const std::string& why, bool tell);
  void Frame(Station& s, Clock::time_point now, std::vector<ScreenWorker::Job>& jobs);
  void Deliver();  // the screens the worker has drawn, to their stations

  console::ConsoleSession& session_;
  std::string path_;
  AccessPolicy policy_;
  std::function<Clock::time_point()> clock_;
  int listen_fd_ = -1;
  int next_id_ = 1;
  std::vector<std::unique_ptr<Station>> stations_;
  ScreenWorker worker_;  // last member: its thread stops before the stations go
};

}  // namespace tiltops::station
