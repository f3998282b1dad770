// A session owns the truth simulator, the ground loop (EKF, reference, controllers), the
// one command queue, the event log and the running procedures (through ProcedureHost),
// and advances one simulated clock. Single-threaded and deterministic for a given
// scenario, seed and input sequence: stopping the clock at any time (a console frame, an
// operator input) never changes the numbers.
//
// Order of work at one instant: telemetry frame (EKF update, record, limits, watchdogs) →
// ground-loop cycles (pitch 20 s, torquer 16 s, pivot schedule) → due commands (arm →
// validate → send → execute) → procedures whose wake-up time has come.
#pragma once

#include <array>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "control/alarms.hpp"
#include "control/command.hpp"
#include "control/command_queue.hpp"
#include "control/command_verification.hpp"
#include "control/detection.hpp"
#include "control/ekf.hpp"
#include "control/event_log.hpp"
#include "util/frame_lookahead.hpp"
#include "control/innovation_window.hpp"
#include "control/limits.hpp"
#include "control/orbit_log.hpp"
#include "control/pitch_control.hpp"
#include "control/pivot_control.hpp"
#include "control/reference.hpp"
#include "service/service.hpp"
#include "control/space_link.hpp"
#include "control/run_verdict.hpp"
#include "control/session_record.hpp"
#include "control/telemetry_history.hpp"
#include "control/torquer_control.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace tiltops::control {

// summary.json's text: one top-level key a line, each value compact.
std::string SummaryText(const nlohmann::ordered_json& summary);

struct AdvanceResult {
  enum class Status { kReached, kHalted, kFailed };
  Status status = Status::kReached;
  std::string message;
  bool ok() const { return status == Status::kReached; }
};

// What an operator or a procedure asks for. Unset numbers take the scenario's values.
struct CommandRequest {
  CommandKind kind = CommandKind::kPivotPair;
  CommandSource source = CommandSource::kOperator;
  std::string origin = "operator";
  double t_tag = kNaN;      // NaN: now
  double value = 0.0;       // pitch_ref/pitch_bias: rad; pivot_step: Δγ rad
  double rate = kNaN;       // pivot_pair: γ̇ rad/s; NaN with closed_loop = computed at arming
  double tau = kNaN;        // pivot_pair: s (NaN: scenario τ)
  int polarity = 0;         // torquer
  bool closed_loop = false; // pivot_pair: rate from the estimate when armed (Eq. 37)
  std::string why;
  // Reject at once what would be rejected when sent, judged against the state predicted
  // at its execution time (the operator language sets it: an operator learns it when
  // typing the command, not minutes later).
  bool check_predicted = false;
};

struct SubmitResult {
  bool ok = false;
  int id = 0;              // also set for a rejected command (it is logged in the queue)
  std::string message;     // the reply to an operator or a procedure; the error of a rejection;
                           // empty for the ground loop's own accepted commands
};

struct CheckRecord {
  double t_s = 0.0;
  std::string procedure;
  std::string text;
  bool passed = false;
  bool fatal = false;      // require_that: the procedure stopped
};

// Implemented by scripting/: the procedures that run in the session's clock.
class ProcedureHost {
 public:
  virtual ~ProcedureHost() = default;
  virtual double NextWakeTime() const = 0;     // sim::kNever when nothing waits on time
  virtual void Wake(double t) = 0;             // resume every procedure due at t
  virtual void OnFrame(const FrameRecord&) {}  // watchdogs, wait_for predicates
};

// Where the session spent its wall time (summary.json "performance"): the time in AdvanceTo, by phase: the truth (CVODE), the EKF, the ground loop and the
// command queue, the frame's record (reference, service, history, files, journal, alarms),
// procedures. Each instant is in exactly one phase: they add up to the time in AdvanceTo.
struct SessionTiming {
  double sim_s = 0.0, ekf_s = 0.0, control_s = 0.0, record_s = 0.0, procedure_s = 0.0;
};

class Session {
 public:
  explicit Session(sim::Scenario scenario);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // --- the clock ---
  double time() const { return t_; }
  AdvanceResult AdvanceTo(double t);
  AdvanceResult AdvanceBy(double dt) { return AdvanceTo(t_ + dt); }
  // Stop the AdvanceTo in progress after the current instant (a procedure's abort of the
  // run, a fatal check). Cleared by the next AdvanceTo.
  void RequestHalt(std::string why);
  // Checked every few hundred instants of AdvanceTo: when it returns true the advance
  // stops (halted, "stopped"). Headless runs stop on SIGINT/SIGTERM/SIGHUP this way
  // however long a single advance is.
  void SetStopCheck(std::function<bool()> stop) { stop_check_ = std::move(stop); }
  // Tag of the next open command other than routine pitch-reference updates.
  double NextCommandTime() const;

  // --- what the ground sees ---
  const sim::Scenario& scenario() const { return scenario_; }
  const ReferenceModel& reference() const { return reference_; }  // the ground's knowledge
  const service::ServiceMonitor& service() const { return service_; }  // issue 14
  // --- orbit knowledge (issue 13, control/orbit_knowledge.hpp) ---
  // The reference from the truth orbit (pointing errors are measured against it).
  const ReferenceModel& truth_reference() const { return truth_reference_; }
  // Replace the ground's orbit knowledge with an orbit-determination product (elements at
  // its own epoch); the truth orbit never changes. Throws std::invalid_argument.
  void UpdateOrbitKnowledge(const sim::OrbitParams& message, const std::string& source);
  // Whether the frame's reference is computed ahead on a second core (on where one is free;
  // the numbers are the same bits either way: tests compare the two).
  void set_reference_ahead(bool on) {
    reference_lookahead_wanted_ = on;
    if (!on) reference_lookahead_.reset();
  }
  long reference_ahead_served() const { return reference_lookahead_ ? reference_lookahead_->served() : 0; }
  int orbit_updates() const { return orbit_updates_; }
  // The knowledge in force: "K0 scenario EPOCH", then "K<n> <message epoch>" per update;
  // every command carries the id it was made with (Command::orbit).
  const std::string& orbit_knowledge_id() const { return orbit_knowledge_id_; }
  const OrbitLog& orbit_log() const { return orbit_log_; }  // summary.json "orbit"
  const TelemetryHistory& history() const { return history_; }
  const FrameRecord* latest() const { return history_.empty() ? nullptr : &history_.latest(); }
  const Ekf& ekf() const { return ekf_; }
  const sim::Simulator& truth() const { return sim_; }  // instructor view, tests
  // --- faults (issue 11; control/session_faults.cpp): truth side, instructor only ---
  // Schedules a fault (spec.at_s before now: now). Throws std::invalid_argument. Recorded in
  // the instructor's record (journal, summary "instructor"), never in the operator's log.
  int InjectFault(const sim::FaultSpec& spec, const std::string& origin);
  bool ClearFault(int id);
  const std::vector<sim::FaultStatus>& faults() const { return sim_.faults().statuses(); }
  const std::vector<sim::FaultEvent>& fault_events() const { return sim_.faults().events(); }
  const SpaceLink& link() const { return link_; }
  // summary.json's "instructor" section: the faults and what the link lost.
  nlohmann::ordered_json InstructorSummary() const;
  double half_nutation_s() const { return half_nutation_s_; }
  const TorquerController& torquer_logic() const { return torquer_; }
  const PivotController& pivot_controller() const { return pivot_; }
  int commanded_polarity() const { return commanded_polarity_; }
  double pitch_bias_rad() const { return pitch_bias_; }
  // Pivot angle after everything executing or sent has run (rad).
  double ProjectedPivot() const;

  // --- the one command path ---
  SubmitResult Submit(const CommandRequest& request);
  // Why `request` would be rejected, judged now against the state predicted at its
  // execution time (its limits; the pivot after every pulse and pivot command due before
  // it); empty when it would be accepted. Changes nothing.
  std::string ValidateRequest(const CommandRequest& request) const;
  SubmitResult Cancel(int id, CommandSource source, const std::string& origin, const std::string& why = {});
  void Hold(Axis axis, CommandSource source, const std::string& origin);
  void Release(Axis axis, CommandSource source, const std::string& origin);
  bool held(Axis axis) const { return queue_.held(axis); }
  // Issue 29 (control/axis_claims.cpp): a procedure takes an axis for itself; the automatic
  // commands of everyone else on it (the plan's pairs, the ground loop's) are cancelled when
  // due, with the reason, until it gives the axis back. Returns the refusal, empty when
  // claimed (or already its own): another procedure's claim or an operator hold, named.
  std::string ClaimAxis(Axis axis, const std::string& procedure);
  // Gives the axis back (false when `procedure` did not hold it); `why` for the log.
  bool ReleaseAxisClaim(Axis axis, const std::string& procedure, const std::string& why);
  const std::string& axis_claimant(Axis axis) const { return queue_.claimant(axis); }
  // The ground loop's own rolling schedule of pivot pairs (off when a plan schedules them).
  void SetPivotAutoschedule(bool on, CommandSource source, const std::string& origin);
  bool pivot_autoschedule() const { return pivot_autoschedule_; }
  // Automatic torquer logic (Eq. 32) on/off; off = manual polarity only.
  void SetTorquerAuto(bool on, CommandSource source, const std::string& origin);
  bool torquer_auto() const { return torquer_auto_; }
  const CommandQueue& queue() const { return queue_; }

  // --- the record ---
  const EventLog& events() const { return events_; }
  // `observer` sees every event from now on, as it is logged, after those memory holds now
  // (a test watching a long run for an event that has left memory by its end).
  void ObserveEvents(std::function<void(const Event&)> observer);
  void Log(EventKind kind, const std::string& source, const std::string& text, int command_id = 0);
  // Issue 29: who typed an input (a station's number, its Unix user, its role; all empty at a
  // lone console or headless), recorded beside it while an InputOrigin is alive.
  struct Origin {
    std::string station, user, role;
  };
  class InputOrigin {
   public:
    InputOrigin(Session& s, Origin o) : s_(s), saved_(std::exchange(s.origin_, std::move(o))) {}
    ~InputOrigin() { s_.origin_ = std::move(saved_); }
    InputOrigin(const InputOrigin&) = delete;
    InputOrigin& operator=(const InputOrigin&) = delete;

   private:
    Session& s_;
    Origin saved_;
  };
  // An operator's input line, as typed, at the current time (replayable).
  void RecordOperatorInput(const std::string& line);
  const std::vector<Origin>& operator_input_origins() const { return operator_input_origins_; }
  const std::vector<std::pair<double, std::string>>& operator_inputs() const { return operator_inputs_; }
  // An instructor's line that changed the truth (`fault ...`, `fault clear N`), at the current
  // time and after the operator inputs recorded so far: replayed by a rewind in that order.
  struct InstructorInput {
    double t_s = 0.0;
    std::string line;
    std::size_t after_inputs = 0;  // operator_inputs().size() when it was entered
    Origin origin;
  };
  void RecordInstructorInput(const std::string& line);  // and into the run folder's inputs.txt
  const std::vector<InstructorInput>& instructor_inputs() const { return instructor_inputs_; }
  void RecordCheck(const std::string& procedure, bool passed, const std::string& text, bool fatal);
  const std::vector<CheckRecord>& checks() const { return checks_; }
  int failed_checks() const;
  const std::vector<Alarm>& alarms() const { return alarms_.alarms(); }
  const AlarmBoard& alarm_board() const { return alarms_; }
  int unacknowledged_alarms() const { return alarms_.unacknowledged(); }
  int AcknowledgeAlarms();  // returns how many were acknowledged
  // Acknowledges alarm `id` (Alarm::id): false when no unacknowledged alarm has it.
  bool AcknowledgeAlarm(int id);
  const Limits& limits() const { return limits_; }
  // Changes one level of a limit (deg, N·m·s, s as in control/limits.hpp); throws
  // std::invalid_argument naming what is wrong. Logged; takes effect at the next check.
  void SetLimit(LimitId id, AlarmLevel level, double value, const std::string& origin);

  // --- verification and detection (issue 11; control/session_detection.cpp) ---
  const CommandVerifier& verifier() const { return verifier_; }
  const Detection& detection() const { return detection_; }
  // Frames in [from, to) update the filter with h only; returns a message for the log.
  std::string MaskEarthSensor(double from, double to, const std::string& origin);
  // The telemetered pivot of the next frame becomes the expected one (pivot_anomaly).
  void RealignPivot(const std::string& origin);
  // Commands by verification state: none, pending, verified, failed.
  std::array<int, 4> VerificationCounts() const;

  void SetProcedureHost(ProcedureHost* host) { host_ = host; }
  // Stream the run folder (telemetry.csv, events.csv; the rest at Finish).
  void AttachRecorder(std::unique_ptr<SessionRecorder> recorder);
  SessionRecorder* recorder() { return recorder_.get(); }
  // The session journal (session.db): fed at every frame, flushed at Finish.
  void AttachJournal(std::unique_ptr<SessionJournal> journal);
  SessionJournal* journal() { return journal_.get(); }
  const SessionJournal* journal() const { return journal_.get(); }
  // Write commands.csv, operator.txt and summary.json. Safe to call more than once. Without
  // a verdict the checks decide the result (the console); a headless run passes its own.
  // `extra`: an object whose members are added to the summary (the procedure's, the console's).
  void Finish(double wall_s, const nlohmann::ordered_json& extra = nlohmann::ordered_json::object());
  void Finish(double wall_s, const nlohmann::ordered_json& extra, const RunVerdict& verdict, const RunFacts& facts);
  std::string SummaryJson(double wall_s, const nlohmann::ordered_json& extra = nlohmann::ordered_json::object()) const;
  std::string SummaryJson(double wall_s, const nlohmann::ordered_json& extra, const RunVerdict& verdict,
                          const RunFacts& facts) const;
  // Everything but the verdict, as a JSON value.
  nlohmann::ordered_json SummaryObject(double wall_s,
                                       const nlohmann::ordered_json& extra = nlohmann::ordered_json::object()) const;
  const SessionTiming& timing() const { return timing_; }
  // The wall clock as read at the last phase boundary (within a frame's work of now, and
  // read anyway for the timers): for what checks the wall at frame rate (the journal).
  std::chrono::steady_clock::time_point wall_lap() const { return lap_; }
  // The instant at which the (estimated or true) attitude the controllers use is taken.
  Eigen::Vector3d FeedbackAttitude() const;  // (yaw, roll, pitch) rad

 private:
  void FinishWith(const std::function<std::string()>& summary);  // both Finishes
  void ProcessFrame();
  void OnFrameLost();  // a frame the telemetry gap swallowed (session_faults.cpp)
  void PitchCycle();
  void TorquerCycle();
  void TopUpPivotSchedule();
  double PivotCadence() const;  // interval_s (pairs) or update_s (continuous)
  void ProcessDueCommands();
  bool ArmAndSend(Command& c);
  void Execute(Command& c);
  Command MakeCommand(const CommandRequest& request) const;
  std::string ValidateStatic(const Command& c) const;
  std::string ValidatePredicted(const Command& c) const;
  std::string ValidateAtSend(const Command& c) const;
  void Transition(Command& c, CommandState state, const std::string& reason = {});
  void StartVerification(const Command& c);        // c has just executed
  void RunDetection(const FrameRecord& r);         // every frame: verification, detectors
  void ApplyVerification(const VerificationOutcome& o);
  void EvaluateLimit(LimitId id, double value);
  // Every limit against the frame just recorded (nullptr: only the clock-driven ones,
  // telemetry age and the pivot schedule, between frames).
  void CheckLimits(const FrameRecord* r);
  double ScheduleRemaining() const;  // s until the plan's pivot schedule runs dry; NaN: n/a

  sim::Scenario scenario_;
  sim::Simulator sim_;
  SpaceLink link_{sim_};            // issue 11: the ground's record of its commands; uplink/downlink faults
  ReferenceModel reference_;        // ground knowledge
  // The reference at each frame computed ahead on a second core, from a copy of reference_
  // (util/frame_lookahead.hpp); started at the first frame, stopped when the knowledge
  // changes. Not with a secular orbit (its node cache is not shared between threads).
  // At a pitch or torquer cycle's frame it also carries the other instants that cycle's
  // PaperAndRateAt asks for (their Kepler solves off the session's thread too).
  struct FrameReference {
    Attitude321 paper;
    double t_node_s = 0.0;
    // At most five: the torquer cycle's t ± 5 s and the pitch cycle's three (with the
    // default periods four: the pitch cycle's t + 10 ± 5 s shares t + 5 s).
    int extras = 0;
    std::array<double, 5> extra_t{}, extra_node_s{};
    std::array<Attitude321, 5> extra{};
  };
  std::unique_ptr<util::FrameLookahead<FrameReference>> reference_lookahead_;
  bool reference_lookahead_wanted_ = false;
  Attitude321 ReferenceAtFrame(double* t_node_s);
  ReferenceModel truth_reference_;  // truth orbit (issue 13)
  bool knowledge_is_truth_ = true;
  int orbit_updates_ = 0;
  std::string orbit_knowledge_id_;
  OrbitLog orbit_log_;
  service::ServiceMonitor service_;  // issue 14: beam, EIRP, polarization, stations
  sim::Environment ekf_environment_;  // the filter's model of the environment
  Ekf ekf_;
  double half_nutation_s_;
  PitchController pitch_;
  PivotController pivot_;
  TorquerController torquer_;
  CommandQueue queue_;
  EventLog events_;
  std::vector<std::function<void(const Event&)>> event_observers_;
  TelemetryHistory history_;
  Limits limits_;
  AlarmBoard alarms_;
  InnovationWindow nis_window_{30};
  CommandVerifier verifier_;
  Detection detection_;
  bool pitch_verification_failing_ = false;  // one alarm per run of failed pitch updates
  std::vector<CheckRecord> checks_;
  std::vector<std::pair<double, std::string>> operator_inputs_;
  std::vector<InstructorInput> instructor_inputs_;
  std::vector<Origin> operator_input_origins_;  // one per operator_inputs_
  Origin origin_;
  std::unique_ptr<SessionRecorder> recorder_;
  std::unique_ptr<SessionJournal> journal_;
  ProcedureHost* host_ = nullptr;

  double t_ = 0.0;
  long frame_index_ = 0;
  long pitch_index_ = 0, torquer_index_ = 0;
  double next_pivot_slot_ = 0.0;
  bool pivot_autoschedule_ = true;
  bool torquer_auto_ = true;
  int commanded_polarity_ = 0;
  double pitch_ref_uplinked_ = 0.0, pitch_rate_uplinked_ = 0.0, pitch_bias_ = 0.0;
  bool halt_ = false;
  std::string halt_why_;
  double pivot_tlm_rad_ = 0.0;       // the latest frame's pivot potentiometer
  double last_frame_t_ = sim::kNever;  // when the latest frame arrived
  double last_es_t_ = kNaN, torquer_agreed_t_ = kNaN;  // the latest frame with Earth-sensor data; with the torquer flag as commanded
  double last_pivot_pair_t_ = -sim::kNever;  // the latest pivot pair executed (or schedule taken over)
  SessionTiming timing_;
  // The wall clock's last reading: each phase is charged the time since the previous one
  // ended, so that the phases add up to the loop's time and none is counted twice.
  std::chrono::steady_clock::time_point lap_{};
  std::vector<double> frame_extra_;  // a frame's service columns for the recorder (reused)
  void Charge(double& sink);
  std::function<bool()> stop_check_;
};

}  // namespace tiltops::control
