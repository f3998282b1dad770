#include "cli/reference_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/subcommand.hpp"
#include "control/reference.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"
#include "util/csv.hpp"
#include "util/names.hpp"
#include "util/number.hpp"

namespace tiltops::cli {

int RunReferenceCommand(int argc, char** argv) {
  CLI::App app("Reference attitudes of the inclined orbit (paper Sec. II, Fig. 2) as CSV: the paper's\n"
               "closed form, its small-angle form and the exact geometric reference.",
               "tiltops reference");
  std::string scenario, days_text = "2", step_text = "60", out;
  app.add_option("--scenario", scenario, "a scenario file, or a name in procedures/scenarios/ (default koreasat_i2)")->type_name("FILE|NAME");
  app.add_option("--days", days_text, "how many days, (0, 3650] (default 2)")->type_name("DAYS");
  app.add_option("--step", step_text, "seconds between samples, [1, 86400] (default 60)")->type_name("SECONDS");
  app.add_option("--out", out, "the CSV file (default: standard output)")->type_name("FILE.csv");
  bool help = false;
  const std::vector<std::string> extra = ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  if (!extra.empty()) throw std::invalid_argument("reference: unexpected argument '" + extra[0] + "'");
  // The numbers and the size of the table are checked before anything is read or written.
  const double days = util::ParseNumber(days_text, {"--days", "d", 0.0, 3650.0, "reference", /*min_open=*/true});
  const double step = util::ParseNumber(step_text, {"--step", "s", 1.0, 86400.0, "reference"});
  util::CheckRowCount(days * 86400.0, step, fmt::format("--days {} at --step {} s", days, step), "reference");
  const sim::Scenario s =
      scripting::LoadScenarioFile(scripting::ResolveScenarioPath(app.count("--scenario") ? scenario : scripting::DefaultScenarioPath()));

  if (!out.empty()) util::CheckOutputFile(out, "reference: --out", {{"scenario", s.source_path}});  // issue 26
  std::unique_ptr<util::CsvWriter> csv;
  try {
    csv = out.empty() ? std::make_unique<util::CsvWriter>(util::CsvWriter::StandardOutput{})
                      : std::make_unique<util::CsvWriter>(out);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("reference: ") + e.what());
  }
  const control::ReferenceModel model(s.orbit, kEarthRate_rad_s);
  csv->WriteRow({"t_s", "t_node_s", "roll_ref_deg", "pitch_ref_deg", "yaw_ref_deg", "roll_ref_small_deg",
                 "pitch_ref_small_deg", "yaw_ref_small_deg", "roll_ref_geo_deg", "pitch_ref_geo_deg", "yaw_ref_geo_deg",
                 "dlat_deg", "dlon_deg"});
  const long n = static_cast<long>(std::floor(days * 86400.0 / step + 1e-9));
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * step;
    const control::ReferenceSample r = model.At(t);
    csv->Fixed(t, 3).Fixed(r.t_node_s, 3);
    for (double v : {r.paper.roll_rad, r.paper.pitch_rad, r.paper.yaw_rad, r.small.roll_rad, r.small.pitch_rad,
                     r.small.yaw_rad, r.geometric.roll_rad, r.geometric.pitch_rad, r.geometric.yaw_rad, r.dlat_rad,
                     r.dlon_rad}) {
      csv->Fixed(deg(v), 8);
    }
    csv->EndRow();
  }
  csv->Close();  // a failed write throws, naming the file
  if (!out.empty()) {
    fmt::print(stderr, "reference: {} samples over {:.2f} d written to {} (Eq. 8 at the epoch: t = {:.1f} s since the ascending node)\n",
               n + 1, days, out, model.TimeSinceNode(0.0));
  }
  return 0;
}

}  // namespace tiltops::cli
