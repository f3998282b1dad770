#include "cli/attach_command.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "cli/subcommand.hpp"
#include "station/station_client.hpp"

namespace tiltops::cli {

int RunAttachCommand(int argc, char** argv) {
  CLI::App app("Attaches this terminal to a session that `tiltops serve` (or `tiltops --instructor --stations`)\n"
               "hosts, as a station: the host renders its screen for the role it grants (what the host's lists\n"
               "allow the Unix user, never more than asked). From another machine: `ssh -t HOST tiltops attach\n"
               "RUN_DIR --role ...`, or forward the socket with ssh -L. Exit 0 detached (q) or the session\n"
               "ended, 3 refused, 1 connection lost.",
               "tiltops attach");
  std::string target, role = "observer";
  app.add_option("target", target, "the session's run folder, or its station.sock")->required()->type_name("RUN_DIR|SOCKET");
  app.add_option("--role", role, "instructor, operator or observer (default observer)")->type_name("ROLE");
  bool help = false;
  const std::vector<std::string> extra = ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  if (!extra.empty()) throw std::invalid_argument("attach: unexpected argument '" + extra[0] + "' (see tiltops attach --help)");
  return station::RunAttach(target, role);
}

}  // namespace tiltops::cli
