// The run's verdict: what summary.json's "result" says and the exit code that says the
// same, with the reasons. One function decides both, from the facts of the run, so that
// the two can never disagree.
//
//   result         exit      when
//   "error"        2         bad procedure (Lua error, not started), simulation failure, a
//                            failed write to the run folder, a rejected operator line under
//                            --strict-operator
//   "interrupted"  128 + n   SIGINT / SIGTERM / SIGHUP before the requested duration
//   "aborted"      1         the procedure was aborted
//   "fail"         1         a check failed, or an operator line was rejected
//   "fail"         1         --fail-on / the scenario's fail_on names an operational fact the
//                            run has (a red alarm, a command that failed verification, a
//                            limit violated)
//   "pass"         0         none of the above
//
// Beside the checks, the operational record (issue 28): red alarms raised, commands that
// failed verification, limits whose alarm was raised. It is always reported (the verdict
// line "PASS with 2 red alarms, 4 commands failed verification", summary.json "operations")
// and fails the run only where fail_on asks for it.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace tiltops::control {

class Session;

// What the satellite did against what it was told, beside the checks.
struct OperationalRecord {
  int red_alarms = 0;                      // onsets at red and escalations to red
  int yellow_alarms = 0;                   // onsets at yellow
  int commands_unverified = 0;             // commands whose verification failed
  std::vector<std::string> limits_violated;  // limit names whose alarm was raised, in limit order
};

// Which facts of the record fail a run: `--fail-on red,unverified,limits` or a scenario's
// `fail_on = "red,unverified"`. "none" (or empty) is none of them.
struct FailOn {
  bool red = false;         // a red alarm was raised
  bool unverified = false;  // a command failed verification
  bool limits = false;      // any limit's alarm (yellow or red) was raised
  bool any() const { return red || unverified || limits; }
};
// Throws std::invalid_argument naming `where` and the word that is not one of them.
FailOn ParseFailOn(std::string_view text, std::string_view where);
std::string FailOnText(const FailOn& f);  // "red,unverified", "none"

// The record of a session so far (its alarm counts and command verification).
OperationalRecord OperationalRecordOf(const Session& session);
// "2 red alarms, 4 commands failed verification, limits violated: pivot, yaw_err"; "" when clean.
std::string RecordText(const OperationalRecord& r);

struct RunFacts {
  double requested_s = std::nan("");
  double simulated_s = 0.0;
  int signal = 0;                      // the signal that ended the run, 0 if none
  int checks_failed = 0;
  std::string procedure_state;         // "" without a procedure; "finished", "aborted", ...
  std::string procedure_error;         // the Lua error or the abort reason
  bool procedure_errored = false;      // a Lua error, or it could not start
  std::string simulation_error;        // non-empty: AdvanceTo failed
  std::string write_failure;           // non-empty: a write to the run folder failed
  int operator_rejected = 0;           // operator lines the session refused
  bool strict_operator = false;        // --strict-operator
  std::string first_rejection;         // "operator.txt:8: pivot step 9: ..."
  std::vector<std::string> rejections; // every one, as printed on stderr
  OperationalRecord record;            // OperationalRecordOf(session) at the end of the run
  std::optional<FailOn> fail_on;       // --fail-on; unset: the scenario's fail_on
};

struct RunVerdict {
  std::string result = "pass";
  int exit_code = 0;
  std::string reason;                  // one line: the first of the reasons
  std::vector<std::string> reasons;    // every reason it is not a pass, most serious first
  std::string interrupted;             // "SIGTERM" when interrupted
  std::string record;                  // RecordText(facts.record)
  std::string line;                    // "PASS", "PASS with 2 red alarms, ...", "FAIL with ..."
};

RunVerdict DecideVerdict(const RunFacts& facts);
// The record and (where not given) the scenario's fail_on from the session, then the verdict.
RunVerdict DecideVerdict(RunFacts& facts, const Session& session);
std::string SignalName(int signal);  // "SIGINT", "SIGTERM", "SIGHUP", else "signal N"

// summary.json's "operator" (rejected lines), "operations" (the record and fail_on),
// "verdict" (the line), "result", "reasons", "exit_code" and, when interrupted,
// "interrupted" with the requested and simulated durations.
void AddVerdict(nlohmann::ordered_json& summary, const RunVerdict& verdict, const RunFacts& facts);

// The first failed write of whatever writes the run folder, "" if none. Reads a
// `failed()` / `failure()` (or `error()`) pair (the recorder's write status) when the type has one, so a
// fake can stand in for it in tests.
template <class Writer>
std::string WriteFailureOf(const Writer* w) {
  if constexpr (requires(const Writer& r) {
                  { r.failed() } -> std::convertible_to<bool>;
                  { r.failure() } -> std::convertible_to<std::string>;
                }) {
    if (w != nullptr && w->failed()) return std::string(w->failure());
  } else if constexpr (requires(const Writer& r) {
                         { r.failed() } -> std::convertible_to<bool>;
                         { r.error() } -> std::convertible_to<std::string>;
                       }) {
    if (w != nullptr && w->failed()) return std::string(w->error());  // persistence::Recorder
  }
  return {};
}

}  // namespace tiltops::control
