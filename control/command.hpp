// Time-tagged spacecraft commands. Every command — the automatic ground loop's, a plan's,
// a procedure's, an operator's — is an entry of the one command queue, with a source and
// a life cycle:  planned → armed → sent → executed,  or cancelled / rejected (with why).
// Apart from the life cycle, an executed command's verification (control/command_verification.hpp):
// pending until telemetry shows its effect (verified) or its window closes without it (failed).
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace tiltops::control {

enum class CommandKind { kPitchReference, kPitchBias, kPivotPair, kPivotStep, kTorquer };
enum class CommandSource { kPlan, kProcedure, kOperator, kGroundLoop };
enum class CommandState { kPlanned, kArmed, kSent, kExecuted, kCancelled, kRejected };
// kNone: no check applies (not executed, or a kind/time without an expected effect).
enum class VerificationState { kNone, kPending, kVerified, kFailed };
// Axes that can be held; "all" in the operator language names the three of them.
enum class Axis { kPitch = 0, kPivot = 1, kTorquer = 2 };
inline constexpr int kAxisCount = 3;

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Command {
  int id = 0;
  CommandKind kind = CommandKind::kPitchReference;
  CommandSource source = CommandSource::kGroundLoop;
  std::string origin;        // who: "ground loop", the procedure's name, "operator"
  double t_tag = 0.0;        // when it is to be sent
  CommandState state = CommandState::kPlanned;
  double t_created = 0.0, t_armed = kNaN, t_sent = kNaN, t_executed = kNaN, t_closed = kNaN;

  // Arguments (SI). Which are used depends on the kind:
  //   kPitchReference: value = θ_ref, rate = θ̇_ref     kPitchBias: value = bias
  //   kPivotPair: rate = γ̇, tau, gap                   kPivotStep: value = Δγ (one pulse)
  //   kTorquer: polarity
  double value = 0.0, rate = 0.0, tau = 0.0, gap = 0.0;
  int polarity = 0;
  // A closed-loop pivot pair: its rate is computed from the estimate when it is armed.
  bool closed_loop = false;
  // What the schedule shows: the value planned when it was created and the final value
  // when it was armed (rate for pairs, Δγ for steps, polarity, reference).
  double planned = kNaN, final_value = kNaN;
  int orbit_knowledge = 0;   // issue 13: K<n>, the orbit knowledge it was planned with
  std::string why;           // why it is commanded (the controller's reasoning)
  std::string reason;        // why it was cancelled or rejected
  VerificationState verification = VerificationState::kNone;
  double t_verified = kNaN;          // when it was verified or failed
  std::string verification_reason;   // what telemetry showed

  // A routine pitch-reference update that executed: not history (the console's History and
  // the journal's read-back show a pitch update only when something went wrong with it).
  bool is_routine() const { return kind == CommandKind::kPitchReference && state == CommandState::kExecuted; }
  bool is_open() const {
    return state == CommandState::kPlanned || state == CommandState::kArmed ||
           state == CommandState::kSent;
  }
  // The pivot change a pivot command makes.
  double pivot_delta() const;
};

Axis AxisOf(CommandKind kind);
std::string_view ToString(CommandKind kind);
std::string_view ToString(CommandSource source);
std::string_view ToString(CommandState state);
std::string_view ToString(VerificationState state);  // "-", "pending", "verified", "failed"
std::string_view ToString(Axis axis);
std::optional<CommandKind> ParseCommandKind(std::string_view name);
std::optional<Axis> ParseAxis(std::string_view name);
// The command's arguments in user units, e.g. "rate=+0.0123 deg/s tau=10 s".
std::string DescribeArgs(const Command& c);

}  // namespace tiltops::control
