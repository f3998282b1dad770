// The Slurm backend: one job array per campaign (`sbatch --array`), each element running
// `tiltops campaign-run DIR INDEX`, which executes one run exactly as the local backend does
// and writes its run.json. The campaign folder must be on a filesystem the compute nodes
// share; the executable (this one, /proc/self/exe, or an installed module) likewise.
//
//   DIR/slurm/job.sh            the batch script: the command only, no #SBATCH line and no
//                               text from the campaign or the command line
//   DIR/slurm/sbatch.json       the sbatch options it was submitted with (as arguments)
//   DIR/slurm/jobs.json         the submitted job ids (for `tiltops campaign status DIR`)
//   DIR/slurm/<job>_<index>.out a task's own output
//
// Array indices above Slurm's MaxArraySize (default 1001) are submitted as several arrays,
// each with an offset passed to the script.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "campaign/campaign_file.hpp"

namespace tiltops::campaign {

// "0-3,7,9-12" for the sorted indices given.
std::string ArraySpec(const std::vector<int>& indices);

// "tiltops-" and the campaign's name with anything but [A-Za-z0-9_.-] as '_' (64 at most).
std::string SlurmJobName(const std::string& campaign_name);
// The sbatch options of a campaign, each one argument (the job is submitted without a
// shell and its script holds none of them). Throws std::invalid_argument naming the field
// for a control character in any value, an option that is not one ("-..."), or --wrap.
std::vector<std::string> SbatchOptions(const std::string& dir, const std::string& campaign_name, const SlurmOptions& o);

// Submits every run that needs it; returns the job ids (empty: nothing to do). Throws
// std::runtime_error with sbatch's message when a submission fails.
// timeout_s > 0 overrides the campaign's per-run timeout in every task.
std::vector<std::string> SubmitSlurm(const std::string& dir, const SlurmOptions& options, double timeout_s,
                                     std::ostream& log);

// Polls squeue until none of the jobs is pending or running, with a progress line.
void WaitSlurm(const std::string& dir, const std::vector<std::string>& jobs, double poll_s, std::ostream& log);

// The jobs recorded in DIR/slurm/jobs.json and squeue's lines for those still queued.
std::vector<std::string> RecordedSlurmJobs(const std::string& dir);
std::string SlurmQueue(const std::vector<std::string>& jobs);

}  // namespace tiltops::campaign
