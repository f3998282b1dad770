#include "cli/serve_command.hpp"

#include <unistd.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "cli/console_command.hpp"
#include "cli/subcommand.hpp"
#include "scripting/headless_run.hpp"
#include "station/serve.hpp"

namespace tiltops::cli {

void AddAccessOptions(CLI::App& app, AccessOptionValues& v) {
  app.add_option("--instructors", v.instructors, "users or groups let in as instructors (and below)")->type_name("NAME,...");
  app.add_option("--operators", v.operators, "users or groups let in as operators (or observers)")->type_name("NAME,...");
  app.add_option("--observers", v.observers, "users or groups let in as observers")->type_name("NAME,...");
}

station::AccessPolicy MakeAccessPolicy(const AccessOptionValues& v) {
  return station::AccessPolicy(::getuid(), station::SplitNames(v.instructors), station::SplitNames(v.operators),
                               station::SplitNames(v.observers));
}

int RunServeCommand(int argc, char** argv) {
  CLI::App app("Hosts a console session for stations on other terminals, without a terminal of its own: they\n"
               "attach with `tiltops attach RUN_DIR --role instructor|operator|observer` (RUN_DIR/station.sock,\n"
               "owner and group only). Each is let in with the highest role the lists below give its Unix user\n"
               "(the host's own user is an instructor); nobody else. The clock starts paused and is the\n"
               "instructor's. Runs until SIGINT/SIGTERM/SIGHUP, then writes the run folder.",
               "tiltops serve");
  SessionOptionValues values;
  AddSessionOptions(app, values);
  AccessOptionValues access;
  AddAccessOptions(app, access);
  bool help = false;
  const std::vector<std::string> extra = ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  if (!extra.empty()) throw std::invalid_argument("serve: unexpected argument '" + extra[0] + "' (see tiltops serve --help)");
  station::ServeOptions o;
  o.console = MakeSessionOptions(app, values);
  (void)MakeAccessPolicy(access);  // the names checked before anything is made
  o.instructors = station::SplitNames(access.instructors);
  o.operators = station::SplitNames(access.operators);
  o.observers = station::SplitNames(access.observers);
  scripting::CheckRunFolder(o.console.out_dir, o.console.scenario_path, o.console.procedure_path, "", "", "");
  return station::RunServe(o);
}

}  // namespace tiltops::cli
