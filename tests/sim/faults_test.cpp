// The fault model (sim/faults.hpp): each kind changes the truth as specified, against a
// twin simulator without the fault or an independent computation.
#include "sim/faults.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sim/koreasat_model.hpp"
#include "sim/orbit.hpp"
#include "sim/simulator.hpp"
#include "sim/sun_moon.hpp"

namespace tiltops::sim {
namespace {

Scenario Quiet() {
  Scenario s = testing::KoreasatScenario();
  s.initial = {};
  s.initial.h_Nms = s.spacecraft.h_nominal_Nms;
  return s;
}

FaultSpec Spec(FaultKind kind, double at_s = 0.0, double duration_s = 0.0, double value = 0.0) {
  FaultSpec f;
  f.kind = kind;
  f.at_s = at_s;
  f.duration_s = duration_s;
  f.value = value;
  return f;
}

TEST(FaultKinds, OneRowPerKindWithUniqueNames) {
  std::set<std::string_view> names;
  std::set<int> kinds;
  for (const FaultKindInfo& k : FaultKinds()) {
    EXPECT_TRUE(names.insert(k.name).second) << k.name;
    EXPECT_TRUE(kinds.insert(static_cast<int>(k.kind)).second) << k.name;
    EXPECT_EQ(FaultKindFromName(k.name), k.kind);
    EXPECT_EQ(ToString(k.kind), k.name);
    EXPECT_FALSE(k.help.empty());
  }
  EXPECT_EQ(kinds.size(), static_cast<size_t>(FaultKind::kGeomagneticDisturbance) + 1);
  EXPECT_FALSE(FaultKindFromName("pivot_stuk").has_value());
}

TEST(FaultSpec, ValidationNamesTheField) {
  EXPECT_EQ(ValidateFault(Spec(FaultKind::kPivotStuck, 10.0, 60.0)), "");
  EXPECT_NE(ValidateFault(Spec(FaultKind::kPivotStuck, -1.0), "faults[2]").find("faults[2].at must be"), std::string::npos);
  EXPECT_NE(ValidateFault(Spec(FaultKind::kPivotStuck, 0.0, -5.0)).find("duration must be in [0, 3650 d]"), std::string::npos);
  EXPECT_NE(ValidateFault(Spec(FaultKind::kWheelTorqueDegradation, 0, 0, 1.5)).find("factor must be in [0, 1]"), std::string::npos);
  EXPECT_NE(ValidateFault(Spec(FaultKind::kEarthSensorNoise, 0, 0, 0.0)).find("factor"), std::string::npos);
  EXPECT_NE(ValidateFault(Spec(FaultKind::kUplinkDelay, 0, 0, 0.0)).find("delay_s"), std::string::npos);
  EXPECT_NE(ValidateFault(Spec(FaultKind::kPivotDrift, 0, 0, 0.0)).find("rate_deg_s"), std::string::npos);
  EXPECT_NE(ValidateFault(Spec(FaultKind::kEarthSensorBias, 0, 0, rad(11.0))).find("value_deg"), std::string::npos);
  Scenario s = Quiet();
  Simulator sim(s);
  EXPECT_THROW(sim.InjectFault(Spec(FaultKind::kUplinkDelay, 0, 0, -3.0), "test"), std::invalid_argument);
}

TEST(FaultModel, ScheduledWindowsClearAndRecord) {
  Scenario s = Quiet();
  s.faults = {Spec(FaultKind::kPivotStuck, 100.0, 50.0), Spec(FaultKind::kTelemetryGap, 200.0)};
  FaultModel m(s);
  ASSERT_EQ(m.statuses().size(), 2u);
  EXPECT_FALSE(m.Active(FaultKind::kPivotStuck, 99.0));
  EXPECT_TRUE(m.Active(FaultKind::kPivotStuck, 100.0));
  EXPECT_FALSE(m.Active(FaultKind::kPivotStuck, 150.0));  // [start, end)
  EXPECT_TRUE(m.Active(FaultKind::kTelemetryGap, 1e7));   // open-ended
  EXPECT_EQ(m.NextDynamicsEdgeAfter(0.0), 100.0);
  EXPECT_EQ(m.NextDynamicsEdgeAfter(100.0), 150.0);
  EXPECT_EQ(m.NextDynamicsEdgeAfter(150.0), std::numeric_limits<double>::infinity());  // the gap is not dynamics
  m.Update(120.0);
  EXPECT_TRUE(m.statuses()[0].active);
  EXPECT_TRUE(m.Clear(1, 130.0));
  EXPECT_FALSE(m.Active(FaultKind::kPivotStuck, 135.0));
  EXPECT_FALSE(m.Clear(1, 140.0));  // already over
  EXPECT_TRUE(m.Clear(2, 140.0));   // scheduled, never begins
  m.Update(300.0);
  EXPECT_FALSE(m.Active(FaultKind::kTelemetryGap, 300.0));
  EXPECT_FALSE(m.Clear(9, 300.0));
  std::string record;
  for (const FaultEvent& e : m.events()) record += e.text + "\n";
  EXPECT_NE(record.find("fault #1 pivot_stuck begins"), std::string::npos) << record;
  EXPECT_NE(record.find("fault #1 pivot_stuck cleared"), std::string::npos) << record;
  EXPECT_EQ(record.find("fault #2 telemetry_gap begins"), std::string::npos) << record;
}

TEST(Faults, EarthSensorBiasShiftsTheMeasuredAngleByItsValue) {
  const Scenario s = Quiet();
  Simulator plain(s), faulty(s);
  FaultSpec bias = Spec(FaultKind::kEarthSensorBias, 0.0, 0.0, rad(0.1));
  bias.axis = FaultAxis::kRoll;
  faulty.InjectFault(bias, "test");
  for (double t : {10.0, 500.0}) {
    plain.AdvanceTo(t);
    faulty.AdvanceTo(t);
    const TelemetryFrame a = plain.SampleTelemetry(), b = faulty.SampleTelemetry();
    EXPECT_NEAR(b.roll_meas_rad - a.roll_meas_rad, rad(0.1), 1e-15);
    EXPECT_EQ(b.pitch_meas_rad, a.pitch_meas_rad);  // the same noise draws: only roll moves
    EXPECT_EQ(b.h_meas_Nms, a.h_meas_Nms);
  }
}

TEST(Faults, EarthSensorNoiseFactorScalesTheNoise) {
  const Scenario s = Quiet();
  Simulator plain(s), faulty(s);
  faulty.InjectFault(Spec(FaultKind::kEarthSensorNoise, 0.0, 0.0, 5.0), "test");
  plain.AdvanceTo(20.0);
  faulty.AdvanceTo(20.0);
  const TelemetryFrame a = plain.SampleTelemetry(), b = faulty.SampleTelemetry();
  EXPECT_NEAR(b.roll_meas_rad - b.truth(kRoll), 5.0 * (a.roll_meas_rad - a.truth(kRoll)), 1e-15);
  EXPECT_NEAR(b.pitch_meas_rad - b.truth(kPitch), 5.0 * (a.pitch_meas_rad - a.truth(kPitch)), 1e-15);
}

TEST(Faults, DropoutRemovesRollAndPitchForItsWindow) {
  Scenario s = Quiet();
  s.faults = {Spec(FaultKind::kEarthSensorDropout, 100.0, 60.0)};
  Simulator sim(s);
  for (double t : {98.0, 100.0, 158.0, 160.0}) {
    sim.AdvanceTo(t);
    const TelemetryFrame f = sim.SampleTelemetry();
    const bool dropped = t >= 100.0 && t < 160.0;
    EXPECT_EQ(std::isnan(f.roll_meas_rad), dropped) << t;
    EXPECT_EQ(std::isnan(f.pitch_meas_rad), dropped) << t;
    EXPECT_TRUE(std::isfinite(f.h_meas_Nms));  // the wheel's tachometer is not the Earth sensor
  }
}

TEST(Faults, PivotStuckFreezesGammaWhileCommandsAreSent) {
  Scenario s = Quiet();
  s.faults = {Spec(FaultKind::kPivotStuck, 50.0, 200.0)};
  Simulator sim(s);
  sim.AddPivotPulse({0.0, 10.0, rad(0.01)});  // before the fault: moves 0.1°
  sim.AdvanceTo(60.0);
  EXPECT_NEAR(sim.state()(kPivot), rad(0.1), 1e-12);
  sim.AddPivotPulse({60.0, 80.0, rad(0.01)});  // stuck: nothing
  sim.AdvanceTo(100.0);
  EXPECT_NEAR(sim.state()(kPivot), rad(0.1), 1e-12);
  EXPECT_EQ(sim.inputs().pivot_rate, 0.0);
  sim.AddPivotPulse({100.0, 300.0, rad(0.001)});  // straddles the end at 250 s: the last 50 s move it
  sim.AdvanceTo(400.0);
  EXPECT_NEAR(sim.state()(kPivot), rad(0.1 + 0.05), 1e-12);
}

TEST(Faults, PivotDriftAddsItsRate) {
  Scenario s = Quiet();
  s.faults = {Spec(FaultKind::kPivotDrift, 0.0, 100.0, rad(-0.002))};
  Simulator sim(s);
  sim.AdvanceTo(500.0);
  EXPECT_NEAR(sim.state()(kPivot), rad(-0.2), 1e-12);
}

// Twin runs: the first with a torquer fault, the second commanded what the fault makes the
// torquer do; the states agree to the integrator's accuracy (an hour with restarts at
// different instants: ~1e-9 rad, docs/design.md "Dynamics").
void ExpectSameTruth(const Simulator& a, const Simulator& b, double tol = 1e-10) {
  for (int i = 0; i < kTruthStateSize; ++i) EXPECT_NEAR(a.state()(i), b.state()(i), tol) << "state " << i;
}

TEST(Faults, TorquerReversedFlipsTheTorqueSign) {
  const Scenario s = Quiet();
  Simulator faulty(s), twin(s), plain(s);
  faulty.InjectFault(Spec(FaultKind::kTorquerReversed), "test");
  faulty.SetTorquerPolarity(1);
  twin.SetTorquerPolarity(-1);
  plain.SetTorquerPolarity(1);
  faulty.AdvanceTo(3600.0);
  twin.AdvanceTo(3600.0);
  plain.AdvanceTo(3600.0);
  ExpectSameTruth(faulty, twin);
  EXPECT_GT(std::abs(faulty.state()(kYaw) - plain.state()(kYaw)), 1e-5);  // and it matters
  EXPECT_EQ(faulty.applied_inputs().torquer_polarity, -1);
  EXPECT_EQ(faulty.SampleTelemetry().torquer, 1);  // the current sense is before the harness
}

TEST(Faults, TorquerFailedOffAndStuckOn) {
  const Scenario s = Quiet();
  Simulator off(s), off_twin(s);
  off.InjectFault(Spec(FaultKind::kTorquerFailedOff), "test");
  off.SetTorquerPolarity(1);
  off.AdvanceTo(3600.0);
  off_twin.AdvanceTo(3600.0);
  ExpectSameTruth(off, off_twin);
  EXPECT_EQ(off.SampleTelemetry().torquer, 0);

  Simulator stuck(s), stuck_twin(s);
  stuck.SetTorquerPolarity(-1);
  stuck_twin.SetTorquerPolarity(-1);
  stuck.InjectFault(Spec(FaultKind::kTorquerStuckOn, 1000.0), "test");
  stuck.AdvanceTo(2000.0);
  stuck_twin.AdvanceTo(2000.0);
  stuck.SetTorquerPolarity(0);  // the driver does not let go
  stuck.AdvanceTo(3600.0);
  stuck_twin.AdvanceTo(3600.0);
  ExpectSameTruth(stuck, stuck_twin, 1e-8);
  EXPECT_EQ(stuck.SampleTelemetry().torquer, -1);

  Simulator from_off(s);  // stuck while off: it comes on at +1
  from_off.InjectFault(Spec(FaultKind::kTorquerStuckOn), "test");
  from_off.AdvanceTo(10.0);
  EXPECT_EQ(from_off.applied_inputs().torquer_polarity, 1);
}

TEST(Faults, WheelTorqueDegradationScalesTheWheelTorque) {
  Scenario s = Quiet();
  s.initial.pitch_rad = rad(0.05);  // a pitch error for the loop to work on
  Simulator plain(s), faulty(s);
  faulty.InjectFault(Spec(FaultKind::kWheelTorqueDegradation, 0.0, 0.0, 0.25), "test");
  EXPECT_NEAR(faulty.wheel_torque(), 0.25 * plain.wheel_torque(), 1e-18);
  EXPECT_NE(plain.wheel_torque(), 0.0);
  plain.AdvanceTo(100.0);
  faulty.AdvanceTo(100.0);
  // The loop pulls a quarter as hard (ωn halved): the pitch error is still larger.
  EXPECT_GT(std::abs(faulty.state()(kPitch)), 1.5 * std::abs(plain.state()(kPitch)));
}

TEST(Faults, GeomagneticDisturbanceScalesTheField) {
  const Scenario s = Quiet();
  Scenario stronger = s;
  stronger.environment.field_Bz_T *= 3.0;
  Simulator faulty(s), twin(stronger);
  faulty.InjectFault(Spec(FaultKind::kGeomagneticDisturbance, 0.0, 0.0, 3.0), "test");
  EXPECT_NEAR(faulty.field_body()(2), 3.0 * s.environment.field_Bz_T, 1e-20);
  faulty.SetTorquerPolarity(1);
  twin.SetTorquerPolarity(1);
  faulty.AdvanceTo(3600.0);
  twin.AdvanceTo(3600.0);
  ExpectSameTruth(faulty, twin);
}

// Sensor intrusion. At i = 0 the spacecraft's nadir is in the equator plane and the Sun at
// declination δ stands at the angle α from nadir with cos α = cos δ cos H, H its hour angle
// from local midnight (spherical trigonometry). The spike's peak is at α = ρ.
struct Peak {
  double t_s;
  double weight;
};

std::vector<Peak> IntrusionPeaks(const FaultModel& m, FaultBody body, double step_s) {
  std::vector<Peak> peaks;
  double w_prev = 0.0, w_now = m.Intrusion(body, 0.0).weight;
  for (double t = step_s; t <= 86400.0; t += step_s) {
    const double w_next = m.Intrusion(body, t).weight;
    if (w_now > 0.0 && w_now >= w_prev && w_now > w_next) peaks.push_back({t - step_s, w_now});
    w_prev = w_now;
    w_now = w_next;
  }
  return peaks;
}

Scenario Equatorial(const std::string& epoch_utc, double epoch_unix_s) {
  Scenario s = Quiet();
  s.orbit.epoch_utc = epoch_utc;
  s.orbit.epoch_unix_s = epoch_unix_s;
  s.orbit.elements.i_rad = 0.0;
  s.orbit.elements.e = 0.0;
  return s;
}

TEST(Faults, SunIntrusionPeaksAtTheEquinoxLocalTimes) {
  const Scenario s = Equatorial("2026-03-20T00:00:00Z", 1773964800.0);
  const FaultModel m(s);
  const std::vector<Peak> peaks = IntrusionPeaks(m, FaultBody::kSun, 10.0);
  ASSERT_EQ(peaks.size(), 2u);
  // Local midnight: the spacecraft's right ascension 180° from the Sun's (found by bisection
  // on the angle, independently of the model's nadir geometry), both in the orbit's frame
  // (the mean equator of the epoch: the EME2000 Sun precessed, P0).
  const Eigen::Matrix3d P0 = MeanOfDateFromEme2000(TtSecondsSinceJ2000(s.orbit.epoch_unix_s));
  const auto ra_offset = [&](double t) {
    const Eigen::Vector3d r = ElementsToState(PropagateElements(s.orbit.elements, t)).r_m;
    const Eigen::Vector3d sun = P0 * SunPositionEme2000(TtSecondsSinceJ2000(s.orbit.epoch_unix_s + t));
    return std::remainder(std::atan2(r.y(), r.x()) - std::atan2(sun.y(), sun.x()) - kPi, 2.0 * kPi);
  };
  double lo = peaks[0].t_s, hi = peaks[1].t_s;
  ASSERT_LT(ra_offset(lo), 0.0);
  ASSERT_GT(ra_offset(hi), 0.0);
  for (int i = 0; i < 60; ++i) (ra_offset(0.5 * (lo + hi)) < 0.0 ? lo : hi) = 0.5 * (lo + hi);
  const double midnight = 0.5 * (lo + hi);
  const Eigen::Vector3d sun = P0 * SunPositionEme2000(TtSecondsSinceJ2000(s.orbit.epoch_unix_s + midnight));
  const double dec = std::asin(sun.z() / sun.norm());
  const double rho = std::asin(kEarthRadius_m / s.orbit.elements.a_m);
  const double H = std::acos(std::cos(rho) / std::cos(dec));
  // The hour angle turns at the orbit's rate less the Sun's motion along the ecliptic.
  const double rate = MeanMotion(s.orbit.elements.a_m) - 2.0 * kPi / (365.2422 * 86400.0);
  EXPECT_NEAR(peaks[0].t_s, midnight - H / rate, 30.0);
  EXPECT_NEAR(peaks[1].t_s, midnight + H / rate, 30.0);
  EXPECT_NEAR(H / rate, 34.8 * 60.0, 60.0);  // ≈ ±35 min around local midnight
  // The shift points along the Sun's direction across the nadir: at the equinox the Sun is
  // nearly in the orbit plane, so the spike is in pitch, of opposite sign before and after.
  const IntrusionGeometry before = m.Intrusion(FaultBody::kSun, peaks[0].t_s);
  const IntrusionGeometry after = m.Intrusion(FaultBody::kSun, peaks[1].t_s);
  EXPECT_GT(std::abs(before.pitch_dir), 0.99);
  EXPECT_LT(before.pitch_dir * after.pitch_dir, 0.0);
}

TEST(Faults, NoSunIntrusionAtTheSolstice) {
  // δ = 23.4° > ρ + w = 10.2°: the Sun never comes near the Earth's limb.
  const FaultModel m(Equatorial("2026-06-21T00:00:00Z", 1782000000.0));
  EXPECT_TRUE(IntrusionPeaks(m, FaultBody::kSun, 60.0).empty());
  for (double t = 0.0; t < 86400.0; t += 600.0) EXPECT_GT(m.Intrusion(FaultBody::kSun, t).nadir_angle_rad, rad(13.0));
}

TEST(Faults, IntrusionSpikesTheTelemetryOnlyInsideTheBand) {
  Scenario s = Equatorial("2026-03-20T00:00:00Z", 1773964800.0);
  FaultSpec f = Spec(FaultKind::kSensorIntrusion, 0.0, 0.0, rad(kSunIntrusionPeak_deg));
  f.body = FaultBody::kSun;
  s.faults = {f};
  const FaultModel m(s);
  const std::vector<Peak> peaks = IntrusionPeaks(m, FaultBody::kSun, 10.0);
  ASSERT_EQ(peaks.size(), 2u);
  const Eigen::Vector2d at_peak = m.EarthSensorOffset(peaks[0].t_s);
  EXPECT_NEAR(at_peak.norm(), rad(kSunIntrusionPeak_deg) * peaks[0].weight, 1e-12);
  EXPECT_GT(peaks[0].weight, 0.99);
  EXPECT_EQ(m.EarthSensorOffset(peaks[0].t_s - 3600.0).norm(), 0.0);
  EXPECT_EQ(m.EarthSensorOffset(peaks[0].t_s + 2.0 * 3600.0 + 600.0).norm(), 0.0);  // beyond the second spike
}

}  // namespace
}  // namespace tiltops::sim
