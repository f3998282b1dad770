// The station's loop: poll the socket and the terminal (no busy loop: an idle station sleeps
// in poll), draw the newest screen once per batch of frames, send every key as it comes.
#include "station/station_client.hpp"

#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <clocale>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "console/station_role.hpp"
#include "console/terminal.hpp"
#include "scripting/signal_guard.hpp"
#include "station/canvas_codec.hpp"
#include "station/protocol.hpp"
#include "station/station_host.hpp"
#include "util/echo_value.hpp"

namespace tiltops::station {
namespace {

constexpr int kIdleWait_ms = 500;  // signals are seen within this
constexpr int kWelcomeWait_ms = 10000;

class Socket {
 public:
  explicit Socket(int fd) : fd_(fd) {}
  ~Socket() { ::close(fd_); }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  int fd() const { return fd_; }

 private:
  int fd_;
};

std::string SocketPath(const std::string& target) {
  struct stat st{};
  if (::stat(target.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return SocketPathFor(target);
  return target;
}

int Connect(const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof addr.sun_path) {
    throw std::invalid_argument(fmt::format("attach: {} is too long for a Unix socket's path", util::EchoPath(path)));
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("attach: socket: ") + std::strerror(errno));
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::invalid_argument(fmt::format("attach: cannot connect to {}: {} (is `tiltops serve` running there?)",
                                            util::EchoPath(path), std::strerror(e)));
  }
  return fd;
}

void SendAll(int fd, const nlohmann::json& m) {
  const std::string bytes = EncodeMessage(m);
  size_t at = 0;
  while (at < bytes.size()) {
    const ssize_t put = ::send(fd, bytes.data() + at, bytes.size() - at, MSG_NOSIGNAL);
    if (put < 0 && errno == EINTR) continue;
    if (put <= 0) throw std::runtime_error(std::string("the host's socket: ") + std::strerror(errno));
    at += static_cast<size_t>(put);
  }
}

// Reads what the socket has (waiting up to wait_ms): false when the host hung up.
bool Receive(int fd, MessageReader& reader, int wait_ms) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, wait_ms) <= 0) return true;
  std::array<char, 64 * 1024> buf{};
  const ssize_t got = ::recv(fd, buf.data(), buf.size(), MSG_DONTWAIT);
  if (got == 0) return false;
  if (got < 0) return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
  reader.Feed(std::string_view(buf.data(), static_cast<size_t>(got)));
  return true;
}

void TerminalSize(int& w, int& h) {
  winsize ws{};
  w = 80;
  h = 24;
  if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 && ws.ws_row > 0) {
    w = std::min<int>(ws.ws_col, kMaxScreenWidth);
    h = std::min<int>(ws.ws_row, kMaxScreenHeight);
  }
}

nlohmann::json SizeMessage(const console::Terminal& term) {
  return {{"type", "size"},
          {"width", std::clamp(term.width(), 1, kMaxScreenWidth)},
          {"height", std::clamp(term.height(), 1, kMaxScreenHeight)}};
}

}  // namespace

int RunAttach(const std::string& target, const std::string& role) {
  console::Role asked = console::Role::kObserver;
  if (!console::ParseRole(role, asked)) {
    throw std::invalid_argument("attach: --role " + util::EchoValue(role) + ": expected instructor, operator or observer");
  }
  if (::isatty(STDIN_FILENO) == 0 || ::isatty(STDOUT_FILENO) == 0) {
    throw std::invalid_argument("attach: needs a terminal (from another machine: ssh -t HOST tiltops attach ...)");
  }
  const std::string path = SocketPath(target);
  const Socket sock(Connect(path));
  int w = 0, h = 0;
  TerminalSize(w, h);
  std::setlocale(LC_ALL, "");  // as the terminal will: LocaleIsUtf8 reads the C library's locale
  SendAll(sock.fd(), {{"type", "hello"}, {"version", kProtocolVersion}, {"role", role}, {"width", w}, {"height", h},
                      {"utf8", console::LocaleIsUtf8()}});
  // The host's answer, before the terminal is taken: a refusal is printed as a line.
  MessageReader reader;
  std::optional<nlohmann::json> first;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kWelcomeWait_ms);
  while (!(first = reader.Next()) && !reader.broken() && std::chrono::steady_clock::now() < deadline) {
    if (!Receive(sock.fd(), reader, 200)) break;
  }
  if (!first) {
    std::fprintf(stderr, "tiltops attach: %s: no answer from the host%s\n", util::EchoPath(path).c_str(),
                 reader.broken() ? (": " + reader.error()).c_str() : "");
    return 1;
  }
  const std::string type = (*first)["type"].get<std::string>();
  if (type != "welcome") {
    const std::string why = first->contains("message") && (*first)["message"].is_string()
                                ? (*first)["message"].get<std::string>()
                                : type;
    std::fprintf(stderr, "tiltops attach: refused: %s\n", why.c_str());
    return kExitRefused;
  }
  const std::string granted = first->value("role", std::string("?")), station = first->value("station", std::string("?"));

  scripting::SignalGuard signals;
  std::string goodbye;
  bool lost = false;
  {
    console::Terminal term;
    console::Canvas canvas(1, 1);
    bool have = false;
    SendAll(sock.fd(), SizeMessage(term));
    while (goodbye.empty() && !lost && scripting::SignalGuard::received() == 0) {
      std::array<pollfd, 2> fds{{{sock.fd(), POLLIN, 0}, {STDIN_FILENO, POLLIN, 0}}};
      const int ready = ::poll(fds.data(), fds.size(), kIdleWait_ms);
      // A key, or a signal (SIGWINCH: curses reports the resize as a key).
      if (ready < 0 || (fds[1].revents & POLLIN) != 0) {
        for (int k = term.ReadKey(0); k != console::key::kNone; k = term.ReadKey(0)) {
          if (k == console::key::kResize) {
            term.Invalidate();
            SendAll(sock.fd(), SizeMessage(term));
          } else {
            SendAll(sock.fd(), {{"type", "key"}, {"key", k}});
          }
        }
      }
      if (ready > 0 && (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
        lost = !Receive(sock.fd(), reader, 0);
        bool drawn = false;
        while (std::optional<nlohmann::json> m = reader.Next()) {
          const std::string t = (*m)["type"].get<std::string>();
          if (t == "frame") {
            ApplyFrame(*m, canvas);
            drawn = have = true;
          } else if (t == "bye") {
            goodbye = m->value("message", std::string("the host closed the station"));
          }
        }
        if (reader.broken()) {
          goodbye = "the host sent " + reader.error();
          lost = true;
        }
        if (drawn && have) term.Draw(canvas);
      }
    }
    term.Restore();
  }
  if (scripting::SignalGuard::received() != 0) goodbye = "stopped by a signal";
  if (lost && goodbye.empty()) {
    std::fprintf(stderr, "tiltops attach: the host closed the connection (station %s, %s)\n", station.c_str(),
                 granted.c_str());
    return 1;
  }
  std::printf("station %s (%s) left %s: %s\n", station.c_str(), granted.c_str(), util::EchoPath(path).c_str(),
              goodbye.c_str());
  return lost ? 1 : 0;
}

}  // namespace tiltops::station
