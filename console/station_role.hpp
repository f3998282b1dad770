// Who is at a console's terminal and what they may do (issue 29). One table answers every
// "may this station do that?": the console's controller asks it before every input that
// reaches the session, so the standalone console, the instructor's console and every
// attached station (station/) are held by the same rules.
#pragma once

#include <string>
#include <string_view>

namespace tiltops::console {

enum class Role {
  kSolo,        // the console alone at its terminal (no --instructor): the operator with the clock
  kInstructor,  // truth, faults, the clock, everything an operator may do
  kOperator,    // an attached trainee: operator lines, acknowledgements, the procedure, its prompts
  kObserver,    // watches: nothing it sends reaches the session
};

// What a station asks of the session.
enum class Request {
  kClock,     // pause, run, warp, run to the next command, rewind, marks
  kOperate,   // an operator line (ack, commands, proc ..., answers)
  kInstruct,  // an instructor line (fault ...), the truth columns, the Instructor panel
};

constexpr bool Allows(Role role, Request r) {
  switch (role) {
    case Role::kInstructor: return true;
    case Role::kSolo: return r != Request::kInstruct;
    case Role::kOperator: return r == Request::kOperate;
    case Role::kObserver: return false;
  }
  return false;
}

std::string_view RoleName(Role role);  // "instructor", "operator", "observer" ("operator" for kSolo)
std::string_view RequestName(Request r);
// "instructor", "operator" or "observer" into role; false (role unchanged) for anything else.
bool ParseRole(std::string_view text, Role& role);

// Who sits at a terminal: the Unix user the host read from the socket's peer credentials,
// the station's number on the host ("" for the host's own terminal) and its role.
struct StationIdentity {
  std::string user;
  std::string station;
  Role role = Role::kSolo;
};

}  // namespace tiltops::console
