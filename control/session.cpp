#include "control/session.hpp"

#include "control/orbit_knowledge.hpp"  // issue 13

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "control/journal.hpp"
#include "control/pivot_feed_forward.hpp"
#include "control/frame_record.hpp"
#include "control/recorder.hpp"
#include "control/target_reference.hpp"
#include "sim/units.hpp"
#include "util/cores.hpp"

namespace tiltops::control {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// What the ground filter knows of the environment: the field the torquer works against
// (its f(t, x) of Eq. 33 has the torquer torque only), not the truth's disturbances.
sim::Scenario EstimatorScenario(sim::Scenario s) {
  s.environment.gravity_gradient = false;
  s.environment.solar_pressure = false;
  return s;
}
// Issue 13: the truth simulator flies the truth orbit (orbit + truth_orbit offsets).
sim::Scenario TruthScenario(sim::Scenario s) {
  s.orbit = ApplyTruthOffset(s.orbit, s.truth_orbit);
  return s;
}
constexpr double kPitchBiasLimit_rad = 1.0 * kDegToRad;
constexpr double kPitchReferenceLimit_rad = 2.0 * kDegToRad;

}  // namespace

Session::Session(sim::Scenario scenario)
    : scenario_(std::move(scenario)),
      sim_(TruthScenario(scenario_)),
      reference_(scenario_.orbit, kEarthRate_rad_s),
      truth_reference_(ApplyTruthOffset(scenario_.orbit, scenario_.truth_orbit), kEarthRate_rad_s),
      knowledge_is_truth_(!scenario_.truth_orbit.any()),
      service_(scenario_),
      ekf_environment_(EstimatorScenario(scenario_), sim_.model()),
      ekf_(scenario_, sim_.model(), ekf_environment_),
      half_nutation_s_(kPi / sim::CalcNutationFrequency(sim_.model(), scenario_.spacecraft.h_nominal_Nms)),
      pitch_(scenario_.control.pitch.update_s),
      pivot_(scenario_.control.pivot.tau_s, scenario_.control.pivot.lead_s, half_nutation_s_, kEarthRate_rad_s),
      torquer_(scenario_.control.torquer.threshold_rad,
               scenario_.control.torquer.delay_s > 0.0 ? scenario_.control.torquer.delay_s : half_nutation_s_,
               ReleaseBandOf(scenario_.control.torquer.law)),
      limits_(scenario_),
      verifier_(DefaultVerificationParams(scenario_)),
      detection_(scenario_) {
  next_pivot_slot_ = scenario_.control.pivot.first_s;
  if (const sim::ServiceParams& sv = scenario_.service; sv.target_given) {  // issue 14
    reference_.FollowTarget(std::make_shared<TargetReference>(scenario_.orbit.epoch_unix_s, sv.target_lat_rad, sv.target_lon_rad));
  }
  ApplyOrbitModel(reference_, scenario_.orbit, scenario_.orbit);  // issue 13: orbit.model
  orbit_knowledge_id_ = "K0 scenario " + scenario_.orbit.epoch_utc;
  ApplyOrbitModel(truth_reference_, ApplyTruthOffset(scenario_.orbit, scenario_.truth_orbit), scenario_.orbit);
  if (!scenario_.estimator.enabled) scenario_.control.feedback = sim::FeedbackSource::kTruth;
  // The service's time-only geometry on a second core (control/service_lookahead.hpp), with
  // the two-body truth orbit (a secular one is computed with each frame).
  if (truth_reference_.secular() == nullptr && util::SecondCoreFree()) {
    service_.StartLookahead(scenario_.sensors.telemetry_period_s);
  }
  reference_lookahead_wanted_ = util::SecondCoreFree();
  Log(EventKind::kInfo, "session",
      fmt::format("scenario {}: half nutation period {:.1f} s, torquer delay {:.1f} s, feedback on {}",
             scenario_.name.c_str(), half_nutation_s_, torquer_.delay_s(),
             scenario_.control.feedback == sim::FeedbackSource::kTruth ? "truth" : "estimate"));
}

Session::~Session() = default;

void Session::AttachJournal(std::unique_ptr<Journal> journal) {
  journal_ = std::move(journal);
  journal_->Flush(*this);
}

void Session::UpdateOrbitKnowledge(const sim::OrbitParams& message, const std::string& source) {
  const sim::OrbitParams k = KnowledgeAtScenarioEpoch(message, scenario_.orbit);
  std::shared_ptr<const TargetReference> target = reference_.target();  // issue 14: the target stays
  reference_lookahead_.reset();  // computed from the old knowledge: started again at the next frame
  reference_ = ReferenceModel(k, kEarthRate_rad_s);
  reference_.FollowTarget(std::move(target));
  ApplyOrbitModel(reference_, message, scenario_.orbit);  // from the message's own epoch
  knowledge_is_truth_ = false;
  ++orbit_updates_;
  orbit_knowledge_id_ = fmt::format("K{} {} {}", orbit_updates_, source, message.epoch_utc);
  Log(EventKind::kInfo, source,
      DescribeKnowledge(message, k, ApplyTruthOffset(scenario_.orbit, scenario_.truth_orbit)));
}

void Session::AttachRecorder(std::unique_ptr<Recorder> recorder) {
  recorder_ = std::move(recorder);
  std::vector<std::string> columns = service_.Columns();  // issue 14: per-station columns
  if (reference_.secular() != nullptr) {  // issue 13: the drifting orbit (ground knowledge)
    columns.push_back("i_deg");
    columns.push_back("raan_deg");
  }
  recorder_->SetExtraColumns(std::move(columns));
  // Attached at the start (headless_run.cpp, console_controller.cpp): memory still holds
  // every event so far.
  for (const Event& e : events_.retained()) recorder_->WriteEvent(e);
  for (size_t i = 0; i < history_.size(); ++i) {
    if (history_.retained(i)) recorder_->WriteFrame(history_[i]);
  }
}

void Session::Log(EventKind kind, const std::string& source, const std::string& text, int command_id) {
  const Event& e = events_.Add(t_, kind, source, text, command_id);
  if (recorder_) recorder_->WriteEvent(e);
  for (const auto& observe : event_observers_) observe(e);
  // Memory keeps the newest events; the older ones leave it once the journal has taken them
  // (the console pages back to them there).
  events_.Retire(journal_ ? journal_->events_submitted() : static_cast<long>(events_.size()));
}

void Session::ObserveEvents(std::function<void(const Event&)> observer) {
  for (const Event& e : events_.retained()) observer(e);
  event_observers_.push_back(std::move(observer));
}

void Session::RecordOperatorInput(const std::string& line) {
  operator_inputs_.emplace_back(t_, line);
  Log(EventKind::kOperator, "operator", line);
  if (recorder_) recorder_->WriteOperatorInput(t_, line);
}

void Session::RecordCheck(const std::string& procedure, bool passed, const std::string& text, bool fatal) {
  checks_.push_back({t_, procedure, text, passed, fatal});
  Log(EventKind::kCheck, procedure, std::string(passed ? "PASS " : "FAIL ") + text);
}

int Session::failed_checks() const {
  return static_cast<int>(std::count_if(checks_.begin(), checks_.end(), [](const CheckRecord& c) { return !c.passed; }));
}

int Session::AcknowledgeAlarms() {
  const int n = alarms_.Acknowledge();
  if (n > 0) Log(EventKind::kOperator, "operator", fmt::format("acknowledged {} alarm(s)", n));
  return n;
}

void Session::SetLimit(LimitId id, AlarmLevel level, double value, const std::string& origin) {
  limits_.Set(id, level, value);
  Log(EventKind::kOperator, origin, "limit " + limits_.Describe(id));
}

void Session::RequestHalt(std::string why) {
  halt_ = true;
  halt_why_ = std::move(why);
}

double Session::NextCommandTime() const {
  for (int id : queue_.open_ids()) {
    if (const Command& c = *queue_.Find(id); c.kind != CommandKind::kPitchReference) return c.t_tag;
  }
  return sim::kNever;
}

Eigen::Vector3d Session::FeedbackAttitude() const {
  if (scenario_.control.feedback == sim::FeedbackSource::kTruth) {
    return sim_.state().head<3>();
  }
  return ekf_.x().head<3>();
}

double Session::ProjectedPivot() const {
  // The pivot now, plus what running or scheduled pulses and sent commands still add.
  double pivot = sim_.state()(sim::kPivot) + link_.commanded().RemainingPivotChange(t_);
  for (int id : queue_.open_ids()) {
    if (const Command& c = *queue_.Find(id); c.state == CommandState::kSent) pivot += c.pivot_delta();
  }
  return pivot;
}

// --------------------------------------------------------------------------- clock

AdvanceResult Session::AdvanceTo(double t_end) {
  halt_ = false;
  const double frame_dt = scenario_.sensors.telemetry_period_s;
  const double pitch_dt = scenario_.control.pitch.update_s;
  const double torquer_dt = scenario_.control.torquer.update_s;
  long instants = 0;
  lap_ = Clock::now();
  try {
    while (t_ <= t_end) {
      if (stop_check_ && ++instants % 256 == 0 && stop_check_()) return {AdvanceResult::Status::kHalted, "stopped"};
      const double t_frame = static_cast<double>(frame_index_) * frame_dt;
      const double t_pitch = static_cast<double>(pitch_index_) * pitch_dt;
      const double t_torquer = static_cast<double>(torquer_index_) * torquer_dt;
      double t_next = std::min({t_frame, t_pitch, t_torquer, queue_.NextEventTime(scenario_.control.uplink_delay_s), link_.NextDelivery()});
      if (host_ != nullptr) t_next = std::min(t_next, host_->NextWakeTime());
      t_next = std::max(t_next, t_);
      // Where an input may change without a restart: the solver must not step past it.
      const double t_hold = std::min({t_pitch, queue_.NextEventTime(scenario_.control.uplink_delay_s), link_.NextDelivery()});
      if (t_next > t_end) {
        sim_.AdvanceTo(t_end, t_hold);
        Charge(timing_.sim_s);
        t_ = t_end;
        break;
      }
      sim_.AdvanceTo(t_next, t_hold);
      Charge(timing_.sim_s);
      t_ = t_next;
      link_.DeliverDue();  // issue 11: delayed commands reaching the spacecraft now
      if (t_ == t_frame) {
        ProcessFrame();
        ++frame_index_;
        // A failed write to the run folder ends the run (the recorder names the file).
        if (recorder_ && recorder_->failed()) return {AdvanceResult::Status::kFailed, recorder_->error()};
      }
      {
        if (t_ == t_pitch) {
          PitchCycle();
          ++pitch_index_;
        }
        if (t_ == t_torquer) {
          TorquerCycle();
          ++torquer_index_;
          if (t_ != t_frame) CheckLimits(nullptr);  // telemetry age and schedule between frames
        }
        TopUpPivotSchedule();
        ProcessDueCommands();
        Charge(timing_.control_s);
      }
      if (host_ != nullptr && host_->NextWakeTime() <= t_) {
        host_->Wake(t_);
        Charge(timing_.procedure_s);
        ProcessDueCommands();  // what the procedure commanded for now
        Charge(timing_.control_s);
      }
      if (halt_) return {AdvanceResult::Status::kHalted, halt_why_};
      if (t_ == t_end && t_next == t_end) {
        // Everything due at t_end has been handled; stop unless more is due right now.
        const double t_again = std::min({static_cast<double>(frame_index_) * frame_dt,
                                         static_cast<double>(pitch_index_) * pitch_dt,
                                         static_cast<double>(torquer_index_) * torquer_dt,
                                         queue_.NextEventTime(scenario_.control.uplink_delay_s),
                                         host_ ? host_->NextWakeTime() : sim::kNever});
        if (t_again > t_end) break;
      }
    }
  } catch (const std::exception& e) {
    Log(EventKind::kError, "session", std::string("simulation stopped: ") + e.what());
    return {AdvanceResult::Status::kFailed, e.what()};
  }
  return {};
}

void Session::Charge(double& sink) {
  const Clock::time_point now = Clock::now();
  sink += Seconds(lap_, now);
  lap_ = now;
}

// --------------------------------------------------------------------------- frame

Attitude321 Session::ReferenceAtFrame(double* t_node_s) {
  if (!reference_lookahead_ && reference_lookahead_wanted_ && reference_.secular() == nullptr) {
    reference_lookahead_ = std::make_unique<FrameLookahead<FrameReference>>(
        scenario_.sensors.telemetry_period_s, t_,
        [model = reference_](double t, FrameReference& out) { out.paper = model.PaperAt(t, &out.t_node_s); },
        "tiltops-ref");
  }
  if (reference_lookahead_) {
    if (const FrameReference* r = reference_lookahead_->Get(t_)) {
      reference_.Remember(t_, r->t_node_s, r->paper);
      *t_node_s = r->t_node_s;
      return r->paper;
    }
  }
  return reference_.PaperAt(t_, t_node_s);
}

void Session::ProcessFrame() {
  const sim::TelemetryFrame f = sim_.SampleTelemetry();
  if (!link_.Downlinks()) return OnFrameLost();  // issue 11: a telemetry gap
  if (scenario_.estimator.enabled) {
    ekf_.ProcessFrame(f, link_.commanded());
    Charge(timing_.ekf_s);
  }
  FrameInputs in;
  in.t_s = t_;
  in.ref = ReferenceAtFrame(&in.t_node_s);
  in.pivot_rate_rad_s = link_.commanded().At(t_).pivot_rate;
  FrameRecord r = MakeFrameRecord(in, f, ekf_);
  if (!knowledge_is_truth_) {
    // Pointing errors against the truth orbit's reference (issue 13); the ref channels are
    // what the ground commands from its knowledge.
    const Attitude321 truth_ref = truth_reference_.PaperAt(t_);
    r[kChRollErr] = r[kChRoll] - deg(truth_ref.roll_rad);
    r[kChPitchErr] = r[kChPitch] - deg(truth_ref.pitch_rad);
    r[kChYawErr] = r[kChYaw] - deg(truth_ref.yaw_rad);
  }
  {  // issue 14: the service at the target, for the truth and for the estimate
    const EkfVector& xe = ekf_.x();
    const Attitude321 at{f.truth(sim::kRoll), f.truth(sim::kPitch), f.truth(sim::kYaw)};
    const Attitude321 ae{xe(sim::kRoll), xe(sim::kPitch), xe(sim::kYaw)};
    if (truth_reference_.secular() != nullptr) {
      service_.Update(t_, truth_reference_.StateAt(t_), at, ae);  // issue 13: the truth orbit drifts
    } else {
      service_.Update(t_, at, ae);
    }
    r[kChBeamErr] = service_.truth().beam_error_km;
    r[kChEirpLoss] = service_.truth().eirp_loss_dB;
    r[kChPolErr] = service_.truth().pol_error_deg;
    r[kChBeamErrEst] = service_.estimate().beam_error_km;
    r[kChEirpLossEst] = service_.estimate().eirp_loss_dB;
    r[kChPolErrEst] = service_.estimate().pol_error_deg;
  }
  history_.Append(r);
  if (recorder_ && recorder_->WantsFrame(t_)) {
    std::vector<double> extra = service_.Values();
    if (reference_.secular() != nullptr) {  // issue 13
      const sim::OrbitElements el = reference_.ElementsAt(t_);
      extra.push_back(deg(el.i_rad));
      extra.push_back(deg(el.raan_rad));
    }
    recorder_->WriteFrame(r, extra);
  }
  if (journal_) journal_->OnFrame(*this);
  // Commands closed two days ago leave memory: their rows go to commands.csv and the journal.
  queue_.Retire(t_ - CommandQueue::kRetention_s, [this](const Command& c) {
    if (recorder_) recorder_->WriteCommand(c);
    if (journal_) journal_->OnRetire(c);
  });
  orbit_log_.OnFrame(t_, reference_, f.pivot_rad);  // issue 13
  pivot_tlm_rad_ = f.pivot_rad;
  last_frame_t_ = t_;
  RunDetection(r);
  CheckLimits(&r);
  Charge(timing_.record_s);
  if (host_ != nullptr) {
    host_->OnFrame(r);
    Charge(timing_.procedure_s);
  }
}

void Session::CheckLimits(const FrameRecord* r) {
  auto check = [&](LimitId id, double value) {
    const AlarmChange c = alarms_.Evaluate(t_, id, value, limits_);
    if (c.kind == AlarmChange::Kind::kRaised) Log(EventKind::kAlarm, "session", c.text);
    if (c.kind == AlarmChange::Kind::kCleared) Log(EventKind::kInfo, "session", c.text);
  };
  if (r != nullptr) {
    const bool settled = t_ >= limits_.settle_s();
    check(kLimRollErr, settled ? std::abs((*r)[kChRollEstErr]) : kNaN);
    check(kLimPitchErr, settled ? std::abs((*r)[kChPitchEstErr]) : kNaN);
    check(kLimYawErr, settled ? std::abs((*r)[kChYawEstErr]) : kNaN);
    check(kLimPivot, std::abs((*r)[kChPivot]));
    const auto& sc = scenario_.spacecraft;
    check(kLimWheel, std::min(sc.h_max_Nms - (*r)[kChHMeas], (*r)[kChHMeas] - sc.h_min_Nms));
    check(kLimNis, nis_window_.full() ? nis_window_.mean() : kNaN);
    check(kLimBeamErr, settled ? (*r)[kChBeamErrEst] : kNaN);  // issue 14: the operator's service view
    check(kLimEirpLoss, settled ? (*r)[kChEirpLossEst] : kNaN);
    check(kLimPolErr, settled ? std::abs((*r)[kChPolErrEst]) : kNaN);
  }
  check(kLimTlmAge, std::isfinite(last_frame_t_) ? t_ - last_frame_t_ : kNaN);
  check(kLimSchedule, ScheduleRemaining());
}

double Session::ScheduleRemaining() const {
  if (!scenario_.control.pivot.enabled || pivot_autoschedule_) return kNaN;
  // A pair serves the interval after it: the schedule runs dry one interval after its last pair.
  double last = last_pivot_pair_t_;
  for (int id : queue_.open_ids()) {
    if (const Command& c = *queue_.Find(id); c.kind == CommandKind::kPivotPair) last = std::max(last, c.t_tag);
  }
  return last + scenario_.control.pivot.interval_s - t_;
}

// --------------------------------------------------------------------------- ground loop

void Session::PitchCycle() {
  if (!scenario_.control.pitch.enabled || queue_.held(Axis::kPitch)) return;
  // The operator's bias is added when the update executes (a bias executed in between counts).
  const PitchReferenceCommand p = pitch_.Compute(t_, reference_, 0.0);
  CommandRequest r;
  r.kind = CommandKind::kPitchReference;
  r.source = CommandSource::kGroundLoop;
  r.origin = "ground loop";
  r.value = p.ref_rad;
  r.rate = p.rate_rad_s;
  Submit(r);
}

void Session::TorquerCycle() {
  if (!scenario_.control.torquer.enabled || !torquer_auto_ || queue_.held(Axis::kTorquer)) return;
  const auto [ref, ref_rate] = reference_.PaperAndRateAt(t_);
  const sim::TorquerControlParams& tp = scenario_.control.torquer;
  const TorquerError error = CalcTorquerError(tp.law, scenario_.spacecraft.torquer_skew_rad, kEarthRate_rad_s,
                                              FeedbackAttitude(), pivot_tlm_rad_, ref, ref_rate);
  const int p = torquer_.Update(t_, error.error_rad);
  // One torquer command at a time: with an uplink delay the last one may still be on its way.
  for (const Command* c : queue_.Upcoming()) {
    if (c->kind == CommandKind::kTorquer) return;
  }
  if (p == commanded_polarity_) return;
  CommandRequest r;
  r.kind = CommandKind::kTorquer;
  r.source = CommandSource::kGroundLoop;
  r.origin = "ground loop";
  r.polarity = p;
  r.why = torquer_.DescribeSwitch(p, tp.law, error);
  Submit(r);
}

void Session::SetTorquerAuto(bool on, CommandSource source, const std::string& origin) {
  if (on == torquer_auto_) return;
  torquer_auto_ = on;
  torquer_.Reset(commanded_polarity_);
  Log(source == CommandSource::kOperator ? EventKind::kOperator : EventKind::kProcedure, origin,
      on ? "torquer automatic (Eq. 32 yaw logic)" : "torquer manual");
}

void Session::Hold(Axis axis, CommandSource source, const std::string& origin) {
  if (queue_.held(axis)) return;
  queue_.Hold(axis, true);
  Log(source == CommandSource::kOperator ? EventKind::kOperator : EventKind::kProcedure, origin,
      fmt::format("hold {}: automatic {} commands suspended", ToString(axis),
             ToString(axis)));
  if (axis == Axis::kTorquer && commanded_polarity_ != 0) {
    Log(EventKind::kInfo, "session",
        fmt::format("torquer held at polarity {:+}: the momentum keeps moving (about {:.2f} deg/h); 'torquer 0' switches it off",
               commanded_polarity_,
               deg(scenario_.spacecraft.torquer_dipole_Am2 * scenario_.environment.field_Bz_T /
                   scenario_.spacecraft.h_nominal_Nms) * 3600.0));
  }
}

void Session::Release(Axis axis, CommandSource source, const std::string& origin) {
  if (!queue_.held(axis)) return;
  queue_.Hold(axis, false);
  if (axis == Axis::kTorquer) torquer_.Reset(commanded_polarity_);
  Log(source == CommandSource::kOperator ? EventKind::kOperator : EventKind::kProcedure, origin,
      fmt::format("release {}: automatic commands resume", ToString(axis)));
}

// --------------------------------------------------------------------------- commands

std::string Session::ValidateStatic(const Command& c) const {
  const auto& sc = scenario_.spacecraft;
  if (!std::isfinite(c.t_tag)) return "time tag is not a number";
  if (c.t_tag < t_ - 1e-9) return fmt::format("time tag {:.1f} s is in the past (now {:.1f} s)", c.t_tag, t_);
  switch (c.kind) {
    case CommandKind::kPitchReference:
      if (!std::isfinite(c.value) || std::abs(c.value) > kPitchReferenceLimit_rad)
        return fmt::format("pitch reference {:+.4f} deg beyond ±{:.1f} deg", deg(c.value), deg(kPitchReferenceLimit_rad));
      break;
    case CommandKind::kPitchBias:
      if (!std::isfinite(c.value) || std::abs(c.value) > kPitchBiasLimit_rad)
        return fmt::format("pitch bias {:+.4f} deg beyond ±{:.1f} deg", deg(c.value), deg(kPitchBiasLimit_rad));
      break;
    case CommandKind::kPivotPair:
      if (!(c.tau > 0.0) || c.tau >= c.gap) return fmt::format("pulse duration {:.1f} s must be in (0, {:.1f}) s", c.tau, c.gap);
      if (!c.closed_loop && (!std::isfinite(c.rate) || std::abs(c.rate) > sc.pivot_rate_max_rad_s))
        return fmt::format("pivot rate {:+.4f} deg/s beyond the limit ±{:.4f} deg/s", deg(c.rate), deg(sc.pivot_rate_max_rad_s));
      break;
    case CommandKind::kPivotStep:
      if (!std::isfinite(c.value) || c.value == 0.0 || std::abs(c.value) > 2.0 * sc.pivot_max_rad)
        return fmt::format("pivot step {:+.3f} deg must be non-zero and within ±{:.2f} deg", deg(c.value), deg(2.0 * sc.pivot_max_rad));
      if (c.closed_loop && !(std::abs(c.rate) <= sc.pivot_rate_max_rad_s))  // the continuous feed-forward's own rate
        return fmt::format("pivot rate {:+.4f} deg/s beyond the limit ±{:.4f} deg/s", deg(c.rate), deg(sc.pivot_rate_max_rad_s));
      break;
    case CommandKind::kTorquer:
      if (c.polarity < -1 || c.polarity > 1) return fmt::format("torquer polarity {} must be -1, 0 or +1", c.polarity);
      break;
  }
  return {};
}

std::string Session::ValidateAtSend(const Command& c) const {
  if (std::string e = ValidateStatic(c); !e.empty()) return e;
  if (AxisOf(c.kind) == Axis::kPivot) {
    const auto& sc = scenario_.spacecraft;
    // Closed-loop rates are known only now: the rate limit applies to every pair.
    if (c.kind == CommandKind::kPivotPair && !(std::abs(c.rate) <= sc.pivot_rate_max_rad_s)) {
      return fmt::format("pivot rate {:+.4f} deg/s beyond the limit ±{:.4f} deg/s", deg(c.rate), deg(sc.pivot_rate_max_rad_s));
    }
    const double busy = link_.commanded().PivotBusyUntil();
    // (a feed-forward pulse ends at the next update up to rounding: 1 ns is not "busy")
    if (busy > t_ + 1e-9) return fmt::format("pivot busy until t={:.1f} s (a pulse is still running)", busy);
    for (const Command* other : queue_.Upcoming()) {
      if (other->id != c.id && other->state == CommandState::kSent && AxisOf(other->kind) == Axis::kPivot) {
        return fmt::format("pivot busy: #{} is on its way (executes at t={:.1f} s)", other->id,
                      other->t_sent + scenario_.control.uplink_delay_s);
      }
    }
    const double end = ProjectedPivot() + c.pivot_delta();
    if (std::abs(end) > sc.pivot_max_rad + 1e-12)
      return fmt::format("pivot would reach {:+.3f} deg, beyond its limit ±{:.2f} deg", deg(end), deg(sc.pivot_max_rad));
  }
  return {};
}

std::string Session::ValidatePredicted(const Command& c) const {
  if (AxisOf(c.kind) != Axis::kPivot) return {};
  // The pivot when c runs: where it is going now, plus every open pivot command due before
  // c that will run (automatic ones on a held axis are cancelled when due).
  double pivot = ProjectedPivot();
  for (const Command* o : queue_.Upcoming()) {
    if (AxisOf(o->kind) != Axis::kPivot || o->state == CommandState::kSent || o->t_tag > c.t_tag) continue;
    if (queue_.held(Axis::kPivot) && o->source != CommandSource::kOperator) continue;
    pivot += o->pivot_delta();
  }
  const double end = pivot + c.pivot_delta();
  const double limit = scenario_.spacecraft.pivot_max_rad;
  if (std::abs(end) > limit + 1e-12)
    return fmt::format("pivot would reach {:+.3f} deg at t={:.1f} s, beyond its limit ±{:.2f} deg", deg(end), c.t_tag, deg(limit));
  return {};
}

std::string Session::ValidateRequest(const CommandRequest& request) const {
  const Command c = MakeCommand(request);
  if (std::string e = ValidateStatic(c); !e.empty()) return e;
  return ValidatePredicted(c);
}

Command Session::MakeCommand(const CommandRequest& r) const {
  Command c;
  c.kind = r.kind;
  c.source = r.source;
  c.origin = r.origin;
  c.t_tag = std::isnan(r.t_tag) ? t_ : r.t_tag;
  c.t_created = t_;
  c.value = r.value;
  c.polarity = r.polarity;
  c.closed_loop = r.closed_loop;
  c.why = r.why;
  c.orbit_knowledge = orbit_updates_;  // issue 13: K<n> of orbit_knowledge_id()
  if (c.kind == CommandKind::kPivotPair) {
    c.tau = std::isnan(r.tau) ? scenario_.control.pivot.tau_s : r.tau;
    c.gap = half_nutation_s_;
    if (c.closed_loop) {
      // What the plan expects (a plan may pass its own prediction as the rate).
      const double predicted = std::isfinite(r.rate)
                                   ? r.rate
                                   : pivot_.Predict(c.t_tag, scenario_.control.pivot.interval_s, reference_, c.tau).rate_rad_s;
      c.planned = predicted;
      c.rate = predicted;
    } else {
      c.rate = r.rate;
      c.planned = r.rate;
    }
  } else if (c.kind == CommandKind::kPivotStep && c.closed_loop) {
    // The continuous feed-forward: planned on the ideal profile, recomputed when sent.
    const PivotFeedForwardStep s = PredictPivotFeedForward(c.t_tag, scenario_.control.pivot.update_s,
                                                           scenario_.control.uplink_delay_s, pivot_, reference_);
    c.value = s.delta_rad;
    c.rate = s.rate_rad_s;
    c.tau = s.duration_s;
    c.planned = c.value;
  } else if (c.kind == CommandKind::kTorquer) {
    c.planned = c.polarity;
  } else {
    c.rate = std::isnan(r.rate) ? 0.0 : r.rate;
    c.planned = c.value;
  }
  return c;
}

SubmitResult Session::Submit(const CommandRequest& r) {
  Command c = MakeCommand(r);
  std::string error = ValidateStatic(c);
  if (error.empty() && r.check_predicted) error = ValidatePredicted(c);
  if (!error.empty()) c.state = CommandState::kRejected;
  const int id = queue_.Add(c);
  Command& stored = *queue_.Find(id);
  if (!error.empty()) {
    stored.reason = error;
    stored.t_closed = t_;
    Log(EventKind::kCommand, stored.origin,
        fmt::format("#{} {} rejected: {}", id, ToString(stored.kind), error.c_str()), id);
    return {false, id, error};
  }
  if (stored.kind != CommandKind::kPitchReference) {
    Log(EventKind::kCommand, stored.origin,
        fmt::format("#{} {} planned for t={:.1f} s ({}) by {}", id, ToString(stored.kind), stored.t_tag,
               DescribeArgs(stored).c_str(), ToString(stored.source)),
        id);
  }
  return {true, id, fmt::format("#{} {} planned for t={:.1f} s", id, ToString(stored.kind), stored.t_tag)};
}

SubmitResult Session::Cancel(int id, CommandSource source, const std::string& origin, const std::string& why) {
  Command* c = queue_.Find(id);
  if (c == nullptr) return {false, id, fmt::format("no command #{}", id)};
  if (!c->is_open()) return {false, id, fmt::format("command #{} is already {}", id, ToString(c->state))};
  if (c->state == CommandState::kSent) return {false, id, fmt::format("command #{} has been sent; it cannot be recalled", id)};
  Transition(*c, CommandState::kCancelled,
             "cancelled by " + origin + " (" + std::string(ToString(source)) + ")" + (why.empty() ? "" : ": " + why));
  return {true, id, fmt::format("#{} cancelled", id)};
}

void Session::Transition(Command& c, CommandState state, const std::string& reason) {
  queue_.Transition(c.id, state, t_, reason);
  // Routine pitch-reference updates are logged only when something goes wrong.
  if (c.kind == CommandKind::kPitchReference && (state == CommandState::kArmed || state == CommandState::kSent ||
                                                 state == CommandState::kExecuted)) {
    return;
  }
  std::string text = fmt::format("#{} {} {}", c.id, ToString(c.kind), ToString(state));
  if (state == CommandState::kArmed || state == CommandState::kExecuted) text += " " + DescribeArgs(c);
  if (!reason.empty()) text += ": " + reason;
  if (state == CommandState::kArmed && !c.why.empty()) text += " — " + c.why;
  Log(EventKind::kCommand, c.origin, text, c.id);
}

bool Session::ArmAndSend(Command& c) {
  if (c.closed_loop && c.kind == CommandKind::kPivotPair) {
    // Eq. 37 (with the optional lead): the rate from the attitude at arming time.
    const Eigen::Vector3d att = FeedbackAttitude();
    const PivotPairCommand p = pivot_.Compute(t_, att(1), att(0), ProjectedPivot(), reference_, c.tau);
    c.rate = p.rate_rad_s;
    c.why = fmt::format("roll {} {:+.3f} deg, predicted {:+.3f} deg at +{:.0f} min, ref {:+.3f} deg",
                   scenario_.control.feedback == sim::FeedbackSource::kTruth ? "true" : "est", deg(p.roll_now_rad),
                   deg(p.roll_predicted_rad), pivot_.lead_s() / 60.0, deg(p.roll_target_rad));
  } else if (c.closed_loop && c.kind == CommandKind::kPivotStep) {
    // From the pivot where it will be when the pulse arrives onto γ* at the next update.
    const PivotFeedForwardStep s = CalcPivotFeedForward(t_, scenario_.control.pivot.update_s,
                                                        scenario_.control.uplink_delay_s, ProjectedPivot(), pivot_, reference_);
    c.value = s.delta_rad;
    c.rate = s.rate_rad_s;
    c.tau = s.duration_s;
    c.why = fmt::format("feed-forward to the ideal pivot {:+.4f} deg at +{:.0f} s", deg(s.target_rad),
                        scenario_.control.pivot.update_s);
  }
  switch (c.kind) {
    case CommandKind::kPivotPair: c.final_value = c.rate; break;
    case CommandKind::kTorquer: c.final_value = c.polarity; break;
    default: c.final_value = c.value; break;
  }
  Transition(c, CommandState::kArmed);
  if (const std::string e = ValidateAtSend(c); !e.empty()) {
    Transition(c, CommandState::kRejected, e);
    if (c.source == CommandSource::kOperator) {
      // Accepted when the operator typed it, refused now: an alarm, not just a log line.
      const Alarm& a = alarms_.RaiseEvent(
          t_, fmt::format("command_rejected#{}", c.id),
          fmt::format("#{} {} rejected when sent: {}", c.id, ToString(c.kind), e.c_str()));
      Log(EventKind::kAlarm, "session", a.text, c.id);
    }
    return false;
  }
  Transition(c, CommandState::kSent);
  return true;
}

void Session::Execute(Command& c) {
  switch (c.kind) {
    case CommandKind::kPitchReference:
      pitch_ref_uplinked_ = c.value + pitch_bias_;
      pitch_rate_uplinked_ = c.rate;
      c.final_value = pitch_ref_uplinked_;
      link_.SetPitchReference(pitch_ref_uplinked_, c.rate);
      break;
    case CommandKind::kPitchBias: {
      const double delta = c.value - pitch_bias_;
      pitch_bias_ = c.value;
      pitch_ref_uplinked_ += delta;
      link_.SetPitchReference(pitch_ref_uplinked_, pitch_rate_uplinked_);
      break;
    }
    case CommandKind::kPivotPair:
      last_pivot_pair_t_ = t_;
      link_.AddPivotPulse({t_, t_ + c.tau, c.rate});
      link_.AddPivotPulse({t_ + c.gap, t_ + c.gap + c.tau, c.rate});
      break;
    case CommandKind::kPivotStep: {
      if (c.closed_loop) {  // the continuous feed-forward: its own rate, until the next update
        link_.AddPivotPulse({t_, t_ + c.tau, c.rate});
        break;
      }
      const double rate_max = scenario_.spacecraft.pivot_rate_max_rad_s;
      link_.AddPivotPulse({t_, t_ + std::abs(c.value) / rate_max, std::copysign(rate_max, c.value)});
      break;
    }
    case CommandKind::kTorquer:
      commanded_polarity_ = c.polarity;
      link_.SetTorquerPolarity(c.polarity);
      if (c.source != CommandSource::kGroundLoop) torquer_.Reset(c.polarity);
      break;
  }
  Transition(c, CommandState::kExecuted);
  StartVerification(c);
}

void Session::ProcessDueCommands() {
  const double delay = scenario_.control.uplink_delay_s;
  if (queue_.NextEventTime(delay) > t_) return;
  // Commands may be added while we work (none are removed): loop until nothing is due.
  for (bool again = true; again;) {
    again = false;
    for (const Command* view : queue_.Upcoming()) {
      Command& c = *queue_.Find(view->id);
      if ((c.state == CommandState::kPlanned || c.state == CommandState::kArmed) && c.t_tag <= t_) {
        const Axis axis = AxisOf(c.kind);
        if (queue_.held(axis) && c.source != CommandSource::kOperator) {
          Transition(c, CommandState::kCancelled,
                     fmt::format("suspended: {} held by the operator", ToString(axis)));
          again = true;
          continue;
        }
        if (ArmAndSend(c)) {
          if (delay <= 0.0) Execute(c);
        }
        again = true;
      } else if (c.state == CommandState::kSent && c.t_sent + delay <= t_) {
        Execute(c);
        again = true;
      }
    }
  }
}

}  // namespace tiltops::control
