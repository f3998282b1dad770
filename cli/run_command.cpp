#include "cli/run_command.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/branch_options.hpp"
#include "cli/subcommand.hpp"
#include "control/run_verdict.hpp"
#include "scripting/headless_run.hpp"
#include "scripting/scenario_loader.hpp"
#include "util/input_file.hpp"
#include "util/number.hpp"
#include "util/time_grammar.hpp"
#include "util/echo_value.hpp"

namespace tiltops::cli {

int RunRunCommand(int argc, char** argv) {
  CLI::App app(
      "Headless run: DIR/telemetry.csv, commands.csv, events.csv, operator.txt, inputs.txt, summary.json, session.db.\n"
      "Exit 0 every check passed, 1 a check failed (or what --fail-on names happened), 2 bad input or error.",
      "tiltops run");
  std::string procedure, scenario, duration, seed, operator_path, out, opm, telemetry_every;
  std::vector<std::string> answers;
  bool instructor = false, quiet = false, strict_operator = false, no_journal = false;
  app.add_option("procedure", procedure, "the procedure to run; none: the ground loop alone; with --from: started at the branch point beside the parent's")->type_name("PROCEDURE.lua");
  app.add_option("--scenario", scenario, "a scenario file, or a name in procedures/scenarios/ (default koreasat_i2)")->type_name("FILE|NAME");
  app.add_option("--duration", duration, "how long to simulate: 90, 90s, 15m, 1.5h, 3d, 01:30:00, 1d01:00:00")->type_name("DURATION");
  app.add_option("--seed", seed, "the noise seed, a whole number (default: the scenario's)")->type_name("N");
  app.add_option("--operator", operator_path, "operator lines to replay: 'TIME COMMAND' per line (an operator.txt)")->type_name("FILE");
  std::string inputs_path;  // issue 29
  app.add_option("--inputs", inputs_path,
                 "every station's lines to replay: 'TIME operator|instructor LINE' per line (a run folder's "
                 "inputs.txt: the whole session, the instructor's faults included); not with --operator")
      ->type_name("FILE");
  app.add_option("--answer", answers, "KEY=VALUE: the answer to the procedure's prompt KEY (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  app.add_option("--out", out, "the run folder (default runs/run-<unix time>)")->type_name("DIR");
  app.add_flag("--instructor", instructor, "instructor mode: procedures may read the truth");
  app.add_flag("--quiet", quiet, "no progress and no run line unless the run fails");
  app.add_option("--opm", opm, "the run's orbit (truth and ground knowledge) from a CCSDS OPM (KVN)")->type_name("FILE.opm");
  app.add_flag("--strict-operator", strict_operator, "any rejected operator line ends the run with exit 2 (for CI)");
  app.add_option("--telemetry-every", telemetry_every,
                 "telemetry.csv: one row per this period instead of every 2-s frame (1m, 10m: a year's run "
                 "at 1m is 290 MB instead of 10 GB; the summary, journal and checks still see every frame)")
      ->type_name("DURATION");
  std::string fail_on;  // issue 28
  app.add_option("--fail-on", fail_on,
                 "what fails the run besides the checks: red (a red alarm), unverified (a command failed "
                 "verification), limits (any limit alarm), none; comma-separated (default: the scenario's fail_on)")
      ->type_name("red,unverified,limits");
  app.add_flag("--no-journal", no_journal, "no session journal (session.db) in the run folder (what campaign runs do)");
  std::string from, at;  // issue 11
  app.add_option("--from", from, "branch a run: replay DIR's journal up to --at, then go on (new folder DIR-b1)")->type_name("DIR");
  app.add_option("--at", at, "with --from: the branch time (12:00:00, 1.5h, ...) or a mark's name")->type_name("TIME|MARK");
  bool help = false;
  const std::vector<std::string> extra = ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  if (!extra.empty()) throw std::invalid_argument("run: one procedure at most, got " + std::to_string(extra.size() + 1));

  scripting::RunOptions o;
  if (!procedure.empty()) {
    o.procedure_path = procedure;
    util::CheckInputFile(o.procedure_path, "procedure");  // issue 26: missing, a FIFO, a folder, a device
  }
  o.scenario_path = scripting::ResolveScenarioPath(app.count("--scenario") ? scenario : scripting::DefaultScenarioPath());
  if (app.count("--duration")) {
    o.duration_s = util::ParseDuration(duration, {"--duration", "s", 0.0, util::kMaxDuration_s, "run", /*min_open=*/true});
  }
  if (app.count("--telemetry-every")) {
    // 0 (or anything below a frame): every frame; at most the longest run.
    o.telemetry_every_s = util::ParseDuration(telemetry_every, {"--telemetry-every", "s", 0.0, util::kMaxDuration_s, "run"});
  }
  if (app.count("--seed")) o.seed = util::ParseUnsigned64(seed, "--seed", "run");
  o.operator_path = operator_path;
  o.inputs_path = inputs_path;
  o.out_dir = out.empty() ? "runs/run-" + std::to_string(static_cast<long>(std::time(nullptr))) : out;
  for (const std::string& kv : answers) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument("run: --answer needs KEY=VALUE, got " + util::EchoValue(kv));
    o.answers.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  o.instructor = instructor;
  o.progress = !quiet;
  o.opm_path = opm;
  o.strict_operator = strict_operator;
  o.journal = !no_journal;
  if (app.count("--fail-on")) o.fail_on = control::ParseFailOn(fail_on, "run: --fail-on");
  if (!from.empty() || !at.empty()) ApplyBranchOptions(app, from, at, o);  // issue 11: branch_options.cpp
  const scripting::RunOutcome r = scripting::RunHeadless(o, std::cerr);
  // Bad input was reported as it was found (stderr); nothing ran, so no run line.
  if (r.exit_code == 2 && r.sim_s == 0.0) return 2;
  if (!quiet || r.exit_code != 0) {
    // The verdict line (control/run_verdict.hpp): the result and the operational record.
    const std::string verdict = !r.verdict_line.empty() ? r.verdict_line
                                : r.exit_code == 0      ? "PASS"
                                : r.exit_code == 1      ? "FAIL"
                                                        : "ERROR";
    fmt::print("{}: {} — {:.2f} d simulated in {:.2f} s ({:.0f}x real time), checks {} passed, {} failed\n", verdict,
               r.message, r.sim_s / 86400.0, r.wall_s,
               r.wall_s > 0 ? r.sim_s / r.wall_s : 0.0, r.checks_passed, r.checks_failed);
    if (r.exit_code != 2 || r.sim_s > 0) fmt::print("run folder: {}\n", o.out_dir);
  }
  std::fflush(stdout);
  return r.exit_code;
}

}  // namespace tiltops::cli
