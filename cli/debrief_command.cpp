#include "cli/debrief_command.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "cli/subcommand.hpp"
#include "debrief/report.hpp"

namespace tiltops::cli {

int RunDebriefCommand(int argc, char** argv) {
  CLI::App app(
      "A rehearsal's debrief from the run folder's session journal (session.db) alone: every fault with\n"
      "its injection, the first alarm (detection latency), the operator's first input on its axis (response\n"
      "time), the recovery procedure and its checks, the attitude and service impact; a timeline and the\n"
      "attitude through each fault as PNGs (gnuplot). The files made are printed one a line.\n"
      "Exit 0 the report is written, 2 a missing or unreadable run folder or journal.",
      "tiltops debrief");
  std::vector<std::string> folders;
  std::string out;
  app.add_option("folder", folders, "the run folder (tiltops run --out DIR, or a console session's)")->type_name("DIR");
  app.add_option("--out", out, "the report (default DIR/debrief/report.md); figures and data beside it")
      ->type_name("FILE.md");
  bool help = false;
  const std::vector<std::string> extra = ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  if (folders.size() != 1 || !extra.empty()) {
    throw std::invalid_argument("debrief: needs one run folder, e.g. tiltops debrief runs/drill");
  }
  const debrief::DebriefResult r = debrief::WriteDebrief(folders[0], out);
  for (const std::string& w : r.warnings) fmt::print(stderr, "debrief: {}\n", w);
  for (const std::string& f : r.files) fmt::print("{}\n", f);
  return 0;
}

}  // namespace tiltops::cli
