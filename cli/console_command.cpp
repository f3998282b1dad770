#include "cli/console_command.hpp"

#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/branch_options.hpp"
#include "console/console_app.hpp"
#include "cli/subcommand.hpp"
#include "scripting/scenario_loader.hpp"
#include "scripting/headless_run.hpp"
#include "util/echo_value.hpp"
#include "util/input_file.hpp"
#include "util/number.hpp"
#include "cli/serve_command.hpp"
#include "station/console_host.hpp"

namespace tiltops::cli {

using namespace console;  // the console this front end starts

void AddSessionOptions(CLI::App& app, SessionOptionValues& v) {
  app.add_option("--scenario", v.scenario, "a scenario file, or a name in procedures/scenarios/ (default koreasat_i2)")->type_name("FILE|NAME");
  app.add_option("--procedure", v.procedure, "the procedure to load (default procedures/daily_plan.lua); with --from: started at the branch point beside the parent's")->type_name("FILE");
  app.add_flag("--no-procedure", v.no_procedure, "no procedure: the ground loop alone");
  app.add_option("--warp", v.warp, "simulated seconds per wall-clock second, 1 to 100000 (default 60)")->type_name("N");
  app.add_option("--out", v.out, "the session's run folder (default runs/console-<unix time>)")->type_name("DIR");
}

ConsoleOptions MakeSessionOptions(const CLI::App& app, const SessionOptionValues& v) {
  const std::string command = app.get_name().substr(std::string_view("tiltops ").size());  // "console", "serve"
  ConsoleOptions o;
  o.scenario_path = scripting::ResolveScenarioPath(app.count("--scenario") ? v.scenario : scripting::DefaultScenarioPath());
  o.no_procedure = v.no_procedure;
  if (o.no_procedure && app.count("--procedure")) {
    throw std::invalid_argument(command + ": --procedure and --no-procedure exclude each other");
  }
  if (!o.no_procedure) {
    o.procedure_path = app.count("--procedure") ? v.procedure : scripting::ProceduresDir() + "/daily_plan.lua";
    util::CheckInputFile(o.procedure_path, "procedure");  // issue 26: missing, a FIFO, a folder, a device
  }
  if (app.count("--warp")) {
    o.warp = util::ParseNumber(v.warp, {"--warp", "", 1.0, 100000.0, command});
  }
  o.out_dir = v.out.empty() ? "runs/console-" + std::to_string(static_cast<long>(std::time(nullptr))) : v.out;
  return o;
}

int RunConsoleCommand(int argc, char** argv) {
  CLI::App app("The operator console (ncurses): KOREASAT at i = 2 deg with the daily plan loaded unless told\n"
               "otherwise. `tiltops` with options and no command is the same. Press ? inside for the keys.",
               "tiltops console");
  SessionOptionValues values;
  AddSessionOptions(app, values);
  bool instructor = false;
  app.add_flag("--instructor", instructor, "instructor mode: the truth column may be shown");
  bool stations = false;  // issue 29
  app.add_flag("--stations", stations, "with --instructor: host stations (tiltops attach RUN_DIR --role ...)");
  AccessOptionValues access;
  AddAccessOptions(app, access);
  std::string from, at;  // issue 11
  app.add_option("--from", from, "rewind a run: replay DIR's journal up to --at, then fly on (new folder DIR-b1)")->type_name("DIR");
  app.add_option("--at", at, "with --from: the time to rewind to (12:00:00, 1.5h, ...) or a mark's name")->type_name("TIME|MARK");
  bool help = false;
  const std::vector<std::string> extra = ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  if (!extra.empty()) throw std::invalid_argument("unknown command '" + extra[0] + "' (see tiltops --help)");

  if (stations && !instructor) {
    throw std::invalid_argument("console: --stations needs --instructor (the host's terminal is the instructor's)");
  }
  if (!stations && access.any()) throw std::invalid_argument("console: --instructors, --operators, --observers need --stations");
  ConsoleOptions o = MakeSessionOptions(app, values);
  o.instructor = instructor;
  if (!from.empty() || !at.empty()) ApplyConsoleBranchOptions(app, from, at, o);  // issue 11
  scripting::CheckRunFolder(o.out_dir, o.scenario_path, o.procedure_path, "", "",
                            o.branch ? o.branch->parent.dir : std::string());  // issue 26
  if (stations) return RunConsole(o, station::HostStations(MakeAccessPolicy(access)));
  return RunConsole(o);
}

}  // namespace tiltops::cli
