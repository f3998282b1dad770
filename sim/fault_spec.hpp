// What a fault is (issue 11): its kind and parameters, as a scenario schedules it
// (`faults = { { at = "6h", kind = "pivot_stuck", duration = "2h" } }`) or an instructor
// injects it live (`:fault pivot stuck for 2h`). The model that applies faults to the truth
// is sim/faults.hpp; this header is only the description, so that sim/scenario.hpp can hold
// a list of them.
//
// Every fault acts on the truth (the spacecraft and the space link) only. The ground loop,
// the EKF and the operator see a fault through its effects in telemetry, never the fault.
#pragma once

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace tiltops::sim {

enum class FaultKind {
  kEarthSensorBias,         // {axis = "roll"|"pitch", value_deg}: the measured angle shifted
  kEarthSensorNoise,        // {factor}: Earth-sensor noise σ multiplied
  kEarthSensorDropout,      // no roll/pitch telemetry (NaN in the frame)
  kSensorIntrusion,         // {body = "sun"|"moon", value_deg = peak}: spikes near the limb
  kTelemetryGap,            // no frames reach the ground
  kUplinkLoss,              // commands are not received on board
  kUplinkDelay,             // {delay_s}: commands reach the spacecraft delay_s late
  kWheelTorqueDegradation,  // {factor}: the wheel delivers factor × the commanded torque
  kPivotStuck,              // the pivot does not move, whatever is commanded
  kPivotDrift,              // {rate_deg_s}: the pivot creeps at this rate (to its stops)
  kTorquerStuckOn,          // the torquer stays at the polarity it had (+1 if it was off)
  kTorquerFailedOff,        // the torquer produces no torque
  kTorquerReversed,         // the torquer's polarity is inverted
  kGeomagneticDisturbance,  // {factor}: the geomagnetic field (Bz) multiplied
};

enum class FaultAxis { kRoll, kPitch };
enum class FaultBody { kSun, kMoon };

// The one table of fault kinds: name, which parameter it takes, and help text. The
// scenario schema, the instructor's `:fault` line and the help are generated from it.
enum class FaultParam { kNone, kAxisValueDeg, kFactor, kBody, kDelay_s, kRate_deg_s };
struct FaultKindInfo {
  FaultKind kind;
  std::string_view name;
  FaultParam param;
  std::string_view help;
};
std::span<const FaultKindInfo> FaultKinds();
const FaultKindInfo& InfoOf(FaultKind kind);
std::optional<FaultKind> FaultKindFromName(std::string_view name);
std::string_view ToString(FaultKind kind);
std::string_view ToString(FaultAxis axis);
std::string_view ToString(FaultBody body);

// Default peak Earth-sensor error of an intrusion, deg (the Sun is far brighter in the
// sensor's infrared band than the Moon).
inline constexpr double kSunIntrusionPeak_deg = 0.3;
inline constexpr double kMoonIntrusionPeak_deg = 0.1;

struct FaultSpec {
  FaultKind kind = FaultKind::kPivotStuck;
  double at_s = 0.0;                 // onset, s from the run start
  double duration_s = 0.0;           // <= 0 or infinite: until cleared (or the end of the run)
  FaultAxis axis = FaultAxis::kRoll; // earth_sensor_bias
  FaultBody body = FaultBody::kSun;  // sensor_intrusion
  // The kind's number, SI: bias and intrusion peak rad, factor, delay s, drift rad/s.
  double value = 0.0;

  bool open_ended() const { return !(duration_s > 0.0) || duration_s == std::numeric_limits<double>::infinity(); }
  double end_s() const { return open_ended() ? std::numeric_limits<double>::infinity() : at_s + duration_s; }
};

// "pivot_stuck", "earth_sensor_bias roll +0.100 deg", "uplink_delay +30 s", ...: the
// kind and its parameter, for the instructor's list and the journal.
std::string DescribeFault(const FaultSpec& spec);
// Why a spec is unusable (empty when it is fine): the checks the scenario schema and the
// `:fault` line share. `field` prefixes each message ("faults[2].factor must be > 0, got -1").
std::string ValidateFault(const FaultSpec& spec, std::string_view where = {});

}  // namespace tiltops::sim
