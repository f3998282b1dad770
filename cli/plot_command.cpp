#include "cli/plot_command.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "plot/plot.hpp"
#include "cli/subcommand.hpp"

namespace tiltops::cli {

int RunPlotCommand(int argc, char** argv) {
  CLI::App app("PNG figures of a run folder with gnuplot (paper Figs. 2, 5, 6, 8, 9); the files made are\n"
               "printed one a line.",
               "tiltops plot");
  std::vector<std::string> folders;
  app.add_option("folder", folders, "the run folder (from tiltops run --out DIR)")->type_name("DIR");
  bool help = false;
  const std::vector<std::string> extra = ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  if (folders.size() != 1 || !extra.empty()) {
    throw std::invalid_argument("plot: needs one run folder, e.g. tiltops plot runs/fig9");
  }
  const plot::PlotResult r = plot::MakePlots(folders[0]);
  for (const std::string& w : r.warnings) fmt::print(stderr, "plot: {}\n", w);
  for (const std::string& f : r.files) fmt::print("{}\n", f);
  return 0;
}

}  // namespace tiltops::cli
