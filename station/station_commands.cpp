#include "station/station_commands.hpp"

#include <unistd.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "console/console_command.hpp"
#include "console/subcommand.hpp"
#include "scripting/headless_run.hpp"
#include "station/access.hpp"
#include "station/serve.hpp"
#include "station/station_client.hpp"

namespace tiltops::station {

void AddAccessOptions(CLI::App& app, AccessOptionValues& v) {
  app.add_option("--instructors", v.instructors, "users or groups let in as instructors (and below)")->type_name("NAME,...");
  app.add_option("--operators", v.operators, "users or groups let in as operators (or observers)")->type_name("NAME,...");
  app.add_option("--observers", v.observers, "users or groups let in as observers")->type_name("NAME,...");
}

AccessPolicy MakeAccessPolicy(const AccessOptionValues& v) {
  return AccessPolicy(::getuid(), SplitNames(v.instructors), SplitNames(v.operators), SplitNames(v.observers));
}

int RunServeCommand(int argc, char** argv) {
  CLI::App app("Hosts a console session for stations on other terminals, without a terminal of its own: they\n"
               "attach with `tiltops attach RUN_DIR --role instructor|operator|observer` (RUN_DIR/station.sock,\n"
               "owner and group only). Each is let in with the highest role the lists below give its Unix user\n"
               "(the host's own user is an instructor); nobody else. The clock starts paused and is the\n"
               "instructor's. Runs until SIGINT/SIGTERM/SIGHUP, then writes the run folder.",
               "tiltops serve");
  console::SessionOptionValues values;
  console::AddSessionOptions(app, values);
  AccessOptionValues access;
  AddAccessOptions(app, access);
  bool help = false;
  const std::vector<std::string> extra = console::ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  if (!extra.empty()) throw std::invalid_argument("serve: unexpected argument '" + extra[0] + "' (see tiltops serve --help)");
  ServeOptions o;
  o.console = console::MakeSessionOptions(app, values);
  (void)MakeAccessPolicy(access);  // the names checked before anything is made
  o.instructors = SplitNames(access.instructors);
  o.operators = SplitNames(access.operators);
  o.observers = SplitNames(access.observers);
  scripting::CheckRunFolder(o.console.out_dir, o.console.scenario_path, o.console.procedure_path, "", "", "");
  return RunServe(o);
}

int RunAttachCommand(int argc, char** argv) {
  CLI::App app("Attaches this terminal to a session that `tiltops serve` hosts, as a station: the host renders\n"
               "its screen for the role it grants (what the host's lists allow the Unix user, never more than\n"
               "asked). From another machine: `ssh HOST tiltops attach RUN_DIR --role ...`, or forward the\n"
               "socket with ssh -L. Exit 0 detached (q) or the session ended, 3 refused, 1 connection lost.",
               "tiltops attach");
  std::string target, role = "observer";
  app.add_option("target", target, "the session's run folder, or its station.sock")->required()->type_name("RUN_DIR|SOCKET");
  app.add_option("--role", role, "instructor, operator or observer (default observer)")->type_name("ROLE");
  bool help = false;
  const std::vector<std::string> extra = console::ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  if (!extra.empty()) throw std::invalid_argument("attach: unexpected argument '" + extra[0] + "' (see tiltops attach --help)");
  return RunAttach(target, role);
}

}  // namespace tiltops::station
