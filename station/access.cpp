#include "station/access.hpp"

#include <grp.h>
#include <pwd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "util/echo_value.hpp"

namespace tiltops::station {
namespace {

int Rank(console::Role r) {
  switch (r) {
    case console::Role::kInstructor: return 3;
    case console::Role::kOperator:
    case console::Role::kSolo: return 2;
    case console::Role::kObserver: return 1;
  }
  return 0;
}

std::optional<std::string> FindUserName(uid_t uid) {
  std::vector<char> buf(16384);
  passwd pw{};
  passwd* out = nullptr;
  if (getpwuid_r(uid, &pw, buf.data(), buf.size(), &out) != 0 || out == nullptr) return std::nullopt;
  return std::string(out->pw_name);
}

}  // namespace

std::string UserName(uid_t uid) { return FindUserName(uid).value_or(fmt::format("uid {}", uid)); }

Peer PeerOf(int fd) {
  ucred cred{};
  socklen_t len = sizeof cred;
  if (getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0) {
    throw std::runtime_error(std::string("station: the peer's credentials (SO_PEERCRED): ") + std::strerror(errno));
  }
  Peer p;
  p.pid = cred.pid;
  p.uid = cred.uid;
  p.gid = cred.gid;
  p.user = UserName(cred.uid);
  return p;
}

std::vector<std::string> SplitNames(const std::string& list) {
  std::vector<std::string> out;
  size_t b = 0;
  while (b <= list.size()) {
    const size_t e = std::min(list.find(',', b), list.size());
    if (e > b) out.push_back(list.substr(b, e - b));
    b = e + 1;
  }
  return out;
}

AccessPolicy::Names AccessPolicy::Resolve(const std::vector<std::string>& names, const char* option) {
  Names out;
  std::vector<char> buf(16384);
  for (const std::string& name : names) {
    passwd pw{};
    passwd* user = nullptr;
    group gr{};
    group* grp = nullptr;
    if (getpwnam_r(name.c_str(), &pw, buf.data(), buf.size(), &user) == 0 && user != nullptr) {
      out.users.push_back(user->pw_uid);
    } else if (getgrnam_r(name.c_str(), &gr, buf.data(), buf.size(), &grp) == 0 && grp != nullptr) {
      out.groups.push_back(grp->gr_gid);
    } else {
      throw std::invalid_argument(fmt::format("serve: {} names {}, which is neither a user nor a group on this machine",
                                              option, util::EchoValue(name)));
    }
  }
  return out;
}

AccessPolicy::AccessPolicy(uid_t owner, const std::vector<std::string>& instructors,
                           const std::vector<std::string>& operators, const std::vector<std::string>& observers)
    : owner_(owner),
      instructors_(Resolve(instructors, "--instructors")),
      operators_(Resolve(operators, "--operators")),
      observers_(Resolve(observers, "--observers")) {}

bool AccessPolicy::Matches(const Names& names, const Peer& peer) {
  if (std::find(names.users.begin(), names.users.end(), peer.uid) != names.users.end()) return true;
  if (names.groups.empty()) return false;
  // The peer's primary group (from the kernel) and the user's supplementary groups.
  std::vector<gid_t> groups(64);
  int n = static_cast<int>(groups.size());
  const std::optional<std::string> user = FindUserName(peer.uid);
  if (!user || getgrouplist(user->c_str(), peer.gid, groups.data(), &n) < 0) {
    groups.resize(static_cast<size_t>(std::max(n, 1)));
    n = static_cast<int>(groups.size());
    if (!user || getgrouplist(user->c_str(), peer.gid, groups.data(), &n) < 0) n = 0;
  }
  groups.resize(static_cast<size_t>(n));
  groups.push_back(peer.gid);
  for (const gid_t g : names.groups) {
    if (std::find(groups.begin(), groups.end(), g) != groups.end()) return true;
  }
  return false;
}

std::optional<console::Role> AccessPolicy::Highest(const Peer& peer) const {
  if (peer.uid == owner_ || Matches(instructors_, peer)) return console::Role::kInstructor;
  if (Matches(operators_, peer)) return console::Role::kOperator;
  if (Matches(observers_, peer)) return console::Role::kObserver;
  return std::nullopt;
}

AccessPolicy::Decision AccessPolicy::Decide(const Peer& peer, console::Role asked) const {
  const std::optional<console::Role> top = Highest(peer);
  Decision d;
  if (!top) {
    d.message = fmt::format("{} may not attach to this session (the host lets in --instructors, --operators, --observers)",
                            peer.user);
    return d;
  }
  if (Rank(asked) > Rank(*top)) {
    d.message = fmt::format("{} may attach as {} at most, not as {}", peer.user, console::RoleName(*top),
                            console::RoleName(asked));
    return d;
  }
  d.granted = true;
  d.role = asked;
  return d;
}

}  // namespace tiltops::station
