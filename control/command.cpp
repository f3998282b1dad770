#include "control/command.hpp"

#include <fmt/format.h>

#include "sim/units.hpp"

namespace tiltops::control {

double Command::pivot_delta() const {
  switch (kind) {
    case CommandKind::kPivotPair: return 2.0 * rate * tau;
    case CommandKind::kPivotStep: return value;
    default: return 0.0;
  }
}

Axis AxisOf(CommandKind kind) {
  switch (kind) {
    case CommandKind::kPitchReference:
    case CommandKind::kPitchBias: return Axis::kPitch;
    case CommandKind::kPivotPair:
    case CommandKind::kPivotStep: return Axis::kPivot;
    case CommandKind::kTorquer: return Axis::kTorquer;
  }
  return Axis::kPitch;
}

std::string_view ToString(CommandKind kind) {
  switch (kind) {
    case CommandKind::kPitchReference: return "pitch_ref";
    case CommandKind::kPitchBias: return "pitch_bias";
    case CommandKind::kPivotPair: return "pivot_pair";
    case CommandKind::kPivotStep: return "pivot_step";
    case CommandKind::kTorquer: return "torquer";
  }
  return "?";
}

std::string_view ToString(VerificationState state) {
  switch (state) {
    case VerificationState::kNone: return "-";
    case VerificationState::kPending: return "pending";
    case VerificationState::kVerified: return "verified";
    case VerificationState::kFailed: return "failed";
  }
  return "?";
}

std::string_view ToString(CommandSource source) {
  switch (source) {
    case CommandSource::kPlan: return "plan";
    case CommandSource::kProcedure: return "procedure";
    case CommandSource::kOperator: return "operator";
    case CommandSource::kGroundLoop: return "ground_loop";
  }
  return "?";
}

std::string_view ToString(CommandState state) {
  switch (state) {
    case CommandState::kPlanned: return "planned";
    case CommandState::kArmed: return "armed";
    case CommandState::kSent: return "sent";
    case CommandState::kExecuted: return "executed";
    case CommandState::kCancelled: return "cancelled";
    case CommandState::kRejected: return "rejected";
  }
  return "?";
}

std::string_view ToString(Axis axis) {
  switch (axis) {
    case Axis::kPitch: return "pitch";
    case Axis::kPivot: return "pivot";
    case Axis::kTorquer: return "torquer";
  }
  return "?";
}

std::optional<CommandKind> ParseCommandKind(std::string_view n) {
  for (CommandKind k : {CommandKind::kPitchReference, CommandKind::kPitchBias, CommandKind::kPivotPair,
                        CommandKind::kPivotStep, CommandKind::kTorquer}) {
    if (n == ToString(k)) return k;
  }
  return std::nullopt;
}

std::optional<Axis> ParseAxis(std::string_view n) {
  for (Axis a : {Axis::kPitch, Axis::kPivot, Axis::kTorquer}) {
    if (n == ToString(a)) return a;
  }
  return std::nullopt;
}

std::string DescribeArgs(const Command& c) {
  std::string buf;
  switch (c.kind) {
    case CommandKind::kPitchReference:
      buf = fmt::format("ref={:+.5f} deg", deg(c.value));
      break;
    case CommandKind::kPitchBias:
      buf = fmt::format("bias={:+.4f} deg", deg(c.value));
      break;
    case CommandKind::kPivotPair:
      if (c.closed_loop && c.state == CommandState::kPlanned) {
        buf = fmt::format("rate=auto (plan {:+.4f} deg/s) tau={:.0f} s", deg(c.planned), c.tau);
      } else {
        buf = fmt::format("rate={:+.4f} deg/s tau={:.0f} s step={:+.3f} deg", deg(c.rate), c.tau,
                      deg(2.0 * c.rate * c.tau));
      }
      break;
    case CommandKind::kPivotStep:
      buf = fmt::format("step={:+.3f} deg", deg(c.value));
      break;
    case CommandKind::kTorquer:
      buf = fmt::format("polarity={:+}", c.polarity);
      break;
  }
  return buf;
}

}  // namespace tiltops::control
