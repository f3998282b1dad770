// The instructor's language (issue 11): faults injected live from the console's `:` line
// in instructor mode. Operators never reach it (the operator language refuses `fault`),
// and its lines are the instructor's record (the journal's faults tables), never the
// operator's log.
//
//   fault KIND [PARAMETER...] [at TIME] [for DURATION]
//   fault clear ID            fault list
//
// KIND is a name of sim::FaultKinds() with blanks or underscores ("earth_sensor bias" =
// "earth_sensor_bias"); its parameters, in order:
//   earth_sensor bias roll|pitch DEG      earth_sensor noise FACTOR     earth_sensor dropout
//   sensor intrusion sun|moon [PEAK_DEG]  telemetry gap                 uplink loss
//   uplink delay DURATION                 wheel torque degradation FACTOR
//   pivot stuck                           pivot drift DEG_S
//   torquer stuck on | failed off | reversed                            geomagnetic disturbance FACTOR
// TIME and DURATION in the one time grammar (util/time_grammar.hpp); no `at`: now; no
// `for`: until cleared.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "control/operator_language.hpp"
#include "control/session.hpp"
#include "sim/fault_spec.hpp"

namespace tiltops::control {

// True for a line the instructor language takes (its first word is `fault`).
bool IsInstructorLine(const std::string& line);
// The spec of a `fault KIND ...` line at `now`. Throws std::invalid_argument naming what
// is wrong ("fault pivot drift: rate must be a number in deg/s, got 'x'").
sim::FaultSpec ParseFaultLine(const std::string& line, double now);
// Why `spec` would be refused by Session::InjectFault (issue 28: it repeats a fault not
// cleared over the same time, which would be one fault logged as two); empty when it would not.
std::string FaultConflict(const Session& session, const sim::FaultSpec& spec);
// Runs a `fault ...` line on the session (inject, clear, list).
OperatorResult ExecuteInstructorLine(Session& session, const std::string& line);
// The language's forms (as OperatorSyntax, without a first word: every line starts `fault`);
// the kinds and their parameters are sim::FaultKinds(). A test runs every example.
struct InstructorSyntax {
  const char* syntax;
  const char* doc;
  const char* example;
};
std::span<const InstructorSyntax> InstructorSyntaxTable();
std::string InstructorLanguageHelp();
// "fault #3 pivot_stuck  01:00:00 → 03:00:00  active (instructor)", one per fault.
std::vector<std::string> DescribeFaults(const Session& session);

}  // namespace tiltops::control
