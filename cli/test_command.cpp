#include "cli/test_command.hpp"

#include <iostream>
#include <string>
#include <vector>

#include "cli/subcommand.hpp"
#include "scripting/procedure_engine.hpp"
#include "scripting/scenario_loader.hpp"

namespace tiltops::cli {

int RunTestCommand(int argc, char** argv) {
  CLI::App app("Runs Lua procedure tests headless (each a scenario, a procedure and checks).\n"
               "Exit 0 all passed, 1 a test failed, 2 bad input.",
               "tiltops test");
  std::vector<std::string> paths;
  std::string junit;
  app.add_option("paths", paths, "test files or folders of them (default: procedures/tests)")->type_name("FILE|DIR");
  app.add_option("--junit", junit, "also write a JUnit XML report to this file")->type_name("FILE");
  bool help = false;
  std::vector<std::string> extra = ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  paths.insert(paths.end(), extra.begin(), extra.end());
  if (paths.empty()) paths.push_back(scripting::ProceduresDir() + "/tests");
  return scripting::RunProcedureTests(paths, junit, std::cout);
}

}  // namespace tiltops::cli
