#include "console/record_view.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "control/command.hpp"
#include "persistence/journal.hpp"
#include "sim/units.hpp"

namespace tiltops::console {
namespace {

std::string At(double t) { return std::isfinite(t) ? FormatClock(t) : std::string("-"); }

}  // namespace

std::string CommandRecordText(const control::Session& session, int id) {
  const control::Command* c = session.queue().Find(id);
  std::string args;
  std::vector<persistence::Journal::RetiredCommand> retired;
  if (c == nullptr && id < session.queue().first_retained_id() && session.journal() != nullptr) {
    // Left memory two days after it closed: its record is in the journal.
    try {
      retired = session.journal()->RetiredCommands(id + 1, 1);
    } catch (const std::runtime_error&) {
    }
    if (!retired.empty() && retired[0].command.id == id) {
      c = &retired[0].command;
      args = retired[0].args;
    }
  }
  if (c == nullptr) return "no command #" + std::to_string(id);
  if (args.empty()) args = control::DescribeArgs(*c);
  std::string s = "#" + std::to_string(c->id) + " " + std::string(control::ToString(c->kind)) + ", " +
                  std::string(control::ToString(c->state)) + "\n";
  s += "source: " + std::string(control::ToString(c->source)) + " (" + c->origin + ")\n";
  s += "time tag " + At(c->t_tag) + "   created " + At(c->t_created) + "\n";
  s += "armed " + At(c->t_armed) + "   sent " + At(c->t_sent) + "   executed " + At(c->t_executed) + "   closed " +
       At(c->t_closed) + "\n";
  s += "arguments: " + args + (c->closed_loop ? " (closed loop, Eq. 37)" : "") + "\n";
  if (c->verification != control::VerificationState::kNone || !c->verification_reason.empty()) {  // issue 11
    s += "verification: " + std::string(control::ToString(c->verification)) + " at " + At(c->t_verified) +
         (c->verification_reason.empty() ? "" : " — " + c->verification_reason) + "\n";
  }
  auto value = [&](double v) -> std::string {
    if (std::isnan(v)) return "-";
    switch (c->kind) {
      case control::CommandKind::kPivotPair: return FormatSigned(deg(v), 6) + " deg/s";
      case control::CommandKind::kTorquer: return FormatSigned(v, 0);
      default: return FormatSigned(deg(v), 6) + " deg";
    }
  };
  s += "planned " + value(c->planned) + "   final " + value(c->final_value) + "\n";
  if (!c->why.empty()) s += "why: " + c->why + "\n";
  if (!c->reason.empty()) s += "reason: " + c->reason + "\n";
  return s;
}

std::string LogRecordText(const LogRow& row) {
  return row.time + "  " + row.kind + " from " + row.source + " (event " + std::to_string(row.seq) + ")\n" + row.text;
}

std::string ProcedureRecordText(const ProcedureModel& m) {
  if (!m.loaded) return "no procedure";
  const scripting::ProcedureView& v = m.view;
  std::string s = v.name + " (" + v.path + "): " + m.state + "\n";
  if (!v.state_text.empty()) s += v.state_text + "\n";
  if (!v.current_step.empty()) s += "step: " + v.current_step + "\n";
  s += "line " + std::to_string(v.current_line) + "; checks " + std::to_string(m.passed) + " passed, " +
       std::to_string(m.failed) + " failed\n";
  if (!v.error.empty()) s += "error: " + v.error + "\n";
  return s;
}

}  // namespace tiltops::console
