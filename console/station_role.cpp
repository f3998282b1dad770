#include "console/station_role.hpp"

namespace tiltops::console {

std::string_view RoleName(Role role) {
  switch (role) {
    case Role::kInstructor: return "instructor";
    case Role::kSolo:
    case Role::kOperator: return "operator";
    case Role::kObserver: return "observer";
  }
  return "?";
}

std::string_view RequestName(Request r) {
  switch (r) {
    case Request::kClock: return "the clock";
    case Request::kOperate: return "an operator input";
    case Request::kInstruct: return "an instructor input";
  }
  return "?";
}

bool ParseRole(std::string_view text, Role& role) {
  if (text == "instructor") role = Role::kInstructor;
  else if (text == "operator") role = Role::kOperator;
  else if (text == "observer") role = Role::kObserver;
  else return false;
  return true;
}

}  // namespace tiltops::console
