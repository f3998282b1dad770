// The campaign sub-commands (see campaign_command.hpp). Parsing only: the work is in
// scripting/campaign_{file,runner,slurm,report}.
#include "cli/campaign_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaign/campaign_file.hpp"
#include "campaign/campaign_report.hpp"
#include "campaign/campaign_runner.hpp"
#include "campaign/campaign_slurm.hpp"
#include "scripting/scenario_loader.hpp"
#include "util/number.hpp"

namespace tiltops::cli {
namespace {

namespace fs = std::filesystem;
using campaign::CampaignTally;

int ParseOrExit(CLI::App& app, int argc, char** argv, int& exit_code) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    exit_code = app.exit(e);
    return 1;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "tiltops %s: %s (see tiltops %s --help)\n", app.get_name().c_str(), e.what(), app.get_name().c_str());
    exit_code = 2;
    return 1;
  }
  return 0;
}

double Duration(const std::string& text, const std::string& what) {
  if (text.empty()) return 0.0;
  try {
    return scripting::ParseDuration(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
}

// Returns the exit status: 0 when every run is done with a readable result.
int PrintReport(const std::string& dir, bool figures) {
  const campaign::ReportFiles r = campaign::WriteCampaignReport(dir, figures);
  std::fputs(r.text.c_str(), stdout);
  for (const std::string& w : r.warnings) std::fprintf(stderr, "campaign report: %s\n", w.c_str());
  std::printf("\nreport files: %s/results.csv, summary.json, report.md%s\n", dir.c_str(),
              figures ? ", figures/*.png" : "");
  return r.done == r.runs ? 0 : 1;
}

int ExitFor(const CampaignTally& t) { return t.done == t.total ? 0 : 1; }

int CmdStatus(int argc, char** argv) {
  CLI::App app("Where a campaign stands: runs done, failed, missing, and its Slurm jobs still queued.", "campaign status");
  std::string dir;
  app.add_option("DIR", dir, "campaign folder")->required();
  int code = 0;
  if (ParseOrExit(app, argc - 1, argv + 1, code) != 0) return code;
  dir = campaign::CampaignDir(dir);
  const CampaignTally t = campaign::Tally(dir);
  std::printf("campaign %s: %d runs, %d done, %d failed, %d not run yet%s\n", dir.c_str(), t.total, t.done, t.failed,
              t.missing, t.unreadable > 0 ? (", " + std::to_string(t.unreadable) + " unreadable").c_str() : "");
  const nlohmann::json m = campaign::ReadManifest(dir);
  for (const auto& r : m.at("runs")) {
    const campaign::CampaignRunState s = campaign::ReadRunState(dir, r.at("id").get<std::string>());
    if (s.state != "done" && s.state != "missing") {
      std::printf("  run %s: %s%s%s\n", r.at("id").get<std::string>().c_str(), s.state.c_str(),
                  s.exit_code >= 0 ? (" (exit " + std::to_string(s.exit_code) + ")").c_str() : "",
                  s.problem.empty() ? "" : (": " + s.problem).c_str());
    }
  }
  const std::vector<std::string> jobs = campaign::RecordedSlurmJobs(dir);
  if (!jobs.empty()) {
    const std::string q = campaign::SlurmQueue(jobs);
    std::printf("slurm jobs %s: %s\n", jobs.back().c_str(), q.empty() ? "none queued or running" : ("\n" + q).c_str());
    if (q.empty() && t.done < t.total) std::printf("resume with: tiltops campaign %s/campaign.lua --out %s\n", dir.c_str(), dir.c_str());
  }
  return ExitFor(t);
}

int CmdReport(int argc, char** argv) {
  CLI::App app("Tables, statistics and figures of a campaign folder: results.csv, summary.json, report.md, figures/.",
               "campaign report");
  std::string dir;
  bool no_figures = false;
  app.add_option("DIR", dir, "campaign folder")->required();
  app.add_flag("--no-figures", no_figures, "skip gnuplot");
  int code = 0;
  if (ParseOrExit(app, argc - 1, argv + 1, code) != 0) return code;
  dir = campaign::CampaignDir(dir);
  return PrintReport(dir, !no_figures);
}

int CmdCampaignRun(int argc, char** argv) {
  CLI::App app("One run of a campaign folder (what each Slurm array element runs).", "campaign-run");
  std::string dir, id, timeout;
  app.add_option("DIR", dir, "campaign folder")->required();
  app.add_option("ID", id, "run id (0007) or index (7)")->required();
  app.add_option("--timeout", timeout, "kill the run after this long (default: the campaign's)");
  int code = 0;
  if (ParseOrExit(app, argc, argv, code) != 0) return code;
  dir = campaign::CampaignDir(dir);
  const nlohmann::json m = campaign::ReadManifest(dir);
  const std::string run = campaign::ResolveRunId(m, id);
  const campaign::CampaignRunState s = campaign::ExecuteRun(dir, run, Duration(timeout, "--timeout"));
  std::printf("campaign-run %s %s: %s%s in %.2f s on %s\n", dir.c_str(), run.c_str(), s.state.c_str(),
              s.result.empty() ? "" : (" (" + s.result + ")").c_str(), s.wall_s, s.host.c_str());
  return s.state == "done" ? 0 : 1;
}

int CmdCampaign(int argc, char** argv) {
  CLI::App app(
      "Run a campaign: a sweep or a Monte Carlo of scenario fields, each run an ordinary run folder "
      "DIR/runs/<id>/. Resumable: a second invocation runs only what is missing or failed.\n"
      "  tiltops campaign status DIR     where it stands\n"
      "  tiltops campaign report DIR     results.csv, summary.json, report.md, figures/",
      "campaign");
  std::string file, out, backend = "local", timeout, partition, time, mem;
  std::vector<std::string> sbatch_options;
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  int jobs = cores > 0 ? static_cast<int>(cores) : 1;
  bool detach = false, no_report = false, dry_run = false;
  double poll_s = 2.0;
  app.add_option("FILE", file, "campaign file (procedures/campaigns/*.lua)")->required();
  app.add_option("--out", out, "campaign folder")->required();
  app.add_option("--backend", backend, "local (a process pool) or slurm (one sbatch --array)")
      ->check(CLI::IsMember({"local", "slurm"}));
  app.add_option("--jobs", jobs, "local: runs at a time (default: the number of cores)")->check(CLI::Range(1, 4096));
  app.add_option("--timeout", timeout, "kill a run after this long: 90s, 15m, 2h (default: the campaign's, else none)");
  app.add_flag("--detach", detach, "slurm: submit and return; then `tiltops campaign status DIR`");
  app.add_option("--partition", partition, "slurm: partition (default: the campaign's slurm.partition)");
  app.add_option("--time", time, "slurm: time limit per run, e.g. 00:30:00");
  app.add_option("--mem", mem, "slurm: memory per run, e.g. 1G");
  app.add_option("--sbatch-option", sbatch_options, "slurm: a further sbatch option, e.g. --qos=short (repeatable)");
  app.add_option("--poll", poll_s, "slurm: seconds between squeue polls")->check(CLI::Range(0.1, 600.0));
  app.add_flag("--no-report", no_report, "do not write the report at the end");
  app.add_flag("--dry-run", dry_run, "check the campaign and prepare DIR, run nothing");
  int code = 0;
  if (ParseOrExit(app, argc - 1, argv + 1, code) != 0) return code;
  if (detach && backend != "slurm") throw std::invalid_argument("campaign: --detach needs --backend slurm");
  // Runs execute in their own folders: a relative --out is made absolute once, here.
  out = campaign::CampaignDir(out);
  poll_s = util::CheckNumber(poll_s, {"--poll", "s", 0.1, 600.0, "campaign"});  // CLI::Range lets nan through

  const campaign::Campaign c = campaign::LoadCampaignFile(file);
  const std::vector<campaign::RunSpec> runs = campaign::ExpandRuns(c);
  campaign::ValidateCampaign(c, runs);  // before anything runs or is written
  campaign::PrepareCampaignDir(out, c, runs);
  const CampaignTally before = campaign::Tally(out);
  std::fprintf(stderr, "campaign %s: %d runs (%d done, %d to run) in %s\n", c.name.c_str(), before.total, before.done,
               before.total - before.done, out.c_str());
  if (dry_run) return 0;

  CampaignTally t;
  if (backend == "local") {
    campaign::LocalOptions o;
    o.jobs = jobs;
    o.timeout_s = Duration(timeout, "--timeout");
    t = campaign::RunLocal(out, o, std::cerr);
    std::fprintf(stderr, "campaign %s: %d runs run in %.1f s with %d jobs (%.2f runs/s); %d/%d done, %d failed%s\n",
                 c.name.c_str(), t.ran, t.wall_s, jobs, t.wall_s > 0 ? t.ran / t.wall_s : 0.0, t.done, t.total, t.failed,
                 t.unreadable > 0 ? (", " + std::to_string(t.unreadable) + " unreadable").c_str() : "");
  } else {
    campaign::SlurmOptions so = c.slurm;
    if (!partition.empty()) so.partition = partition;
    if (!time.empty()) so.time = time;
    if (!mem.empty()) so.mem = mem;
    so.extra.insert(so.extra.end(), sbatch_options.begin(), sbatch_options.end());
    const std::vector<std::string> ids = campaign::SubmitSlurm(out, so, Duration(timeout, "--timeout"), std::cerr);
    if (ids.empty()) std::fprintf(stderr, "campaign %s: nothing to submit, every run is done\n", c.name.c_str());
    if (detach) {
      std::printf("submitted %s; follow with: tiltops campaign status %s\n", ids.empty() ? "nothing" : ids.back().c_str(), out.c_str());
      return 0;
    }
    campaign::WaitSlurm(out, ids, poll_s, std::cerr);
    t = campaign::Tally(out);
    std::fprintf(stderr, "campaign %s: %d/%d done, %d failed, %d missing (a task that left no run.json: see %s/slurm/)\n",
                 c.name.c_str(), t.done, t.total, t.failed, t.missing, out.c_str());
  }
  if (!no_report) return std::max(PrintReport(out, true), ExitFor(t));
  return ExitFor(t);
}

}  // namespace

int RunCampaignCommand(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "campaign-run") return CmdCampaignRun(argc - 1, argv + 1);
  const std::string sub = argc > 2 ? argv[2] : "";
  if (sub == "status") return CmdStatus(argc - 1, argv + 1);
  if (sub == "report") return CmdReport(argc - 1, argv + 1);
  return CmdCampaign(argc, argv);
}

}  // namespace tiltops::cli
