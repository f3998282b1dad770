// Facts about the station host (station/station_host.cpp), in one process over its real
// socket: the role is the one the host maps from the kernel's peer credentials, never the
// hello's; an observer's inputs and an operator's clock keys are refused, shown to that
// station and logged with user and station; who paused is on every screen; an operator's
// station never receives a truth cell or a fault's name while the instructor's shows them;
// garbage, a 100-MiB length, a truncated message and a station that vanishes close only
// that station.
#include "station/station_host.hpp"

#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstring>
#include <functional>
#include <memory>
#include <string>

#include "console/console_session.hpp"
#include "console/keys.hpp"
#include "scratch_dir.hpp"
#include "station/canvas_codec.hpp"

namespace tiltops::station {
namespace {

bool Contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// The hosts' wall clock here: each poll of Pump is 50 ms after the last (a frame at 20 a
// second), so that screens go out at their rate however fast the test runs.
StationHost::Clock::time_point g_now = StationHost::Clock::now();
std::function<StationHost::Clock::time_point()> TestClock() {
  return [] { return g_now; };
}

std::string Dir(const std::string& name) {
  const auto d = testing::ProcessScratch("st") / name;
  std::filesystem::create_directories(d);
  return d.string();
}

console::ConsoleOptions Options(const std::string& dir) {
  console::ConsoleOptions o;
  o.scenario_path = std::string(TILTOPS_SOURCE_DIR) + "/procedures/scenarios/koreasat_i2.lua";
  o.no_procedure = true;
  o.out_dir = dir;
  return o;
}

// A station's end of the socket, read without blocking.
class Client {
 public:
  explicit Client(const std::string& path) {
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
    EXPECT_EQ(::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0) << std::strerror(errno);
  }
  ~Client() { Vanish(); }
  void Vanish() {  // as kill -9 leaves it: the socket just closes
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  void Raw(const std::string& bytes) { ASSERT_EQ(::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL), static_cast<ssize_t>(bytes.size())); }
  void Send(const nlohmann::json& m) { Raw(EncodeMessage(m)); }
  void Hello(const std::string& role, int w = 120, int h = 40) {
    Send({{"type", "hello"}, {"version", kProtocolVersion}, {"role", role}, {"width", w}, {"height", h}, {"utf8", true}});
  }
  void Key(int k) { Send({{"type", "key"}, {"key", k}}); }
  void Type(const std::string& text) {
    for (const char c : text) Key(c == '\n' ? console::key::kEnter : static_cast<unsigned char>(c));
  }
  void Drain() {
    std::array<char, 65536> buf{};
    for (;;) {
      const ssize_t got = fd_ < 0 ? -1 : ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
      if (got == 0) closed = true;
      if (got <= 0) break;
      reader_.Feed(std::string_view(buf.data(), static_cast<size_t>(got)));
    }
    while (auto m = reader_.Next()) {
      if ((*m)["type"] == "frame") {
        ApplyFrame(*m, screen);
        ++frames;
        for (int y = 0; y < screen.height(); ++y) {
          for (int x = 0; x < screen.width(); ++x) truth_cells += screen.at(x, y).style == console::Style::kTruth ? 1 : 0;
        }
        seen += screen.Text() + "\n";
      } else {
        last = *m;
      }
    }
  }
  console::Canvas screen{1, 1};
  nlohmann::json last;  // the last message that is not a frame
  int frames = 0;
  long truth_cells = 0;
  std::string seen;  // every frame's text
  bool closed = false;

 private:
  int fd_ = -1;
  MessageReader reader_;
};

template <typename... C>
void Pump(StationHost& host, C&... clients) {
  for (int i = 0; i < 6; ++i) {
    g_now += std::chrono::milliseconds(50);
    host.Poll(5);
    (clients.Drain(), ...);
  }
  host.Flush();  // the screens still being drawn
  (clients.Drain(), ...);
}

std::string Events(const console::ConsoleSession& s) {
  std::string out;
  for (const control::Event& e : s.session().events().retained()) out += e.text + "\n";
  return out;
}

TEST(StationHost, TheRoleIsTheHostsMappingOfThePeerNotTheHellosClaim) {
  const std::string dir = Dir("roles");
  console::ConsoleSession session(Options(dir));
  const std::string me = UserName(::getuid());
  // We are not the owner here, only a listed observer.
  StationHost host(session, SocketPathFor(dir), AccessPolicy(::getuid() + 4242, {}, {}, {me}), TestClock());
  Client claims(host.socket_path()), asks_operator(host.socket_path()), observer(host.socket_path());
  claims.Hello("instructor");
  asks_operator.Hello("operator");
  observer.Hello("observer");
  Pump(host, claims, asks_operator, observer);
  EXPECT_EQ(claims.last["type"], "refused");
  EXPECT_TRUE(Contains(claims.last["message"].get<std::string>(), "observer at most, not as instructor")) << claims.last;
  EXPECT_TRUE(claims.closed);
  EXPECT_EQ(asks_operator.last["type"], "refused");
  EXPECT_EQ(observer.last["type"], "welcome");
  EXPECT_EQ(observer.last["role"], "observer");
  EXPECT_EQ(observer.last["user"], me) << "the user is the kernel's";
  EXPECT_EQ(host.stations(), 1u);
  EXPECT_TRUE(Contains(Events(session), "refused station 1: " + me + " may attach as observer at most")) << Events(session);

  // Nobody listed, not the owner: nobody is let in.
  const std::string dir2 = Dir("nobody");
  console::ConsoleSession s2(Options(dir2));
  StationHost closed_host(s2, SocketPathFor(dir2), AccessPolicy(::getuid() + 4242, {}, {}, {}));
  Client c(closed_host.socket_path());
  c.Hello("observer");
  Pump(closed_host, c);
  EXPECT_EQ(c.last["type"], "refused");
  EXPECT_TRUE(Contains(c.last["message"].get<std::string>(), "may not attach")) << c.last;
}

TEST(StationHost, RolesAreHeldByTheHostAndWhoPausedIsOnEveryScreen) {
  const std::string dir = Dir("clock");
  console::ConsoleSession session(Options(dir));
  session.Pause("the host");
  StationHost host(session, SocketPathFor(dir), AccessPolicy(::getuid(), {}, {}, {}), TestClock());
  Client ins(host.socket_path()), op(host.socket_path()), obs(host.socket_path());
  ins.Hello("instructor");
  op.Hello("operator");
  obs.Hello("observer");
  Pump(host, ins, op, obs);
  ASSERT_EQ(host.stations(), 3u);
  const std::string me = UserName(::getuid());
  // The observer: nothing it sends reaches the session.
  obs.Key(' ');
  obs.Type(":note from the observer\n");
  Pump(host, ins, op, obs);
  EXPECT_FALSE(session.running());
  EXPECT_TRUE(session.session().operator_inputs().empty());
  EXPECT_TRUE(Contains(obs.screen.Text(), "refused")) << obs.screen.Text();
  EXPECT_TRUE(Contains(Events(session), "refused an operator input from " + me + " (observer) at station 3: note from the observer"))
      << Events(session);
  // The operator: operator lines yes (journaled with station and user), the clock no.
  op.Key(' ');
  op.Type(":note from the operator\n");
  Pump(host, ins, op, obs);
  EXPECT_FALSE(session.running());
  EXPECT_TRUE(Contains(Events(session), "refused the clock from " + me + " (operator) at station 2: run"));
  ASSERT_EQ(session.session().operator_inputs().size(), 1u);
  EXPECT_EQ(session.session().operator_inputs()[0].second, "note from the operator");
  const control::Session::Origin& o = session.session().operator_input_origins()[0];
  EXPECT_EQ(o.station, "2");
  EXPECT_EQ(o.user, me);
  EXPECT_EQ(o.role, "operator");
  // The instructor's clock; every station's header says who paused it.
  const int f0 = ins.frames;
  ins.Key(' ');
  Pump(host, ins, op, obs);
  EXPECT_TRUE(session.running());
  EXPECT_GT(ins.frames, f0) << ins.screen.RowText(1);
  EXPECT_TRUE(Contains(ins.screen.RowText(1), "RUN")) << ins.screen.Text();
  ins.Key(' ');
  Pump(host, ins, op, obs);
  EXPECT_FALSE(session.running());
  EXPECT_EQ(session.clock().paused_by, me + " (instructor)");
  for (Client* c : {&ins, &op, &obs}) {
    const std::string header = c->screen.RowText(0) + c->screen.RowText(1);
    EXPECT_TRUE(Contains(header, "PAUSED (warp 60x) by " + me + " (instructor)")) << header;
  }
  // q detaches a station; the session and the others go on.
  obs.Key('q');
  Pump(host, ins, op, obs);
  EXPECT_EQ(obs.last["type"], "bye");
  EXPECT_EQ(host.stations(), 2u);
}

TEST(StationHost, AnOperatorsStationNeverReceivesTruthOrAFault) {
  const std::string dir = Dir("truth");
  console::ConsoleSession session(Options(dir));
  StationHost host(session, SocketPathFor(dir), AccessPolicy(::getuid(), {}, {}, {}), TestClock());
  Client ins(host.socket_path()), op(host.socket_path());
  ins.Hello("instructor");
  op.Hello("operator");
  Pump(host, ins, op);
  ins.Type(":fault pivot stuck for 2h\n");
  ins.Key('t');  // the instructor's truth columns
  op.Key('t');
  op.Key('i');
  op.Type(":fault earth_sensor bias roll 0.1\n");
  Pump(host, ins, op);
  session.AdvanceTo(1800.0);
  Pump(host, ins, op);
  ASSERT_EQ(session.session().faults().size(), 1u) << "the operator's fault was refused";
  EXPECT_GT(ins.truth_cells, 0);
  EXPECT_TRUE(Contains(ins.seen, "pivot_stuck")) << ins.screen.Text();
  EXPECT_GT(op.frames, 2);
  EXPECT_EQ(op.truth_cells, 0);
  EXPECT_FALSE(Contains(op.seen, "pivot_stuck"));
  EXPECT_FALSE(Contains(op.seen, "pivot stuck"));
  EXPECT_FALSE(Contains(op.seen, "TRUTH"));
  ASSERT_EQ(session.session().instructor_inputs().size(), 1u);
  EXPECT_EQ(session.session().instructor_inputs()[0].origin.role, "instructor");
}

TEST(StationHost, ABrokenStationIsClosedAloneAndTheOthersGoOn) {
  const std::string dir = Dir("broken");
  console::ConsoleSession session(Options(dir));
  StationHost host(session, SocketPathFor(dir), AccessPolicy(::getuid(), {}, {}, {}), TestClock());
  Client good(host.socket_path()), garbage(host.socket_path()), huge(host.socket_path()), cut(host.socket_path()),
      killed(host.socket_path()), bad_hello(host.socket_path());
  good.Hello("operator");
  killed.Hello("observer");
  Pump(host, good, killed);
  ASSERT_EQ(host.stations(), 2u);
  garbage.Raw("GET / HTTP/1.1\r\nHost: x\r\n\r\n");
  huge.Raw(std::string("\x06\x40\x00\x00", 4) + "{\"type\":");  // 100 MiB announced
  cut.Raw(std::string("\x00\x00\x00\x64", 4) + "{\"type\":\"he");  // 100 bytes announced, 12 sent
  cut.Vanish();
  killed.Vanish();
  bad_hello.Send({{"type", "hello"}, {"version", 99}, {"role", "operator"}, {"width", 80}, {"height", 24}});
  Pump(host, good, garbage, huge, bad_hello);
  EXPECT_TRUE(garbage.closed);
  EXPECT_TRUE(huge.closed);
  EXPECT_TRUE(bad_hello.closed);
  EXPECT_TRUE(Contains(bad_hello.last.value("message", std::string()), "protocol version 99")) << bad_hello.last;
  EXPECT_EQ(host.stations(), 1u);
  EXPECT_TRUE(Contains(Events(session), "station 5 (" + UserName(::getuid()) + ", observer) left: hung up")) << Events(session);
  const int before = good.frames;
  good.Key('3');  // focus the log: a new screen
  Pump(host, good);
  EXPECT_GT(good.frames, before) << "the good station goes on";
  EXPECT_FALSE(good.closed);
}


// A station's screen goes out at most once per StationHost::kScreenPeriod while the session
// runs (every frame would cost the host more than its simulation with eight stations), and
// at once after that station's own key: its typing is echoed in the same poll.
TEST(StationHost, ScreensGoOutAtTheScreenRateAndAKeyAtOnce) {
  const std::string dir = Dir("rate");
  console::ConsoleSession session(Options(dir));
  StationHost host(session, SocketPathFor(dir), AccessPolicy(::getuid(), {}, {}, {}), TestClock());
  Client op(host.socket_path());
  op.Hello("operator");
  Pump(host, op);
  ASSERT_GE(op.frames, 1);
  // Twenty frames of the session, 50 ms apart: ten screens, not twenty.
  const int f0 = op.frames;
  for (int i = 0; i < 20; ++i) {
    g_now += std::chrono::milliseconds(50);
    session.AdvanceTo(session.session().time() + 60.0);
    host.Poll(0);
    host.Flush();
    op.Drain();
  }
  EXPECT_GE(op.frames - f0, 9);
  EXPECT_LE(op.frames - f0, 11);
  // A key: its screen in the same poll, whatever the clock.
  op.Drain();
  const int f1 = op.frames;
  op.Type(":");
  for (int i = 0; i < 20 && op.frames == f1; ++i) {
    host.Poll(5);  // the clock does not move: only the key can make a screen
    op.Drain();
  }
  host.Flush();
  op.Drain();
  EXPECT_EQ(op.frames, f1 + 1);
  EXPECT_TRUE(Contains(op.screen.Text(), ":")) << op.screen.Text();
}

}  // namespace
}  // namespace tiltops::station
