#include "cli/branch_options.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "scripting/branch_point.hpp"

namespace tiltops::cli {

using namespace console;  // the console this front end starts
namespace {

// The parent's identity is the replay's: nothing that would change it may be given again.
void RefuseConflicts(const CLI::App& app, const std::string& command, std::initializer_list<const char*> options) {
  for (const char* opt : options) {
    if (app.count(opt) > 0) {
      throw std::invalid_argument(fmt::format(
          "{}: {} cannot be given with --from (a branch runs its parent's scenario, seed and procedure; a "
          "procedure given with --from starts beside the parent's at the branch point)",
          command, opt));
    }
  }
}

scripting::BranchPoint Plan(const std::string& command, const std::string& from, const std::string& at) {
  if (from.empty()) throw std::invalid_argument(command + ": --at needs --from DIR (the run to branch)");
  if (at.empty()) throw std::invalid_argument(command + ": --from needs --at TIME or --at MARK (where to branch)");
  try {
    return scripting::PlanBranch(from, at, "--from");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(command + ": " + e.what());
  }
}

}  // namespace

void ApplyBranchOptions(const CLI::App& app, const std::string& from, const std::string& at, scripting::RunOptions& o) {
  RefuseConflicts(app, "run", {"--scenario", "--seed", "--opm"});
  scripting::BranchPoint b = Plan("run", from, at);
  o.scenario_path = b.scenario_file;
  o.seed = b.parent.seed;
  // Issue 29: a procedure named here (a recovery to rehearse from the branch point) starts
  // beside the parent's, which the replay needs as it ran.
  if (app.count("procedure") > 0) {
    o.branch_procedure = o.procedure_path;
    (void)scripting::BranchProcedureLine(o.branch_procedure);  // refused now, not after the replay
  }
  o.procedure_path = b.parent.procedure;
  if (app.count("--duration") == 0) o.duration_s = b.parent.end_t_s;  // as long as the parent ran
  if (!(o.duration_s >= b.t_s)) {
    throw std::invalid_argument(fmt::format("run: --duration must reach the branch point {} ({:.3f} s)", b.label, b.t_s));
  }
  if (app.count("--out") == 0) o.out_dir = scripting::NextBranchDir(from);
  o.branch = std::move(b);
}

void ApplyConsoleBranchOptions(const CLI::App& app, const std::string& from, const std::string& at, ConsoleOptions& o) {
  RefuseConflicts(app, "console", {"--scenario", "--no-procedure"});
  scripting::BranchPoint b = Plan("console", from, at);
  o.scenario_path = b.scenario_file;
  if (app.count("--procedure") > 0) {  // issue 29: beside the parent's, from the branch point
    o.branch_procedure = o.procedure_path;
    (void)scripting::BranchProcedureLine(o.branch_procedure);
  }
  o.procedure_path = b.parent.procedure;
  o.no_procedure = b.parent.procedure.empty();
  if (app.count("--out") == 0) o.out_dir = scripting::NextBranchDir(from);
  o.branch = std::make_shared<scripting::BranchPoint>(std::move(b));
}

}  // namespace tiltops::cli
