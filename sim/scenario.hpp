// A scenario: everything a run is built from. It is parsed once (scripting/scenario_loader)
// from a Lua table and is immutable during the run (the Drake "model" side; the evolving
// values live in sim::TruthState, control::EkfState, ...). All values SI, angles in rad.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sim/earth_orientation_params.hpp"
#include "sim/fault_spec.hpp"

namespace tiltops::sim {

struct SpacecraftParams {
  // Principal moments of inertia about body x (yaw), y (roll), z (pitch), kg·m².
  double Ix = 0.0, Iy = 0.0, Iz = 0.0;
  // Momentum wheel: nominal axial momentum, allowed range, torque limit.
  double h_nominal_Nms = 0.0;
  double h_min_Nms = 0.0, h_max_Nms = 0.0;
  double wheel_torque_max_Nm = 0.0;
  // Pivot (wheel axis rotated about body y toward x): travel and rate limits.
  double pivot_max_rad = 0.0;
  double pivot_rate_max_rad_s = 0.0;
  // Skewed magnetic torquer (Eq. 17): dipole magnitude and skew angle β.
  double torquer_dipole_Am2 = 0.0;
  double torquer_skew_rad = 0.0;
};

struct OrbitElements {
  double a_m = 0.0;       // semimajor axis
  double e = 0.0;         // eccentricity
  double i_rad = 0.0;     // inclination
  double raan_rad = 0.0;  // right ascension of the ascending node Ω
  double argp_rad = 0.0;  // argument of perigee ω
  double nu_rad = 0.0;    // true anomaly ν at the epoch
};

// Issue 13: how the orbit is propagated during a run. Two-body (the paper's figures) or the
// secular model of sim/secular_orbit.hpp (Sun, Moon, J2, triaxiality with station keeping).
enum class OrbitModel { kTwoBody, kSecular };

struct OrbitParams {
  std::string epoch_utc;       // ISO 8601, e.g. "2000-03-21T00:00:00Z"
  double epoch_unix_s = 0.0;   // the same instant, seconds since 1970-01-01T00:00:00Z
  // In the mean equator and equinox of the epoch (the simulator's inertial frame, whatever
  // frame the scenario gave: `given_frame`, converted by sim/earth_orientation at load).
  OrbitElements elements;
  InertialFrame given_frame = InertialFrame::kMeanOfDate;  // orbit.frame
  EarthOrientationParams eop;                              // orbit.dut1_s, orbit.xp/yp_arcsec
  // The orbital slot (east longitude); NaN: none given (no slot check). A scenario whose
  // mean longitude at the epoch is more than 0.05° from it is refused (scenario loader).
  double slot_lon_rad = std::numeric_limits<double>::quiet_NaN();
  OrbitModel model = OrbitModel::kTwoBody;  // issue 13: orbit.model
  // Target longitude offset is implicit: the target is the sub-satellite point of the
  // equatorial (i = 0) station the satellite is kept at.
};

// Issue 13: the truth orbit's offset from `orbit` (which is the ground's starting knowledge).
struct OrbitOffset {
  double i_rad = 0.0, raan_rad = 0.0, a_m = 0.0;
  double u_rad = 0.0;  // along the orbit (argument of latitude, applied to ν)
  bool any() const { return i_rad != 0.0 || raan_rad != 0.0 || a_m != 0.0 || u_rad != 0.0; }
};

enum class MagneticModel { kConstantPitchField, kTiltedDipole };

struct EnvironmentParams {
  MagneticModel magnetic_model = MagneticModel::kConstantPitchField;
  double field_Bz_T = 0.0;  // Eq. 16: B ≈ Bz b3
  double dipole_tilt_rad = 0.0;  // only for kTiltedDipole
  bool gravity_gradient = false;
  bool solar_pressure = false;
  double solar_torque_Nm = 0.0;  // amplitude of a body-fixed-sun SRP torque model
};

struct SensorParams {
  double earth_sensor_noise_var_rad2 = 0.0;  // roll and pitch telemetry noise variance
  double wheel_noise_var_Nms2 = 0.0;         // wheel momentum telemetry noise variance
  double telemetry_period_s = 2.0;
};

struct InitialState {
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  // Body-rate deviations from the rate of the orbit frame, rad/s.
  double wx_rad_s = 0.0, wy_rad_s = 0.0, wz_rad_s = 0.0;
  double h_Nms = 0.0;
  double pivot_rad = 0.0;
};

struct EstimatorParams {
  bool enabled = true;
  // State [ψ, φ, θ, ωx, ωy, ωz, h]; SI (rad, rad/s, N·m·s).
  std::array<double, 7> P0_diag{};
  std::array<double, 7> Q_diag{};  // per telemetry step (discrete)
  std::array<double, 3> R_diag{};  // measurements [θ, φ, h]
  std::array<double, 7> x0{};      // initial estimate
};

enum class FeedbackSource { kEstimate, kTruth };

// How the onboard processor holds an uplinked pitch reference between updates: kStep as
// uplinked (zero-order hold, the paper's); kRamp advances it at the uplinked rate,
// θ_ref(t) = θ_k + θ̇_k (t − t_k) (issue 10: the solver then sees no 20-s steps).
enum class PitchProfile { kStep, kRamp };

struct PitchControlParams {
  bool enabled = true;          // ground updates of the pitch reference (Eq. 20–21)
  PitchProfile profile = PitchProfile::kStep;  // control.pitch.profile = "step" | "ramp"
  double Kp_Nm_rad = 0.0;       // onboard loop, Eq. 19
  double Kd_s = 0.0;
  double update_s = 20.0;       // ground reference update interval
};

// kPairs: the ground loop sends pulse pairs every interval_s (Eqs. 30/37). kContinuous: every
// update_s it sends one pivot-rate pulse that moves the pivot onto the ideal profile
// γ*(t + update_s) (control/pivot_feed_forward.hpp): a feed-forward, no roll feedback.
enum class PivotMode { kPairs, kContinuous };

struct PivotControlParams {
  bool enabled = true;
  PivotMode mode = PivotMode::kPairs;
  double update_s = 60.0;       // kContinuous: one rate pulse per update
  double interval_s = 1800.0;   // one pulse pair every half hour
  double first_s = 0.0;         // time of the first pair after the run start
  double tau_s = 10.0;          // pulse duration τ
  // Aim each pair at the roll reference this far ahead (and at the predicted natural
  // roll drift over the same lead). 0 reproduces the paper's Eq. 30/37 exactly.
  double lead_s = 0.0;
};

// kPaper: the polarity follows the yaw error alone (Eq. 32). kMomentum: it follows the
// projection of the momentum-direction error (roll channel φ̂ + γ − ψ̇_ref/ω0 and yaw channel
// ψ_ref − ψ̂) on the torque direction, which is what the torque can actually reduce.
enum class TorquerLaw { kPaper, kMomentum };

struct TorquerControlParams {
  bool enabled = true;
  TorquerLaw law = TorquerLaw::kMomentum;
  double update_s = 16.0;
  double threshold_rad = 0.0;
  double delay_s = 0.0;         // t_d; 0 means "half the nutation period"
};

struct ControlParams {
  FeedbackSource feedback = FeedbackSource::kEstimate;
  double uplink_delay_s = 0.0;
  PitchControlParams pitch;
  PivotControlParams pivot;
  TorquerControlParams torquer;
};

// CVODE tolerances. The defaults keep the integration error (≈ 1e-9 relative per step,
// 1e-12 rad/s on rates: < 1e-7 rad of attitude per day) three orders below the
// Earth-sensor noise; a 4-day run's tracking figures are the same to six digits from
// rtol 1e-8 to 1e-10. Tighter absolute tolerances only make every 20-s pitch-reference
// step fail CVODE's error test. Conservation tests tighten them.
struct IntegratorParams {
  double rtol = 1e-9;
  double atol_angle_rad = 1e-10;
  double atol_rate_rad_s = 1e-12;
  double atol_h_Nms = 1e-8;
};

// Pointing tolerances that procedures check against (the daily plan's acceptance).
struct Tolerances {
  double roll_max_rad = 0.0;
  double pitch_rms_rad = 0.0;
  double yaw_max_rad = 0.0;
  double settle_s = 0.0;  // checks start this long after the run starts
  // Service tolerances (issue 14), checked by the daily plan after settling.
  double eirp_loss_max_dB = 1.0;
  double pol_error_max_rad = 1.0 * 3.14159265358979323846 / 180.0;
};

// ----- Service (issue 14): what the customer on the ground sees. Documented in
// procedures/scenarios/README.md ("Service"); the model is service/service.hpp.
enum class TrackingMode { kFixed, kStep, kProgram };

struct StationParams {
  std::string name;
  double lat_rad = 0.0, lon_rad = 0.0, alt_m = 0.0;  // WGS-84 geodetic
  double antenna_diameter_m = 0.0;
  double frequency_GHz = 0.0;
  TrackingMode tracking = TrackingMode::kFixed;
  double loss_limit_dB = 1.0;       // the link is kept while the pointing loss is below it
  double step_threshold_dB = 0.2;   // step track: re-peak when the loss exceeds this
  double program_step_s = 600.0;    // program track: table interval (linear interpolation)
};

struct ServiceParams {
  bool target_given = false;        // false: the slot's sub-satellite point (Eqs. 5–7)
  double target_lat_rad = 0.0, target_lon_rad = 0.0;
  double peak_eirp_dBW = 50.0;
  double beamwidth_3dB_rad = 3.0 * 3.14159265358979323846 / 180.0;
  double pol_angle_rad = 0.0;       // linear polarization at the target, from local north
  std::vector<StationParams> stations;
};

// An operator limit set by the scenario (`limits = { yaw_err = { yellow = 0.3, red = 0.5 } }`),
// in the limit's own unit (deg, N·m·s, s; control/limits.hpp has the names and defaults).
// nullopt: the default; NaN: that level switched off.
struct LimitSetting {
  std::string name;
  std::optional<double> yellow, red;
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source_path;   // the file it came from, for messages
  std::uint64_t seed = 1;
  double default_duration_s = 86400.0;
  SpacecraftParams spacecraft;
  OrbitParams orbit;
  OrbitOffset truth_orbit;  // issue 13: truth = orbit + truth_orbit
  EnvironmentParams environment;
  SensorParams sensors;
  InitialState initial;
  EstimatorParams estimator;
  ControlParams control;
  IntegratorParams integrator;
  Tolerances tolerances;
  ServiceParams service;
  std::vector<LimitSetting> limits;
  std::vector<FaultSpec> faults;  // issue 11: scheduled faults (truth only; sim/faults.hpp)
  std::string fail_on;  // issue 28: what fails a run besides the checks (control::ParseFailOn)
};

}  // namespace tiltops::sim
