// `tiltops campaign FILE.lua --out DIR [--backend local|slurm] [--jobs N] [--detach] ...`,
// `tiltops campaign status DIR`, `tiltops campaign report DIR` and `tiltops campaign-run DIR ID`
// (the body of one Slurm array element). argv[1] is "campaign" or "campaign-run".
// Exit codes: 0 every run done, 1 some run failed (error, crash, timeout) or is missing,
// 2 bad input.
#pragma once

namespace tiltops::cli {

int RunCampaignCommand(int argc, char** argv);

}  // namespace tiltops::cli
