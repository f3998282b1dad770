// Issue 29: axis ownership. A recovery procedure takes the pivot (or the torquer) for itself
// while the daily plan runs beside it: the one command queue (CommandQueue::Suspension)
// cancels everyone else's automatic commands on that axis when they fall due, and logs why.
#include "control/session.hpp"

#include <fmt/format.h>

namespace tiltops::control {

std::string Session::ClaimAxis(Axis axis, const std::string& procedure) {
  const std::string name(ToString(axis));
  if (procedure.empty()) return name + ": a claim needs the procedure's name";
  const std::string& owner = queue_.claimant(axis);
  if (owner == procedure) return {};
  if (!owner.empty()) return fmt::format("{} is held by procedure {}", name, owner);
  if (queue_.held(axis)) return fmt::format("{} is held by the operator (release {} first)", name, name);
  queue_.Claim(axis, procedure);
  Log(EventKind::kProcedure, procedure,
      fmt::format("{} claimed: automatic {} commands of the plan and the ground loop suspended until {} gives it back",
                  name, name, procedure));
  return {};
}

bool Session::ReleaseAxisClaim(Axis axis, const std::string& procedure, const std::string& why) {
  if (procedure.empty() || queue_.claimant(axis) != procedure) return false;
  queue_.Claim(axis, {});
  Log(EventKind::kProcedure, procedure,
      fmt::format("{} given back ({}): automatic {} commands resume", ToString(axis), why, ToString(axis)));
  return true;
}

}  // namespace tiltops::control
