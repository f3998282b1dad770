#include "cli/check_command.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "cli/subcommand.hpp"
#include "scripting/procedure_engine.hpp"

namespace tiltops::cli {

int RunCheckCommand(int argc, char** argv) {
  CLI::App app("Checks procedures without running them: Lua syntax, API and command names, arguments.\n"
               "Exit 0 all fine, 2 a problem (each printed as FILE:LINE: ...).",
               "tiltops check");
  std::vector<std::string> paths;
  app.add_option("procedures", paths, "the procedure files")->type_name("PROC.lua");
  bool help = false;
  std::vector<std::string> extra = ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  paths.insert(paths.end(), extra.begin(), extra.end());
  if (paths.empty()) throw std::invalid_argument("check: needs a procedure file, e.g. tiltops check procedures/daily_plan.lua");
  int bad = 0;
  for (const std::string& path : paths) {
    const std::vector<std::string> problems = scripting::CheckProcedureFile(path);
    for (const std::string& p : problems) fmt::print(stderr, "{}\n", p);
    if (problems.empty()) {
      fmt::print("{}: ok\n", path);
    } else {
      ++bad;
    }
  }
  return bad > 0 ? 2 : 0;
}

}  // namespace tiltops::cli
