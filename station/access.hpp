// Who may attach, as what (issue 29). The host reads a station's Unix identity from the
// socket (SO_PEERCRED: the kernel's word, not the client's) and maps it to the highest role
// the host's options name it for: the host's own user and --instructors are instructors,
// --operators operators, --observers observers (each a list of user or group names); nobody
// else is let in. A station asks for a role; it gets it when that role is not above its
// highest, else a refusal that says why. What a client claims never overrides the mapping.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include "console/station_role.hpp"

namespace tiltops::station {

struct Peer {
  pid_t pid = 0;
  uid_t uid = 0;
  gid_t gid = 0;
  std::string user;  // the user's name, or "uid N" when it has none
};

// The peer of a connected Unix-domain socket. Throws std::runtime_error when the kernel
// does not say.
Peer PeerOf(int fd);
// The name of a user ("uid N" when it has none).
std::string UserName(uid_t uid);

class AccessPolicy {
 public:
  // Throws std::invalid_argument for a name that is neither a user nor a group here.
  AccessPolicy(uid_t owner, const std::vector<std::string>& instructors, const std::vector<std::string>& operators,
               const std::vector<std::string>& observers);

  struct Decision {
    bool granted = false;
    console::Role role = console::Role::kObserver;
    std::string message;  // a refusal's reason
  };
  Decision Decide(const Peer& peer, console::Role asked) const;
  // The highest role the peer may have, nullopt when none.
  std::optional<console::Role> Highest(const Peer& peer) const;

 private:
  struct Names {
    std::vector<uid_t> users;
    std::vector<gid_t> groups;
  };
  static Names Resolve(const std::vector<std::string>& names, const char* option);
  static bool Matches(const Names& names, const Peer& peer);
  uid_t owner_;
  Names instructors_, operators_, observers_;
};

// "--operators" list: "alice,trainees" → {"alice", "trainees"} (empty items dropped).
std::vector<std::string> SplitNames(const std::string& list);

}  // namespace tiltops::station
