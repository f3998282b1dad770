// What the Service panel shows (issue 14): the customer's side of the attitude, as plain data
// built once per frame from the session's ServiceMonitor (service/service.hpp). The operator
// sees the estimate's view — the beam on the target, the EIRP loss, the polarization error and
// what it costs — computed from the EKF attitude; the truth's view is filled only for an
// instructor who toggled the truth on. Earth stations are the ground's own measurement (their
// look angles and pointing loss follow the orbit the ground knows), so everyone sees them.
// Limits colour the values as the attitude limits do (control/limits.hpp: beam_err,
// eirp_loss, pol_err; each station's loss_limit_dB).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "control/limits.hpp"
#include "control/session.hpp"

namespace tiltops::console {

struct ServiceBeamValues {
  double beam_error_km = std::numeric_limits<double>::quiet_NaN();  // NaN: the boresight misses the Earth
  double eirp_loss_dB = std::numeric_limits<double>::quiet_NaN();
  double pol_error_deg = std::numeric_limits<double>::quiet_NaN();
  double pol_loss_dB = std::numeric_limits<double>::quiet_NaN();     // mismatch loss −20 log|cos Δ|
  double xpd_dB = std::numeric_limits<double>::quiet_NaN();          // cross-polar discrimination
  double off_axis_deg = std::numeric_limits<double>::quiet_NaN();
  double beam_lat_deg = std::numeric_limits<double>::quiet_NaN();    // where the boresight meets the Earth
  double beam_lon_deg = std::numeric_limits<double>::quiet_NaN();
};

struct ServiceStationRow {
  std::string name;
  std::string tracking;           // "fixed", "step", "program"
  double diameter_m = 0.0, frequency_GHz = 0.0, beamwidth_deg = 0.0;
  double az_deg = 0.0, el_deg = 0.0, range_km = 0.0;
  double pointing_error_deg = 0.0, loss_dB = 0.0, loss_limit_dB = 0.0;
  bool link = true;               // loss within its limit and the satellite above the horizon
};

// A limit's state as the panel colours it: the level of its alarm while the alarm is active
// or not yet acknowledged (as the attitude table colours the pivot and the wheel).
struct ServiceLimitState {
  control::AlarmLevel level = control::AlarmLevel::kNone;
  double yellow = std::numeric_limits<double>::quiet_NaN();  // the limit values, NaN: off
  double red = std::numeric_limits<double>::quiet_NaN();
};

struct ServicePanelModel {
  bool have_frame = false;
  bool show_truth = false;        // instructor mode, truth toggled on
  bool watched = false;           // the service limits are watched (from tolerances.settle_s on)
  double settle_s = 0.0;
  bool target_given = false;      // false: the slot's sub-satellite point (the paper's Eqs. 5–7)
  double target_lat_deg = 0.0, target_lon_deg = 0.0;
  double peak_eirp_dBW = 0.0, beamwidth_deg = 0.0, pol_angle_deg = 0.0;
  ServiceBeamValues est;          // the operator's view (EKF attitude)
  ServiceBeamValues truth;        // instructor only; NaN otherwise
  ServiceLimitState beam_limit, eirp_limit, pol_limit;
  std::vector<ServiceStationRow> stations;
  int links_kept = 0;
};

ServicePanelModel BuildServicePanel(const control::Session& session, bool show_truth);

}  // namespace tiltops::console
