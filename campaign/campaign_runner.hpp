// A campaign folder and the runs in it:
//
//   DIR/campaign.json        the manifest: the campaign as loaded, every run's id, seed and
//                            parameter values (what `campaign-run DIR ID` executes)
//   DIR/campaign.lua         a copy of the campaign file
//   DIR/runs/<id>/           an ordinary run folder (telemetry.csv, summary.json, ...) plus
//       scenario.lua         its own scenario: extends the base, the run's seed and values
//       command.txt          the command that re-runs it by hand
//       log.txt              the child's stdout and stderr
//       run.json             written last, by the parent: state, exit code, signal, wall time
//
// Each run is `tiltops run` in a child process (this very executable, /proc/self/exe), in
// its run folder, so a crash or a timeout is recorded and never stops the campaign. A run is
// "done" when the child exited 0 or 1 (it simulated to the end; summary.json's result says
// pass or fail), "error" (exit 2 or other), "crashed" (killed by a signal) or "timeout";
// "unreadable" when it ended but its summary.json (or later its run.json) is missing,
// half-written or of the wrong shape (`problem` says which file and field): never a pass.
// Resuming runs what has no run.json or is not done.
//
// DIR may be relative: every function here makes it absolute first (the runs execute in
// their own folders). The manifest records the hash of every file the runs read
// (campaign_inputs.hpp); preparing, running or resuming after one of them changed is
// refused, naming the file.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/campaign_file.hpp"

namespace tiltops::campaign {

struct CampaignRunState {
  std::string state = "missing";  // done, error, crashed, timeout, unreadable, missing
  std::string problem;            // unreadable: "runs/0003/summary.json: unreadable: ..."
  int exit_code = -1;
  int signal = 0;
  double wall_s = 0.0;
  double cpu_s = 0.0;  // user + system CPU of the child (what the run costs on an idle core)
  double started_unix = 0.0, ended_unix = 0.0;
  std::string result;  // summary.json's "result" ("pass", "fail"), if any
  std::string host;
};

bool NeedsRun(const CampaignRunState& s);

// The manifest of a campaign (see above). Throws std::invalid_argument when DIR already
// holds a different campaign.
nlohmann::json MakeManifest(const Campaign& c, const std::vector<RunSpec>& runs);
// Creates DIR, or checks that it holds this same campaign; writes the manifest, the copy of
// the campaign file and every run's scenario.lua and command.txt.
void PrepareCampaignDir(const std::string& dir, const Campaign& c, const std::vector<RunSpec>& runs);
nlohmann::json ReadManifest(const std::string& dir);

std::string RunDir(const std::string& dir, const std::string& id);
CampaignRunState ReadRunState(const std::string& dir, const std::string& id);
// The run's id from an id ("0007") or an index ("7"); throws std::invalid_argument.
std::string ResolveRunId(const nlohmann::json& manifest, const std::string& id_or_index);

struct LocalOptions {
  int jobs = 1;
  double timeout_s = 0.0;  // 0: the campaign's
  bool progress = true;
};

struct CampaignTally {
  int total = 0, done = 0, failed = 0, unreadable = 0, missing = 0, ran = 0;
  double wall_s = 0.0;
};

// Runs every run that needs it with up to `jobs` children; a progress line on `log`.
CampaignTally RunLocal(const std::string& dir, const LocalOptions& o, std::ostream& log);
// One run, in a child, waiting for it (the Slurm task's body). Returns its state.
CampaignRunState ExecuteRun(const std::string& dir, const std::string& id, double timeout_s);

CampaignTally Tally(const std::string& dir);

// DIR as an absolute, normalized path (what every function above works with).
std::string CampaignDir(const std::string& dir);

// The path of this executable (for children and job scripts).
std::string SelfExecutable();

}  // namespace tiltops::campaign
