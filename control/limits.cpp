#include "control/limits.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "control/detection.hpp"
#include "sim/units.hpp"

namespace tiltops::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kHysteresis = 0.1;  // of the limit
constexpr double kDrySchedule_s = 600.0;
constexpr double kEquatorialRadius_m = 6378137.0;  // WGS-84

const std::array<LimitDef, kLimitCount> kDefinitions = {{
    {"roll_err", "roll_err", "deg", false, "roll estimate − reference"},
    {"pitch_err", "pitch_err", "deg", false, "pitch estimate − reference"},
    {"yaw_err", "yaw_err", "deg", false, "yaw estimate − reference"},
    {"pivot", "pivot_limit", "deg", false, "pivot angle"},
    {"wheel", "wheel_range", "N·m·s", true, "wheel momentum margin to its range"},
    {"nis", "ekf_divergence", "", false, "estimator mean NIS over 60 s", "sensor_intrusion"},
    {"tlm_age", "tlm_age", "s", false, "telemetry age", "telemetry_gap"},
    {"schedule", "schedule_dry", "s", true, "time until the pivot schedule runs dry"},
    {"beam_err", "beam_err", "km", false, "beam centre (estimate) to target distance"},
    {"eirp_loss", "eirp_loss", "dB", false, "EIRP loss (estimate) at the target"},
    {"pol_err", "pol_err", "deg", false, "polarization error (estimate) at the target"},
    {"pivot_disagree", "pivot_disagree", "deg", false, "telemetered − expected pivot", "pivot_anomaly"},
    {"es_jump", "earth_sensor_jump", "deg", false, "Earth-sensor mean innovation over 30 s", "sensor_intrusion"},
    {"es_age", "earth_sensor_data", "s", false, "time without Earth-sensor roll and pitch", "telemetry_gap"},
    {"torquer_disagree", "torquer_disagree", "s", false, "time the torquer flag differs from the commanded",
     "torquer_anomaly"},
}};

std::string Value(double v, std::string_view unit) {
  if (std::isnan(v)) return "off";
  return unit.empty() ? fmt::format("{:.3g}", v) : fmt::format("{:.3f} {}", v, unit);
}

}  // namespace

double BeamErrorForLossKm(const sim::Scenario& s) {
  const double loss = s.tolerances.eirp_loss_max_dB, theta3 = s.service.beamwidth_3dB_rad;
  const double altitude_m = s.orbit.elements.a_m - kEquatorialRadius_m;
  if (!(loss > 0.0) || !(theta3 > 0.0) || !(altitude_m > 0.0)) return kNaN;
  return altitude_m * std::tan(theta3 * std::sqrt(loss / 12.0)) / 1000.0;
}

std::string_view ToString(AlarmLevel level) {
  switch (level) {
    case AlarmLevel::kNone: return "none";
    case AlarmLevel::kYellow: return "yellow";
    case AlarmLevel::kRed: return "red";
  }
  return "?";
}

const std::array<LimitDef, kLimitCount>& LimitDefinitions() { return kDefinitions; }

std::optional<LimitId> FindLimit(std::string_view name) {
  for (int i = 0; i < kLimitCount; ++i) {
    if (kDefinitions[static_cast<size_t>(i)].name == name) return static_cast<LimitId>(i);
  }
  return std::nullopt;
}

std::string LimitNames() {
  std::string out;
  for (const LimitDef& d : kDefinitions) out += (out.empty() ? "" : ", ") + std::string(d.name);
  return out;
}

Limits::Limits(const sim::Scenario& s) {
  const sim::Tolerances& tol = s.tolerances;
  settle_s_ = tol.settle_s;
  auto pointing = [&](LimitId id, double yellow_rad) {
    if (yellow_rad > 0.0) values_[id] = {deg(yellow_rad), 2.0 * deg(yellow_rad)};
  };
  pointing(kLimRollErr, tol.roll_max_rad);
  pointing(kLimPitchErr, 5.0 * tol.pitch_rms_rad);
  pointing(kLimYawErr, tol.yaw_max_rad);
  const double pivot_max = deg(s.spacecraft.pivot_max_rad);
  values_[kLimPivot] = {0.9 * pivot_max, 0.98 * pivot_max};
  const double range = s.spacecraft.h_max_Nms - s.spacecraft.h_min_Nms;
  values_[kLimWheel] = {0.1 * range, 0.02 * range};
  values_[kLimNis] = {12.0, 30.0};
  const double period = s.sensors.telemetry_period_s;
  values_[kLimTlmAge] = {3.0 * period, 10.0 * period};
  values_[kLimSchedule] = {0.0, -kDrySchedule_s};
  const double beam_km = BeamErrorForLossKm(s);
  if (beam_km > 0.0) values_[kLimBeamErr] = {beam_km, 2.0 * beam_km};
  if (tol.eirp_loss_max_dB > 0.0) values_[kLimEirpLoss] = {tol.eirp_loss_max_dB, 2.0 * tol.eirp_loss_max_dB};
  pointing(kLimPolErr, tol.pol_error_max_rad);
  values_[kLimPivotDisagree] = {0.01, 0.05};
  const double jump_deg = DefaultEarthSensorJumpDeg(s);
  values_[kLimEarthSensorJump] = {jump_deg, 2.0 * jump_deg};
  values_[kLimEarthSensorAge] = {3.0 * period, 10.0 * period};
  values_[kLimTorquerDisagree] = {3.0 * period, 10.0 * period};
  for (const sim::LimitSetting& setting : s.limits) {
    const std::optional<LimitId> id = FindLimit(setting.name);
    if (!id) throw std::invalid_argument("limits." + setting.name + ": unknown limit (known: " + LimitNames() + ")");
    // Both levels first, then the rule between them: a scenario may move both at once.
    LimitValues v = values_[*id];
    if (setting.yellow) v.yellow = *setting.yellow;
    if (setting.red) v.red = *setting.red;
    values_[*id] = {kNaN, kNaN};
    Set(*id, AlarmLevel::kYellow, v.yellow);
    Set(*id, AlarmLevel::kRed, v.red);
  }
}

void Limits::Set(LimitId id, AlarmLevel level, double value) {
  const LimitDef& d = kDefinitions[id];
  LimitValues& v = values_[id];
  const std::string what = fmt::format("limit {} {}", d.name, ToString(level));
  if (level == AlarmLevel::kNone) throw std::invalid_argument(what + ": the level must be yellow or red");
  if (std::isinf(value)) throw std::invalid_argument(what + " must be a finite number or off");
  if (!std::isnan(value) && !d.below && value < 0.0) {
    throw std::invalid_argument(fmt::format("{} must be >= 0 (it bounds |{}|), got {}", what, d.what, value));
  }
  const double other = level == AlarmLevel::kYellow ? v.red : v.yellow;
  if (!std::isnan(value) && !std::isnan(other)) {
    const double yellow = level == AlarmLevel::kYellow ? value : other;
    const double red = level == AlarmLevel::kRed ? value : other;
    const bool inside = d.below ? red > yellow : red < yellow;
    if (inside) {
      throw std::invalid_argument(fmt::format("{} {}: red must not be inside yellow ({} {} {})", what,
                                              Value(value, d.unit), Value(red, d.unit), d.below ? ">" : "<",
                                              Value(yellow, d.unit)));
    }
  }
  (level == AlarmLevel::kYellow ? v.yellow : v.red) = value;
}

double Limits::ThresholdOf(LimitId id, AlarmLevel level) const {
  const LimitValues& v = values_[id];
  return level == AlarmLevel::kRed ? v.red : level == AlarmLevel::kYellow ? v.yellow : kNaN;
}

AlarmLevel Limits::Classify(LimitId id, double value, AlarmLevel now) const {
  if (std::isnan(value)) return AlarmLevel::kNone;
  const bool below = kDefinitions[id].below;
  // Beyond `limit`; with `held` the level is already raised and must come back by the margin.
  auto beyond = [&](double limit, bool held) {
    if (std::isnan(limit)) return false;
    const double margin = held ? kHysteresis * std::abs(limit) : 0.0;
    return below ? value < limit + margin : value > limit - margin;
  };
  if (beyond(values_[id].red, now == AlarmLevel::kRed)) return AlarmLevel::kRed;
  if (beyond(values_[id].yellow, now != AlarmLevel::kNone)) return AlarmLevel::kYellow;
  return AlarmLevel::kNone;
}

std::string Limits::Describe(LimitId id) const {
  const LimitDef& d = kDefinitions[id];
  return fmt::format("{}: yellow {}, red {} ({}, alarm when {})", d.name, Value(values_[id].yellow, d.unit),
                     Value(values_[id].red, d.unit), d.what, d.below ? "below" : "above");
}

}  // namespace tiltops::control
