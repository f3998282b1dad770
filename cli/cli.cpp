#include "cli/cli.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/campaign_command.hpp"
#include "cli/check_command.hpp"
#include "cli/console_command.hpp"
#include "cli/ephemeris_command.hpp"
#include "cli/forecast_command.hpp"
#include "cli/journal_command.hpp"
#include "cli/plot_command.hpp"
#include "cli/reference_command.hpp"
#include "cli/run_command.hpp"
#include "cli/test_command.hpp"
#include "scripting/signal_guard.hpp"
#include "tiltops_version.hpp"
#include "util/echo_value.hpp"

namespace tiltops::cli {
namespace {

struct Subcommand {
  const char* name;
  int (*run)(int argc, char** argv);  // argv[1] is `name`
  const char* summary;                // one line for `tiltops --help`
};

// One row a sub-command: the dispatch and the top-level help are both made from it.
constexpr Subcommand kSubcommands[] = {
    {"console", RunConsoleCommand, "the operator console (the default: `tiltops [OPTIONS]`)"},
    {"run", RunRunCommand, "headless run into a run folder; exit 0 pass, 1 a check failed, 2 bad input"},
    {"reference", RunReferenceCommand, "reference attitudes of the inclined orbit as CSV (paper Fig. 2)"},
    {"plot", RunPlotCommand, "PNG figures of a run folder (paper Figs. 2, 5, 6, 8, 9)"},
    {"check", RunCheckCommand, "syntax, command names and arguments of procedures, without running"},
    {"test", RunTestCommand, "procedure tests, headless (default procedures/tests)"},
    {"ephemeris", RunEphemerisCommand, "the satellite's ephemeris: program-track CSV or the IESS-412 11-parameter set"},
    {"forecast", RunForecastCommand, "years of inclination drift against the daily plan's limits (end of inclined-orbit life)"},
    {"journal", RunJournalCommand, "a run's session journal (session.db) as an operator's log, or an SQL query"},
    {"campaign", RunCampaignCommand, "sweeps and Monte Carlo of runs, locally or on Slurm; status, report"},
    {"campaign-run", RunCampaignCommand, "one run of a campaign (what a Slurm array task executes)"},
};

std::string Usage() {
  std::string u =
      "tiltops " TILTOPS_VERSION " — inclined-orbit attitude operations console (KOREASAT-class bias-momentum GEO)\n"
      "\n"
      "usage: tiltops [COMMAND] [OPTIONS]\n";
  for (const Subcommand& c : kSubcommands) u += fmt::format("  tiltops {:<12} {}\n", c.name, c.summary);
  u += "  tiltops --help | --version\n"
       "\n"
       "`tiltops COMMAND --help` lists a command's options. Durations and time tags: 90, 90s, 15m, 1.5h, 3d,\n"
       "01:30:00, 1d01:00:00. Scenarios: a path or a name in procedures/scenarios/.\n";
  return u;
}

}  // namespace

int RunCli(int argc, char** argv) {
  try {
    const std::string first = argc > 1 ? argv[1] : "";
    if (first == "--help" || first == "-h" || first == "help") {
      std::fputs(Usage().c_str(), stdout);
      return 0;
    }
    if (first == "--version") {
      std::puts("tiltops " TILTOPS_VERSION);
      std::puts("SUNDIALS " TILTOPS_SUNDIALS_VERSION ", CVODE " TILTOPS_CVODE_BUILD);
      return 0;
    }
    for (const Subcommand& c : kSubcommands) {
      if (first == c.name) return c.run(argc, argv);
    }
    if (!first.empty() && first[0] != '-') {
      throw std::invalid_argument("unknown command " + util::EchoValue(first) + " (see tiltops --help)");
    }
    // Options only: the console, as if `tiltops console OPTIONS` had been typed.
    std::vector<char*> args(argv, argv + argc);
    std::string console = "console";
    args.insert(args.begin() + 1, console.data());
    return RunConsoleCommand(static_cast<int>(args.size()), args.data());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "tiltops %s\n", util::BoundMessage(e.what()).c_str());  // issue 26: at most 64 KiB
    return 2;
  } catch (const scripting::Interrupted& e) {  // issue 26: the interrupted verdict, 128 + signal
    std::fprintf(stderr, "tiltops: %s\n", e.what());
    return 128 + e.signal();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tiltops: error: %s\n", util::BoundMessage(e.what()).c_str());
    return 2;
  }
}

}  // namespace tiltops::cli
