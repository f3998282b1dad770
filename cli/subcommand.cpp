#include "cli/subcommand.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace tiltops::cli {

std::vector<std::string> ParseSubcommand(CLI::App& app, int argc, char** argv, bool& help_shown) {
  help_shown = false;
  app.allow_extras(true);
  const std::string name = app.get_name().substr(std::string("tiltops ").size());
  try {
    app.parse(argc - 1, argv + 1);  // argv[1], the sub-command, stands in for the program name
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    help_shown = true;
    return {};
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument(name + ": " + e.what() + " (see tiltops " + name + " --help)");
  }
  std::vector<std::string> rest;
  for (const std::string& arg : app.remaining()) {
    if (arg.size() > 1 && arg[0] == '-') {
      const std::string option = arg.substr(0, arg.find('='));
      throw std::invalid_argument(name + ": unknown option " + option + " (see tiltops " + name + " --help)");
    }
    rest.push_back(arg);
  }
  return rest;
}

}  // namespace tiltops::cli
