// The console's instructor lines (issue 11): `:fault ...` in instructor mode goes to the
// instructor language (control/instructor_language.hpp), never to the operator's log.
#include "console/console_controller.hpp"
#include "control/instructor_language.hpp"

namespace tiltops::console {

void ConsoleController::RunInstructorLine(const std::string& line, bool from_line) {
  const control::Session::InputOrigin origin(live_session(), {who_.station, who_.user, std::string(RoleName(who_.role))});
  const control::OperatorResult r = control::ExecuteInstructorLine(live_session(), line);
  if (r.ok) {
    if (from_line) {
      line_.AddHistory(line);
      line_.Close();
    }
    Message(line + ": " + r.message);
  } else if (from_line) {
    LineError(line, r.message);
  } else {
    Message(line + ": " + r.message, true);
  }
  dirty_ = true;
}

}  // namespace tiltops::console
