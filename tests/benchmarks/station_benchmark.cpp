// Google Benchmark of the station host (issue 29): one host frame — the session advanced by
// a frame's simulated time (60 s: 20 frames/s at 1200x), then every attached station's
// console follows it, renders its 120x40 screen, and the changed rows go out on its socket
// (in-process clients read them) — with 0 and 8 stations attached, 4 operators and 4
// observers. The CPU of an idle station (the client) is measured in tests/cli/stations_test.sh.
// Run: build/tests/tiltops_station_benchmarks
#include <benchmark/benchmark.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "console/console_session.hpp"
#include "station/protocol.hpp"
#include "station/station_host.hpp"

namespace {

using namespace tiltops;

int Connect(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) std::abort();
  return fd;
}

size_t Drain(int fd) {
  std::array<char, 65536> buf{};
  size_t n = 0;
  for (ssize_t got; (got = ::recv(fd, buf.data(), buf.size(), MSG_DONTWAIT)) > 0;) n += static_cast<size_t>(got);
  return n;
}

void HostFrame(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / ("tiltops-station-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  console::ConsoleOptions o;
  o.scenario_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";
  o.procedure_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/daily_plan.lua";
  o.out_dir = (dir / "run").string();
  {
    console::ConsoleSession session(o);
    // The host's wall clock, simulated: each iteration is one frame, 50 ms after the last
    // (20 frames a second, as the console and `serve` run), however fast it computes: the
    // stations' screens go out at their rate (StationHost::kScreenPeriod), not once per
    // iteration of a loop that runs faster than a person could read.
    station::StationHost::Clock::time_point now = station::StationHost::Clock::now();
    station::StationHost host(session, station::SocketPathFor(o.out_dir), station::AccessPolicy(::getuid(), {}, {}, {}),
                              [&now] { return now; });
    std::vector<int> clients;
    for (int i = 0; i < state.range(0); ++i) {
      clients.push_back(Connect(host.socket_path()));
      const std::string hello = station::EncodeMessage({{"type", "hello"},
                                                        {"version", station::kProtocolVersion},
                                                        {"role", i % 2 == 0 ? "operator" : "observer"},
                                                        {"width", 120},
                                                        {"height", 40}});
      (void)::send(clients.back(), hello.data(), hello.size(), MSG_NOSIGNAL);
    }
    for (int i = 0; i < 5; ++i) {
      now += std::chrono::milliseconds(50);
      host.Poll(5);
    }
    session.AdvanceTo(3600.0);
    size_t bytes = 0;
    host.Flush();
    const double drawn0 = host.drawing_cpu_seconds();
    for (auto _ : state) {
      now += std::chrono::milliseconds(50);
      session.AdvanceTo(session.session().time() + 60.0);
      host.Poll(0);
      state.PauseTiming();
      // The screens are drawn on the host's screen worker, beside the session's thread: its
      // time is not the frame's (drawing_ms_per_frame says how much it is).
      host.Flush();
      for (const int fd : clients) bytes += Drain(fd);
      state.ResumeTiming();
    }
    state.counters["stations"] = static_cast<double>(host.stations());
    state.counters["drawing_ms_per_frame"] =
        1e3 * (host.drawing_cpu_seconds() - drawn0) / static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
    state.counters["bytes_per_station_frame"] =
        clients.empty() ? 0.0 : static_cast<double>(bytes) / static_cast<double>(state.iterations() * clients.size());
    for (const int fd : clients) ::close(fd);
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(HostFrame)->Arg(0)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
