// Detection of every fault kind (issue 11): the default scenario with one fault, the ground
// loop alone, and the first alarm the operator
// sees after the onset — which alarm, how soon, and the procedure it suggests. The table is
// docs/operators.md's "what detects what"; each bound is the detection time it states. A clean
// day raises nothing, so none of these detections is a false alarm that happened to come.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "control/session.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"

namespace tiltops::scripting {
namespace {

// Sensor, link and pivot faults come at 50 h, after the scenario's settle time (2 d) from
// which the pointing and Earth-sensor jump limits are watched. The torquer, the field it
// acts on and the wheel are faulted at 6 h, during the yaw acquisition, when the torquer
// switches: once yaw has settled the torquer stays off for days, and a fault in a torquer
// that is not used is not observable (nor harmful) until the ground next commands it.
constexpr double kSettled = 50 * 3600.0, kAcquiring = 6 * 3600.0, kDay = 86400.0;

struct Detection {
  std::string key, procedure, text;
  double latency_s = NAN;  // NaN: nothing within the horizon
  double t_s = NAN;
};

// The first alarm raised after the onset, watching every frame for `horizon_s`.
Detection FirstAlarm(const std::string& fault, double horizon_s, double* max_pitch_err_deg = nullptr,
                     double onset_s = kSettled) {
  const std::string faults =
      fault.empty() ? "" : "faults = { { at = " + std::to_string(onset_s) + ", " + fault + " } }";
  const sim::Scenario s = LoadScenarioString("return { extends = 'koreasat_i2', " + faults + " }", "detect.lua");
  control::Session session(s);
  EXPECT_TRUE(session.AdvanceTo(onset_s).ok());
  for (double t = onset_s + 2.0; t <= onset_s + horizon_s; t += 2.0) {
    const control::AdvanceResult r = session.AdvanceTo(t);
    EXPECT_TRUE(r.ok()) << r.message;
    if (max_pitch_err_deg != nullptr && session.latest() != nullptr) {
      *max_pitch_err_deg = std::max(*max_pitch_err_deg, std::abs((*session.latest())[control::kChPitchErr]));
    }
    for (const control::Alarm& a : session.alarms()) {
      if (a.t_raised >= onset_s) return {a.key, a.procedure, a.text, a.t_raised - onset_s, a.t_raised};
    }
  }
  return {};
}

struct Case {
  double onset_s;
  const char* fault;      // the scenario's faults entry, after `at`
  const char* alarm;      // the first alarm's key (command_unverified: a prefix of #<id>)
  double within_s;        // detected within this long after the onset
  const char* procedure;  // the procedure it suggests
};

constexpr Case kCases[] = {
    {kSettled, "kind = 'earth_sensor_bias', axis = 'roll', value_deg = 0.1", "earth_sensor_jump", 60, "sensor_intrusion"},
    {kSettled, "kind = 'earth_sensor_noise', factor = 5", "ekf_divergence", 120, "sensor_intrusion"},
    {kSettled, "kind = 'earth_sensor_dropout', duration = '1h'", "earth_sensor_data", 10, "telemetry_gap"},
    {kSettled, "kind = 'telemetry_gap', duration = '1h'", "tlm_age", 10, "telemetry_gap"},
    {kSettled, "kind = 'uplink_loss'", "pivot_disagree", 600, "pivot_anomaly"},
    {kSettled, "kind = 'uplink_delay', delay_s = 120", "pivot_disagree", 600, "pivot_anomaly"},
    {kSettled, "kind = 'pivot_stuck'", "pivot_disagree", 600, "pivot_anomaly"},
    {kSettled, "kind = 'pivot_drift', rate_deg_s = 0.0001", "pivot_disagree", 0.01 / 0.0001 + 20, "pivot_anomaly"},
    {kSettled, "kind = 'wheel_torque_degradation', factor = 0", "earth_sensor_jump", 7200, "sensor_intrusion"},
    {kAcquiring, "kind = 'wheel_torque_degradation', factor = 0", "ekf_divergence", 3600, "sensor_intrusion"},
    {kAcquiring, "kind = 'torquer_failed_off'", "torquer_disagree", 10, "torquer_anomaly"},
    {kAcquiring, "kind = 'torquer_reversed'", "ekf_divergence", 3600, "sensor_intrusion"},
    {kAcquiring, "kind = 'geomagnetic_disturbance', factor = -2", "ekf_divergence", 3600, "sensor_intrusion"},
};

TEST(FaultDetection, EachFaultRaisesItsAlarmWithinItsStatedTime) {
  for (const Case& c : kCases) {
    const Detection d = FirstAlarm(c.fault, c.within_s + 2.0, nullptr, c.onset_s);
    std::printf("at %2.0f h %-58s %-18s %6.0f s  (bound %5.0f s)  %s\n", c.onset_s / 3600.0, c.fault, d.key.c_str(),
                d.latency_s, c.within_s, d.procedure.c_str());
    EXPECT_EQ(d.key, c.alarm) << c.fault << ": " << d.text;
    EXPECT_LE(d.latency_s, c.within_s) << c.fault;
    EXPECT_EQ(d.procedure, c.procedure) << c.fault;
    std::printf("    %s\n", d.text.c_str());
  }
}

// A torquer driver stuck on at the polarity it had shows when the ground next commands a
// change: that command fails verification (the current flag stays).
TEST(FaultDetection, AStuckTorquerFailsTheNextTorquerCommandsVerification) {
  const Detection d = FirstAlarm("kind = 'torquer_stuck_on'", kDay, nullptr, kAcquiring);
  std::printf("torquer_stuck_on: %s after %.0f s: %s\n", d.key.c_str(), d.latency_s, d.text.c_str());
  EXPECT_EQ(d.key.rfind("command_unverified#", 0), 0u) << d.text;
  EXPECT_NE(d.text.find("torquer failed verification"), std::string::npos) << d.text;
  EXPECT_EQ(d.procedure, "torquer_anomaly") << d.text;
}

// A Sun intrusion spikes near local midnight (the Sun behind the Earth's limb as the sensor
// sees it): the alarm (the Earth-sensor jump or the NIS) comes inside that window, not at
// the onset.
TEST(FaultDetection, ASunIntrusionIsDetectedNearLocalMidnight) {
  const Detection d = FirstAlarm("kind = 'sensor_intrusion', body = 'sun'", kDay);
  ASSERT_TRUE(d.key == "earth_sensor_jump" || d.key == "ekf_divergence") << d.text;
  EXPECT_EQ(d.procedure, "sensor_intrusion");
  const sim::Scenario s = LoadScenarioString("return { extends = 'koreasat_i2' }", "s.lua");
  const double utc_h = std::fmod((s.orbit.epoch_unix_s + d.t_s) / 3600.0, 24.0);
  const double local_h = std::fmod(utc_h + 116.0 / 15.0, 24.0);  // mean solar time at the slot
  const double from_midnight_min = 60.0 * std::min(local_h, 24.0 - local_h);
  std::printf("sun intrusion: %s %.0f s after the onset, %.0f min from local midnight\n", d.key.c_str(), d.latency_s,
              from_midnight_min);
  EXPECT_LE(from_midnight_min, 45.0);
}

// What is not detected, said plainly: a wheel at 1 % of its torque still tracks the slowly
// varying pitch reference. The pitch error grows (by half of a clean day's) but stays
// under its yellow limit (5 × the pitch rms tolerance), so no alarm comes in a day.
TEST(FaultDetection, AWheelAtOnePercentStaysUnderThePitchLimitForADay) {
  double clean = 0.0, weak = 0.0;
  FirstAlarm("", kDay, &clean);
  const Detection d = FirstAlarm("kind = 'wheel_torque_degradation', factor = 0.01", kDay, &weak);
  const sim::Scenario s = LoadScenarioString("return { extends = 'koreasat_i2' }", "s.lua");
  const double yellow_deg = deg(5.0 * s.tolerances.pitch_rms_rad);
  std::printf("wheel at 1 %%: %s; max |pitch error| %.4f deg (clean day %.4f, yellow %.3f)\n",
              d.key.empty() ? "no alarm" : d.key.c_str(), weak, clean, yellow_deg);
  EXPECT_TRUE(d.key.empty()) << d.text;
  EXPECT_GT(weak, 1.2 * clean) << "the fault acts";
  EXPECT_LT(weak, yellow_deg);
}

TEST(FaultDetection, ACleanDayRaisesNoAlarm) {
  const Detection d = FirstAlarm("", kDay);
  EXPECT_TRUE(d.key.empty()) << d.text << " at +" << d.latency_s << " s";
}

}  // namespace
}  // namespace tiltops::scripting
