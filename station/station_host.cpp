#include "station/station_host.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "console/view_cache.hpp"
#include "console/keys.hpp"
#include "station/canvas_codec.hpp"
#include "util/echo_value.hpp"

namespace tiltops::station {
namespace {

constexpr std::size_t kReadChunk = 64 * 1024;
constexpr int kReadsPerPoll = 8;                             // a flooding station cannot starve the others
constexpr std::size_t kMaxQueuedBytes = 8 * kMaxMessageBytes;  // a station that does not read is closed
constexpr std::chrono::seconds kHelloWithin{10};

}  // namespace

struct StationHost::Station {
  int fd = -1;
  Peer peer;
  std::string id;
  MessageReader reader;
  std::string out;
  std::size_t out_at = 0;
  std::unique_ptr<console::ConsoleController> ui;  // after a granted hello
  int width = 80, height = 24;
  std::optional<console::Canvas> sent;  // what the station shows
  bool closed = false;
  bool typed = false;  // a key (or a new size) since its last screen: the next one at once
  bool drawing = false;  // a screen of it is with the worker
  Clock::time_point connected{}, last_screen{};
  std::string who() const {
    return fmt::format("station {} ({}{})", id, peer.user, ui ? ", " + std::string(console::RoleName(ui->identity().role)) : "");
  }
};

std::string SocketPathFor(const std::string& run_dir) { return run_dir + "/station.sock"; }

StationHost::StationHost(console::ConsoleSession& session, std::string socket_path, AccessPolicy policy,
                         std::function<Clock::time_point()> clock)
    : session_(session), path_(std::move(socket_path)), policy_(std::move(policy)), clock_(std::move(clock)) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path_.size() >= sizeof addr.sun_path) {
    throw std::invalid_argument(fmt::format("serve: the station socket {} is {} bytes; a Unix socket's path holds at most {}: "
                                            "use a shorter --out",
                                            util::EchoPath(path_), path_.size(), sizeof addr.sun_path - 1));
  }
  std::memcpy(addr.sun_path, path_.c_str(), path_.size() + 1);
  struct stat st{};
  if (lstat(path_.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      throw std::invalid_argument(fmt::format("serve: {} exists and is not a socket", util::EchoPath(path_)));
    }
    ::unlink(path_.c_str());  // a socket left by a host that was killed
  }
  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error(std::string("serve: socket: ") + std::strerror(errno));
  // The owner and its group only, from the moment the socket exists.
  const mode_t old = ::umask(0117);
  const int bound = ::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  const int bind_errno = errno;
  ::umask(old);
  if (bound != 0 || ::chmod(path_.c_str(), 0660) != 0 || ::listen(listen_fd_, 16) != 0) {
    const int e = bound != 0 ? bind_errno : errno;
    ::close(listen_fd_);
    throw std::runtime_error(fmt::format("serve: the station socket {}: {}", util::EchoPath(path_), std::strerror(e)));
  }
}

StationHost::~StationHost() {
  CloseAll("the session ended");
  if (listen_fd_ >= 0) ::close(listen_fd_);
  ::unlink(path_.c_str());
}

size_t StationHost::stations() const {
  return static_cast<size_t>(std::count_if(stations_.begin(), stations_.end(),
                                           [](const auto& s) { return !s->closed && s->ui != nullptr; }));
}

bool StationHost::Poll(int timeout_ms, int extra_fd) {
  std::vector<pollfd> fds;
  fds.push_back({listen_fd_, POLLIN, 0});
  const size_t n = stations_.size();
  for (const auto& s : stations_) {
    const auto events = static_cast<short>(POLLIN | (s->out_at < s->out.size() ? POLLOUT : 0));
    fds.push_back({s->fd, events, 0});
  }
  fds.push_back({worker_.wake_fd(), POLLIN, 0});
  if (extra_fd >= 0) fds.push_back({extra_fd, POLLIN, 0});
  const int ready = ::poll(fds.data(), fds.size(), timeout_ms);
  bool extra = false;
  if (ready > 0) {
    for (size_t i = 0; i < n; ++i) {
      Station& s = *stations_[i];
      const short r = fds[i + 1].revents;
      if (!s.closed && (r & (POLLIN | POLLHUP | POLLERR)) != 0) Read(s);
      if (!s.closed && (r & POLLOUT) != 0) Write(s);
    }
    if ((fds[0].revents & POLLIN) != 0) Accept();
    if ((fds[n + 1].revents & POLLIN) != 0) worker_.ClearWake();
    extra = extra_fd >= 0 && (fds.back().revents & (POLLIN | POLLHUP)) != 0;
  }
  Refresh(clock_());
  return extra;
}

void StationHost::Refresh(Clock::time_point now) {
  Deliver();
  // One pass: the session does not change until it ends, so stations that would make the
  // same view model share one.
  const console::ViewCache::Pass pass(session_.view_cache());
  std::vector<ScreenWorker::Job> jobs;
  for (const auto& s : stations_) {
    if (s->closed) continue;
    if (s->ui == nullptr) {
      if (now - s->connected > kHelloWithin) Close(*s, "no hello within 10 s", true);
      continue;
    }
    Frame(*s, now, jobs);
  }
  worker_.Submit(std::move(jobs));
  std::erase_if(stations_, [](const auto& s) { return s->closed; });
}

void StationHost::Accept() {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN: no more (or a transient error: the next poll tries again)
    auto s = std::make_unique<Station>();
    s->fd = fd;
    s->id = std::to_string(next_id_++);
    s->connected = clock_();
    try {
      s->peer = PeerOf(fd);
    } catch (const std::runtime_error&) {
      ::close(fd);
      continue;
    }
    stations_.push_back(std::move(s));
  }
}

void StationHost::Read(Station& s) {
  std::array<char, kReadChunk> buf{};
  for (int i = 0; i < kReadsPerPoll && !s.closed; ++i) {
    const ssize_t got = ::recv(s.fd, buf.data(), buf.size(), MSG_DONTWAIT);
    if (got > 0) {
      s.reader.Feed(std::string_view(buf.data(), static_cast<size_t>(got)));
      while (!s.closed) {
        std::optional<nlohmann::json> m = s.reader.Next();
        if (!m) break;
        try {
          Handle(s, *m);
        } catch (const std::invalid_argument& e) {
          Close(s, e.what(), true);
        }
      }
      if (!s.closed && s.reader.broken()) Close(s, s.reader.error(), true);
      continue;
    }
    if (got == 0) {
      Close(s, s.reader.buffered() > 0 ? "hung up in the middle of a message" : "hung up", false);
    } else if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      Close(s, std::string("read: ") + std::strerror(errno), false);
    }
    return;
  }
}

void StationHost::Write(Station& s) {
  while (s.out_at < s.out.size()) {
    const ssize_t put = ::send(s.fd, s.out.data() + s.out_at, s.out.size() - s.out_at, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (put > 0) {
      s.out_at += static_cast<size_t>(put);
      continue;
    }
    if (put < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;
    Close(s, std::string("write: ") + std::strerror(errno), false);
    return;
  }
  s.out.clear();
  s.out_at = 0;
}

void StationHost::Send(Station& s, const nlohmann::json& m) { SendFramed(s, EncodeMessage(m)); }

void StationHost::SendFramed(Station& s, std::string message) {
  if (s.closed) return;
  if (s.out.empty()) {
    s.out = std::move(message);
  } else {
    s.out += message;
  }
  if (s.out.size() - s.out_at > kMaxQueuedBytes) {
    Close(s, "does not read what the host sends", false);
    return;
  }
  Write(s);
}

void StationHost::Close(Station& s, const std::string& why, bool tell) {
  if (s.closed) return;
  if (tell) {
    s.out += EncodeMessage({{"type", s.ui ? "bye" : "refused"}, {"message", why}});
    Write(s);  // what the socket takes now; the rest is lost with the station
  }
  if (s.ui != nullptr) {
    session_.session().Log(control::EventKind::kInfo, "station", s.who() + " left: " + why);
  }
  s.closed = true;
  ::close(s.fd);
  s.fd = -1;
  s.ui.reset();
}

void StationHost::Flush() {
  worker_.WaitIdle();
  Deliver();
}

void StationHost::Deliver() {
  for (ScreenWorker::Done& d : worker_.Collect()) {
    const auto at = std::find_if(stations_.begin(), stations_.end(),
                                 [&](const auto& s) { return s->id == d.station && !s->closed; });
    if (at == stations_.end()) continue;  // it left while its screen was drawn
    Station& s = **at;
    s.drawing = false;
    if (!d.error.empty()) {
      Close(s, d.error, true);
      continue;
    }
    if (s.ui == nullptr || d.canvas.width() != s.width || d.canvas.height() != s.height) {
      s.sent.reset();  // resized meanwhile: a full frame next
      continue;
    }
    s.ui->FrameShown(d.frame, d.metrics);
    if (d.rows > 0) SendFramed(s, std::move(d.message));
    if (!s.closed) s.sent = std::move(d.canvas);
  }
}

void StationHost::CloseAll(const std::string& why) {
  for (const auto& s : stations_) Close(*s, why, true);
  stations_.clear();
}

void StationHost::Handle(Station& s, const nlohmann::json& m) {
  const std::string& type = m["type"].get_ref<const std::string&>();
  if (s.ui == nullptr) {
    if (type != "hello") throw std::invalid_argument("the first message must be a hello, got " + util::EchoValue(type));
    Hello(s, m);
    return;
  }
  if (type == "key") {
    const int k = IntField(m, "key", 0, console::key::kNamed + 64);
    (void)s.ui->HandleKey(k);
    s.typed = true;
    if (s.ui->quit()) Close(s, "detached", true);
  } else if (type == "size") {
    s.width = IntField(m, "width", 1, kMaxScreenWidth);
    s.height = IntField(m, "height", 1, kMaxScreenHeight);
    s.sent.reset();  // a full frame at the new size
    s.typed = true;
  } else {
    throw std::invalid_argument("unknown station message type " + util::EchoValue(type));
  }
}

void StationHost::Hello(Station& s, const nlohmann::json& m) {
  const int version = IntField(m, "version", 0, 1 << 30);
  if (version != kProtocolVersion) {
    throw std::invalid_argument(fmt::format("protocol version {}; this host speaks {}", version, kProtocolVersion));
  }
  const std::string asked_text = StringField(m, "role");
  console::Role asked = console::Role::kObserver;
  if (!console::ParseRole(asked_text, asked)) {
    throw std::invalid_argument("role " + util::EchoValue(asked_text) + ": expected instructor, operator or observer");
  }
  s.width = IntField(m, "width", 1, kMaxScreenWidth);
  s.height = IntField(m, "height", 1, kMaxScreenHeight);
  const bool utf8 = m.contains("utf8") && m["utf8"].is_boolean() && m["utf8"].get<bool>();
  // The kernel's word on who this is, never the hello's.
  const AccessPolicy::Decision d = policy_.Decide(s.peer, asked);
  if (!d.granted) {
    session_.session().Log(control::EventKind::kInfo, "station",
                           fmt::format("refused station {}: {}", s.id, d.message));
    Close(s, d.message, true);
    return;
  }
  s.ui = std::make_unique<console::ConsoleController>(session_,
                                                      console::StationIdentity{s.peer.user, s.id, d.role});
  s.ui->set_utf8(utf8);
  Send(s, {{"type", "welcome"},
           {"version", kProtocolVersion},
           {"role", console::RoleName(d.role)},
           {"user", s.peer.user},
           {"station", s.id}});
  session_.session().Log(control::EventKind::kInfo, "station", s.who() + " attached");
}

void StationHost::Frame(Station& s, Clock::time_point now, std::vector<ScreenWorker::Job>& jobs) {
  s.ui->Tick(now);
  if (s.drawing) return;                // its last screen is still being drawn: this one is skipped
  if (s.out_at < s.out.size()) return;  // the last frame has not left: this one is skipped
  if (s.sent && !s.ui->dirty()) return;
  if (s.sent && !s.typed && now - s.last_screen < kScreenPeriod) return;  // the next one, then
  s.typed = false;
  s.last_screen = now;
  s.drawing = true;
  // What it shows goes with the job (the frame is what changed since) and comes back drawn.
  jobs.push_back({s.id, s.ui->PrepareFrame(s.width, s.height), std::exchange(s.sent, std::nullopt)});
}

}  // namespace tiltops::station
