// Yellow and red limits an operator watches, each raising one alarm (control/alarms.hpp).
//
//   name       alarm key       value                                     unit    alarm when
//   roll_err   roll_err        |roll estimate − reference|               deg     above
//   pitch_err  pitch_err       |pitch estimate − reference|              deg     above
//   yaw_err    yaw_err         |yaw estimate − reference|                deg     above
//   pivot      pivot_limit     |pivot angle|                             deg     above
//   wheel      wheel_range     distance of h to the nearer range end     N·m·s   below
//   nis        ekf_divergence  mean NIS over the last 30 frames (60 s)   -       above
//   tlm_age    tlm_age         time since the last telemetry frame       s       above
//   schedule   schedule_dry    time until the plan's pivot schedule      s       below
//                              runs dry (its last pair + one interval)
//   beam_err   beam_err        beam centre to target, estimate's view    km      above
//   eirp_loss  eirp_loss       EIRP loss at the target, estimate's view  dB      above
//   pol_err    pol_err         |polarization error| at the target, est.  deg     above
//   pivot_disagree pivot_disagree |telemetered − expected pivot|         deg     above
//   es_jump    earth_sensor_jump |mean Earth-sensor innovation| over 30 s deg     above
//   es_age     earth_sensor_data time since the last frame with roll and     s       above
//                              pitch (a dropout: the filter has h only)
//   torquer_disagree torquer_disagree time the telemetered torquer flag has  s       above
//                              differed from what the ground commanded
//   (the detectors of control/detection.hpp; each alarm names the procedure that answers it)
//
// Defaults (a scenario's `limits = { yaw_err = { yellow = 0.3, red = 0.5 }, ... }` and the
// operator's `limit yaw_err red 0.4` change them; "off" or false switches a level off):
//   pointing: yellow = the scenario's tolerance (roll_max, yaw_max; 5 × pitch_rms), red =
//             twice that; watched once the run has settled (tolerances.settle_s), as the
//             daily plan's pointing checks are: the acquisition's errors are expected.
//   pivot: 90 % / 98 % of its travel; wheel: 10 % / 2 % of the range from either end;
//   nis: 12 / 30 (a consistent filter gives 3); tlm_age: 3 / 10 telemetry periods;
//   schedule: yellow when it is dry (0 s left), red after 10 min dry; watched only while
//   a plan schedules the pivot (the ground loop's own schedule never runs dry).
//   service (issue 14, the estimate channels of service/service.hpp, watched from settle_s
//   on like the pointing): eirp_loss: yellow = tolerances.eirp_loss_max_dB; pol_err:
//   yellow = tolerances.pol_error_max_deg; beam_err: yellow = the ground distance at which
//   the beam centre's miss alone costs eirp_loss_max_dB at the sub-satellite point,
//   (a − Re)·tan(θ3dB·√(L/12)) (S.672 main lobe: 541 km for 3°, 1 dB, GEO); red = twice.
//   es_age and torquer_disagree: 3 / 10 telemetry periods, as tlm_age;
//   pivot_disagree: 0.01 / 0.05 deg; es_jump: 6·σ_es/√15 (0.025 deg for KOREASAT) / twice that,
//   watched from settle_s on (the innovations are not white while the filter converges).
// A raised level clears only once the value is back by 10 % of its limit (hysteresis:
// noise on a limit does not raise and clear it every frame).
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "sim/scenario.hpp"

namespace tiltops::control {

enum class AlarmLevel { kNone = 0, kYellow = 1, kRed = 2 };
std::string_view ToString(AlarmLevel level);

enum LimitId : int { kLimRollErr, kLimPitchErr, kLimYawErr, kLimPivot, kLimWheel, kLimNis, kLimTlmAge, kLimSchedule,
                     kLimBeamErr, kLimEirpLoss, kLimPolErr, kLimPivotDisagree, kLimEarthSensorJump,
                     kLimEarthSensorAge, kLimTorquerDisagree, kLimitCount };

struct LimitDef {
  std::string_view name;       // scenario limits.NAME, `limit NAME yellow|red VALUE`
  std::string_view alarm_key;  // the key of the alarm it raises
  std::string_view unit;
  bool below;                  // alarm when the value falls below the limit (else: above)
  std::string_view what;       // for messages: "yaw estimate − reference"
  std::string_view procedure = {};  // the recovery procedure its alarm suggests (procedures/NAME.lua)
};

const std::array<LimitDef, kLimitCount>& LimitDefinitions();
std::optional<LimitId> FindLimit(std::string_view name);
std::string LimitNames();  // "roll_err, pitch_err, ..."
// beam_err's default yellow (above), km; NaN when the scenario gives no basis for it.
double BeamErrorForLossKm(const sim::Scenario& scenario);

struct LimitValues {
  double yellow = std::numeric_limits<double>::quiet_NaN();  // NaN: that level is off
  double red = std::numeric_limits<double>::quiet_NaN();
};

class Limits {
 public:
  // The defaults above, then the scenario's `limits`. Throws std::invalid_argument for a
  // scenario setting that breaks the rules of Set.
  explicit Limits(const sim::Scenario& scenario);
  // Red must not be inside yellow (above: red ≥ yellow; below: red ≤ yellow); "above"
  // limits are ≥ 0. NaN switches the level off. Throws std::invalid_argument naming the
  // limit, the level and the value.
  void Set(LimitId id, AlarmLevel level, double value);
  const LimitValues& at(LimitId id) const { return values_[static_cast<size_t>(id)]; }
  // The level for `value` given the level `now` (with the hysteresis above). NaN: kNone.
  AlarmLevel Classify(LimitId id, double value, AlarmLevel now) const;
  double ThresholdOf(LimitId id, AlarmLevel level) const;
  std::string Describe(LimitId id) const;  // "yaw_err: yellow 0.400 deg, red 0.800 deg"
  double settle_s() const { return settle_s_; }

 private:
  std::array<LimitValues, kLimitCount> values_{};
  double settle_s_ = 0.0;
};

}  // namespace tiltops::control
