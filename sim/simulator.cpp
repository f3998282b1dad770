#include "sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/units.hpp"

namespace tiltops::sim {
namespace {
constexpr double kSmallWheelTorqueStep_Nm = 1e-6;
}  // namespace

RigidBodyModel MakeRigidBodyModel(const Scenario& s) {
  RigidBodyModel m;
  m.Ix = s.spacecraft.Ix;
  m.Iy = s.spacecraft.Iy;
  m.Iz = s.spacecraft.Iz;
  m.omega0 = kEarthRate_rad_s;
  m.Kp = s.control.pitch.Kp_Nm_rad;
  m.Kd = s.control.pitch.Kd_s;
  m.wheel_torque_max = s.spacecraft.wheel_torque_max_Nm;
  m.h_min = s.spacecraft.h_min_Nms;
  m.h_max = s.spacecraft.h_max_Nms;
  m.pivot_max = s.spacecraft.pivot_max_rad;
  m.pitch_ramp = s.control.pitch.profile == PitchProfile::kRamp;
  const double M = s.spacecraft.torquer_dipole_Am2, beta = s.spacecraft.torquer_skew_rad;
  m.dipole_Am2 = Eigen::Vector3d(-M * std::sin(beta), M * std::cos(beta), 0.0);  // Eq. 17
  return m;
}

Vector8<double> MakeInitialState(const Scenario& s, const RigidBodyModel& m) {
  const InitialState& i = s.initial;
  Vector8<double> x;
  x(kYaw) = i.yaw_rad;
  x(kRoll) = i.roll_rad;
  x(kPitch) = i.pitch_rad;
  const Vector3<double> w = CalcBodyRates<double>(i.yaw_rad, i.roll_rad, 0.0, 0.0, 0.0, m.omega0);
  x(kWx) = w(0) + i.wx_rad_s;
  x(kWy) = w(1) + i.wy_rad_s;
  x(kWz) = w(2) + i.wz_rad_s;
  x(kH) = i.h_Nms;
  x(kPivot) = i.pivot_rad;
  return x;
}

Simulator::Simulator(const Scenario& scenario)
    : scenario_(scenario),
      model_(MakeRigidBodyModel(scenario)),
      environment_(scenario, model_),
      faults_(scenario),
      x_(MakeInitialState(scenario, model_)),
      rng_(scenario.seed),
      sigma_es_(std::sqrt(scenario.sensors.earth_sensor_noise_var_rad2)),
      sigma_h_(std::sqrt(scenario.sensors.wheel_noise_var_Nms2)) {
  const IntegratorParams& ip = scenario.integrator;
  const std::vector<double> atol = {ip.atol_angle_rad, ip.atol_angle_rad, ip.atol_angle_rad,
                                    ip.atol_rate_rad_s, ip.atol_rate_rad_s, ip.atol_rate_rad_s,
                                    ip.atol_h_Nms,      ip.atol_angle_rad};
  integrator_ = std::make_unique<CvodeIntegrator>(kTruthStateSize, &Simulator::Rhs, this, ip.rtol, atol);
}

void Simulator::Rhs(double t, const double* y, double* ydot, void* self) {
  const auto* me = static_cast<const Simulator*>(self);
  const Eigen::Map<const Vector8<double>> x(y);
  // The ramp profile's reference moves with t inside a segment; the step profile's is the
  // segment's own (no copy on the hot path).
  const PiecewiseInputs ramped = me->model_.pitch_ramp ? OnboardInputs(me->model_, me->segment_inputs_, t)
                                                       : PiecewiseInputs{};
  const PiecewiseInputs& u = me->model_.pitch_ramp ? ramped : me->segment_inputs_;
  const double pivot_rate = CalcPivotRate(me->model_, x(kPivot), u.pivot_rate);
  const Vector3<double> torque = me->environment_.Torque(t, x, u.torquer_polarity, u.field_factor);
  Eigen::Map<Vector8<double>> xdot(ydot);
  double sin_pivot = 0.0, cos_pivot = 1.0;
  me->pivot_trig_.Of(x(kPivot), sin_pivot, cos_pivot);
  xdot = CalcStateDerivative<double>(me->model_, x, u, torque,
                                     MakeAttitudeTrig<double>(x(kYaw), x(kRoll), sin_pivot, cos_pivot), pivot_rate);
}

void Simulator::AdvanceTo(double t_end, double t_hold) {
  if (t_end < t_) throw std::logic_error("Simulator::AdvanceTo backwards in time");
  while (t_ < t_end) {
    if (needs_reinit_) {
      segment_inputs_ = faults_.ApplyToInputs(timeline_.At(t_), t_);
      integrator_->Reinitialize(t_, x_.data());
      needs_reinit_ = false;
    }
    const double edge = std::min(timeline_.NextEdgeAfter(t_), faults_.NextDynamicsEdgeAfter(t_));
    const double t_out = std::min(t_end, edge);
    // With no edge ahead, a stop time far beyond the output keeps CVODE from stopping.
    double t_stop = edge == kNever ? t_out + 1e9 : edge;
    // Hold only where the solver has not already been (an event added after it stepped on).
    if (t_hold >= t_out && t_hold >= integrator_->internal_time()) t_stop = std::min(t_stop, t_hold);
    integrator_->IntegrateTo(t_out, t_stop, x_.data());
    t_ = t_out;
    landed_exactly_ = t_out == t_stop;
    if (t_ >= edge) needs_reinit_ = true;
  }
  // Keep the pivot inside its stops exactly (the integrator may overshoot by its tolerance).
  x_(kPivot) = std::clamp(x_(kPivot), -model_.pivot_max, model_.pivot_max);
  if (faults_.any()) faults_.Update(t_);
}

int Simulator::InjectFault(const FaultSpec& spec, const std::string& origin) {
  const int id = faults_.Add(spec, origin, t_);
  needs_reinit_ = true;  // the inputs in force may change now
  return id;
}

bool Simulator::ClearFault(int id) {
  const bool cleared = faults_.Clear(id, t_);
  if (cleared) needs_reinit_ = true;
  return cleared;
}

void Simulator::SetTorquerPolarity(int polarity) {
  if (polarity < -1 || polarity > 1) throw std::invalid_argument("torquer polarity must be -1, 0 or +1");
  timeline_.SetTorquer(t_, polarity);
  timeline_.Prune(t_ - 3600.0);
  needs_reinit_ = true;
}

void Simulator::SetPitchReference(double ref_rad, double rate_rad_s) {
  const PiecewiseInputs before = OnboardInputs(model_, timeline_.At(t_), t_);  // what is applied now
  timeline_.SetPitchReference(t_, ref_rad, rate_rad_s);
  timeline_.Prune(t_ - 3600.0);
  // A routine 20-s update steps the reference by ~1e-7 rad, ḣ by ~1e-8 N·m: when the solver
  // stands exactly at this instant it continues with the new input under its own error
  // control (the DESIGN's "stop exactly there"). A larger step (an operator's bias)
  // restarts the integration here.
  const double hdot_step = std::abs(model_.Kp * ((ref_rad - before.pitch_ref) +
                                                 model_.Kd * (rate_rad_s - before.pitch_ref_rate)));
  if (landed_exactly_ && !needs_reinit_ && hdot_step < kSmallWheelTorqueStep_Nm) {
    segment_inputs_ = faults_.ApplyToInputs(timeline_.At(t_), t_);
  } else {
    needs_reinit_ = true;
  }
}

void Simulator::AddPivotPulse(const PivotPulse& pulse) {
  if (pulse.t_start < t_) throw std::logic_error("pivot pulse in the past");
  timeline_.AddPivotPulse(pulse);
  // Restart here: the solver may already stand past a future edge it did not know of.
  needs_reinit_ = true;
}

double Simulator::wheel_torque() const {
  const PiecewiseInputs u = OnboardInputs(model_, faults_.ApplyToInputs(timeline_.At(t_), t_), t_);
  const Vector3<double> w = x_.segment<3>(kWx);
  const Vector3<double> rates = CalcEulerRates<double>(x_(kYaw), x_(kRoll), w, model_.omega0);
  return CalcWheelTorque<double>(model_, x_(kPitch), rates(2), x_(kH), u);
}

TelemetryFrame Simulator::SampleTelemetry() {
  TelemetryFrame f;
  f.t_s = t_;
  f.seq = seq_++;
  f.truth = x_;
  // The same draws with or without faults: a fault changes only what it acts on.
  const double n_roll = normal_(rng_), n_pitch = normal_(rng_);
  f.roll_meas_rad = x_(kRoll) + sigma_es_ * n_roll;
  f.pitch_meas_rad = x_(kPitch) + sigma_es_ * n_pitch;
  f.h_meas_Nms = x_(kH) + sigma_h_ * normal_(rng_);
  if (faults_.any()) {
    const double extra = sigma_es_ * (faults_.EarthSensorNoiseFactor(t_) - 1.0);
    const Eigen::Vector2d offset = faults_.EarthSensorOffset(t_);
    f.roll_meas_rad += extra * n_roll + offset(0);
    f.pitch_meas_rad += extra * n_pitch + offset(1);
    if (faults_.EarthSensorDropped(t_)) f.roll_meas_rad = f.pitch_meas_rad = std::numeric_limits<double>::quiet_NaN();
  }
  f.pivot_rad = x_(kPivot);
  // The torquer flag is the coil-current sense: it shows a failed or stuck driver, but not
  // a harness reversed after the sensor (that shows only in the attitude).
  f.torquer = timeline_.At(t_).torquer_polarity;
  if (faults_.any()) {
    const int applied = applied_inputs().torquer_polarity;
    f.torquer = faults_.Active(FaultKind::kTorquerReversed, t_) ? -applied : applied;
  }
  f.wheel_torque_Nm = wheel_torque();
  return f;
}

IntegratorStats Simulator::stats() const {
  return {integrator_->num_steps(), integrator_->num_rhs_evals(), integrator_->num_reinits(),
          integrator_->num_error_test_failures(), integrator_->num_nonlinear_failures()};
}

}  // namespace tiltops::sim
