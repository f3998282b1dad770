#include "sim/fault_spec.hpp"

#include <array>
#include <cmath>
#include <fmt/format.h>

#include "sim/units.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::sim {
namespace {

constexpr std::array<FaultKindInfo, 14> kKinds = {{
    {FaultKind::kEarthSensorBias, "earth_sensor_bias", FaultParam::kAxisValueDeg,
     "axis = \"roll\"|\"pitch\", value_deg: the Earth sensor's angle reads value_deg too high"},
    {FaultKind::kEarthSensorNoise, "earth_sensor_noise", FaultParam::kFactor,
     "factor: the Earth sensor's noise standard deviation is multiplied by factor"},
    {FaultKind::kEarthSensorDropout, "earth_sensor_dropout", FaultParam::kNone,
     "no roll/pitch telemetry (the Earth sensor reports no Earth)"},
    {FaultKind::kSensorIntrusion, "sensor_intrusion", FaultParam::kBody,
     "body = \"sun\"|\"moon\" [, value_deg = peak]: spikes in roll/pitch while the body crosses the Earth's limb in the sensor's view"},
    {FaultKind::kTelemetryGap, "telemetry_gap", FaultParam::kNone, "no telemetry frames reach the ground"},
    {FaultKind::kUplinkLoss, "uplink_loss", FaultParam::kNone, "commands are not received on board"},
    {FaultKind::kUplinkDelay, "uplink_delay", FaultParam::kDelay_s,
     "delay_s: commands reach the spacecraft delay_s later than the ground expects"},
    {FaultKind::kWheelTorqueDegradation, "wheel_torque_degradation", FaultParam::kFactor,
     "factor in [0, 1]: the wheel delivers factor times the commanded torque (and of its limit)"},
    {FaultKind::kPivotStuck, "pivot_stuck", FaultParam::kNone, "the pivot does not move, whatever is commanded"},
    {FaultKind::kPivotDrift, "pivot_drift", FaultParam::kRate_deg_s,
     "rate_deg_s: the pivot creeps at this rate on top of what is commanded (to its stops)"},
    {FaultKind::kTorquerStuckOn, "torquer_stuck_on", FaultParam::kNone,
     "the torquer stays on at the polarity it had (+1 if it was off)"},
    {FaultKind::kTorquerFailedOff, "torquer_failed_off", FaultParam::kNone, "the torquer produces no torque"},
    {FaultKind::kTorquerReversed, "torquer_reversed", FaultParam::kNone, "the torquer's polarity is inverted"},
    {FaultKind::kGeomagneticDisturbance, "geomagnetic_disturbance", FaultParam::kFactor,
     "factor: the geomagnetic field (Bz) is multiplied by factor"},
}};

constexpr double kMaxBias_deg = 10.0;
constexpr double kMaxIntrusionPeak_deg = 5.0;
constexpr double kMaxDriftRate_deg_s = 1.0;
constexpr double kMaxFactor = 1000.0;

}  // namespace

std::span<const FaultKindInfo> FaultKinds() { return kKinds; }

const FaultKindInfo& InfoOf(FaultKind kind) {
  for (const FaultKindInfo& k : kKinds) {
    if (k.kind == kind) return k;
  }
  return kKinds[0];  // unreachable: every enumerator has a row (tested)
}

std::optional<FaultKind> FaultKindFromName(std::string_view name) {
  for (const FaultKindInfo& k : kKinds) {
    if (k.name == name) return k.kind;
  }
  return std::nullopt;
}

std::string_view ToString(FaultKind kind) { return InfoOf(kind).name; }
std::string_view ToString(FaultAxis axis) { return axis == FaultAxis::kRoll ? "roll" : "pitch"; }
std::string_view ToString(FaultBody body) { return body == FaultBody::kSun ? "sun" : "moon"; }

std::string DescribeFault(const FaultSpec& f) {
  const std::string_view name = ToString(f.kind);
  switch (InfoOf(f.kind).param) {
    case FaultParam::kNone: return std::string(name);
    case FaultParam::kAxisValueDeg: return fmt::format("{} {} {:+.3f} deg", name, ToString(f.axis), deg(f.value));
    case FaultParam::kFactor: return fmt::format("{} x{:g}", name, f.value);
    case FaultParam::kBody: return fmt::format("{} {} (peak {:.2f} deg)", name, ToString(f.body), deg(f.value));
    case FaultParam::kDelay_s: return fmt::format("{} +{:g} s", name, f.value);
    case FaultParam::kRate_deg_s: return fmt::format("{} {:+.4f} deg/s", name, deg(f.value));
  }
  return std::string(name);
}

std::string ValidateFault(const FaultSpec& f, std::string_view where) {
  const std::string at = where.empty() ? std::string() : std::string(where) + ".";
  // The time grammar's range (util/time_grammar.hpp): a fault at 1e300 s or lasting 1e300 s
  // is a typo, whichever route (scenario, instructor line, journal) it came by.
  if (!std::isfinite(f.at_s) || f.at_s < 0.0 || f.at_s > util::kMaxDuration_s)
    return fmt::format("{}at must be a time in [0, 3650 d], got {:g} s", at, f.at_s);
  if (!std::isfinite(f.duration_s) || f.duration_s < 0.0 || f.duration_s > util::kMaxDuration_s)
    return fmt::format("{}duration must be in [0, 3650 d], got {:g} s", at, f.duration_s);
  const double v = f.value;
  switch (InfoOf(f.kind).param) {
    case FaultParam::kNone: break;
    case FaultParam::kAxisValueDeg:
      if (!std::isfinite(v) || std::abs(deg(v)) > kMaxBias_deg)
        return fmt::format("{}value_deg must be within ±{:g} deg, got {:g}", at, kMaxBias_deg, deg(v));
      break;
    case FaultParam::kBody:
      if (!(deg(v) > 0.0 && deg(v) <= kMaxIntrusionPeak_deg))
        return fmt::format("{}value_deg must be in (0, {:g}] deg, got {:g}", at, kMaxIntrusionPeak_deg, deg(v));
      break;
    case FaultParam::kFactor:
      if (f.kind == FaultKind::kWheelTorqueDegradation) {
        if (!(v >= 0.0 && v <= 1.0)) return fmt::format("{}factor must be in [0, 1], got {:g}", at, v);
      } else if (f.kind == FaultKind::kEarthSensorNoise) {
        if (!(v > 0.0 && v <= kMaxFactor)) return fmt::format("{}factor must be in (0, {:g}], got {:g}", at, kMaxFactor, v);
      } else if (!(std::isfinite(v) && std::abs(v) <= kMaxFactor)) {
        return fmt::format("{}factor must be a number within ±{:g}, got {:g}", at, kMaxFactor, v);
      }
      break;
    case FaultParam::kDelay_s:
      if (!(v > 0.0 && v <= 3600.0)) return fmt::format("{}delay_s must be in (0, 3600] s, got {:g}", at, v);
      break;
    case FaultParam::kRate_deg_s:
      if (!std::isfinite(v) || v == 0.0 || std::abs(deg(v)) > kMaxDriftRate_deg_s)
        return fmt::format("{}rate_deg_s must be non-zero and within ±{:g} deg/s, got {:g}", at, kMaxDriftRate_deg_s, deg(v));
      break;
  }
  return {};
}

}  // namespace tiltops::sim
