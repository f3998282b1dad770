#include "control/session.hpp"

#include "control/orbit_knowledge.hpp"  // issue 13

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "control/frame_record.hpp"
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
    reference_.FollowTarget(std::make_shared<TargetReference>(scenario_.orbit, sv.target_lat_rad, sv.target_lon_rad));
  }
  ApplyOrbitModel(reference_, scenario_.orbit, scenario_.orbit);  // issue 13: orbit.model
  orbit_knowledge_id_ = "K0 scenario " + scenario_.orbit.epoch_utc;
  ApplyOrbitModel(truth_reference_, ApplyTruthOffset(scenario_.orbit, scenario_.truth_orbit), scenario_.orbit);
  if (!scenario_.estimator.enabled) scenario_.control.feedback = sim::FeedbackSource::kTruth;
  // The service's time-only geometry on a second core (service/service_lookahead.hpp), with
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

void Session::AttachJournal(std::unique_ptr<SessionJournal> journal) {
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

void Session::AttachRecorder(std::unique_ptr<SessionRecorder> recorder) {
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
    if (history_.retained(i)) recorder_->WriteFrame(history_[i], {});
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

bool Session::AcknowledgeAlarm(int id) {
  std::string text;
  for (const Alarm& a : alarms_.alarms()) {
    if (a.id == id) text = a.text;
  }
  if (!alarms_.Acknowledge(id)) return false;
  Log(EventKind::kOperator, "operator", fmt::format("acknowledged alarm {}: {}", id, text));
  return true;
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
    // The cycles due at a frame are those whose grid it is on (the clock's own test: the
    // cycle's time is its index times its period).
    auto on_grid = [](double t, double period) {
      return period > 0.0 && std::nearbyint(t / period) * period == t;
    };
    // (A target's reference is not cached: nothing to solve ahead for the cycles.)
    const sim::ControlParams& cp = scenario_.control;
    const bool cached = !reference_.follows_target();
    reference_lookahead_ = std::make_unique<util::FrameLookahead<FrameReference>>(
        scenario_.sensors.telemetry_period_s, t_,
        [model = reference_, pitch_law = pitch_, pitch = cp.pitch.enabled && cached,
         torquer = cp.torquer.enabled && cached, pitch_dt = cp.pitch.update_s, torquer_dt = cp.torquer.update_s,
         on_grid](double t, FrameReference& out) {
          out.paper = model.PaperAt(t, &out.t_node_s);
          out.extras = 0;
          auto add = [&](double t_rate) {
            for (double ti : ReferenceModel::RateInstants(t_rate)) {
              bool known = ti == t;
              for (int i = 0; i < out.extras; ++i) known = known || out.extra_t[static_cast<size_t>(i)] == ti;
              if (known || out.extras == static_cast<int>(out.extra_t.size())) continue;
              const size_t i = static_cast<size_t>(out.extras++);
              out.extra_t[i] = ti;
              out.extra[i] = model.PaperAt(ti, &out.extra_node_s[i]);
            }
          };
          if (torquer && on_grid(t, torquer_dt)) add(t);                        // TorquerCycle
          if (pitch && on_grid(t, pitch_dt)) add(pitch_law.ReferenceTime(t));  // PitchCycle
        },
        "tiltops-ref");
  }
  if (reference_lookahead_) {
    if (const FrameReference* r = reference_lookahead_->Get(t_)) {
      for (int i = 0; i < r->extras; ++i) {
        const size_t k = static_cast<size_t>(i);
        reference_.Remember(r->extra_t[k], r->extra_node_s[k], r->extra[k]);
      }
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
    std::vector<double>& extra = frame_extra_;
    service_.ValuesInto(extra);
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
  auto check = [&](LimitId id, double value, bool watched = true) {
    const AlarmChange c = alarms_.Evaluate(t_, id, value, limits_, watched);
    if (c.kind == AlarmChange::Kind::kRaised) Log(EventKind::kAlarm, "session", c.text);
    if (c.kind == AlarmChange::Kind::kCleared) Log(EventKind::kInfo, "session", c.text);
  };
  if (r != nullptr) {
    const bool settled = t_ >= limits_.settle_s();
    check(kLimRollErr, std::abs((*r)[kChRollEstErr]), settled);
    check(kLimPitchErr, std::abs((*r)[kChPitchEstErr]), settled);
    check(kLimYawErr, std::abs((*r)[kChYawEstErr]), settled);
    check(kLimPivot, std::abs((*r)[kChPivot]));
    const auto& sc = scenario_.spacecraft;
    check(kLimWheel, std::min(sc.h_max_Nms - (*r)[kChHMeas], (*r)[kChHMeas] - sc.h_min_Nms));
    check(kLimNis, nis_window_.full() ? nis_window_.mean() : kNaN);
    check(kLimBeamErr, (*r)[kChBeamErrEst], settled);  // issue 14: the operator's service view
    check(kLimEirpLoss, (*r)[kChEirpLossEst], settled);
    check(kLimPolErr, std::abs((*r)[kChPolErrEst]), settled);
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

}  // namespace tiltops::control
