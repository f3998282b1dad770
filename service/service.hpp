// Service: what the customer on the ground sees of the attitude (issue 14).
//   Beam: boresight = −x body. Its intercept with the WGS-84 ellipsoid vs the target gives
//   beam_error_km (great circle, mean Earth radius 6371.0088 km); the off-axis angle ψ of the
//   target gives the EIRP loss by ITU-R S.672 (single-feed circular beam, LS = −20 dB):
//     ψ ≤ 2.58 ψ0:          3 (ψ/ψ0)² = 12 (ψ/θ3dB)² dB      (ψ0 = θ3dB/2, the main lobe)
//     2.58 ψ0 < ψ ≤ 6.32 ψ0: 20 dB                              (the first side-lobe plateau)
//     ψ > 6.32 ψ0:          20 + 25 log10(ψ/(6.32 ψ0)) dB       (S.672's far side-lobe envelope;
//                            the 0-dBi floor is not modelled, a target there has no service).
//   Polarization (linear): a body-fixed vector p_b chosen so that the ideal satellite (on the
//   equator at the slot, boresight on the target, z in the plane of the boresight and the
//   Earth's axis) delivers angle α from the target's local north projected on the wave
//   front. pol_error = the angle at the target between the received plane and that one,
//   mod 180°: yaw about the boresight plus the geometric rotation of the inclined orbit.
//   Mismatch loss −20 log10|cos Δ| dB, cross-polar discrimination −20 log10|tan Δ| dB.
//   Stations: θ3dB = 70 λ/D; pointing loss 12 (Δ/θ3dB)² dB, the main lobe of ITU-R S.465 /
//   S.580 (G = Gmax − 2.5e-3 (D Δ/λ)², = 12.25 (Δ/θ3dB)² with that θ3dB), capped at the
//   first side lobe Gmax − G1 = (20 log(D/λ) + 7.7) − (2 + 15 log(D/λ)) dB beyond it.
//   fixed: pointed once at the slot (equator, slot longitude, radius a); step: re-peaked on
//   the satellite whenever the loss exceeds step_threshold_dB; program: follows a predicted
//   az/el table at program_step_s, linearly interpolated (what an ACU does with it).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "sim/attitude321.hpp"
#include "sim/earth.hpp"
#include "sim/ephemeris.hpp"
#include "sim/scenario.hpp"

namespace tiltops::service {

class ServiceLookahead;

inline constexpr double kMeanEarthRadius_m = 6371008.8;

double GreatCircleDistanceM(double lat1_rad, double lon1_rad, double lat2_rad, double lon2_rad);
// Where a ray from `origin` along unit `dir` (ECEF) first meets the WGS-84 ellipsoid.
std::optional<Eigen::Vector3d> EllipsoidIntercept(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir);
// Columns: the body axes in ECI of attitude `a` (3-2-1 from the orbit frame of `s`).
Eigen::Matrix3d BodyAxesInEci(const sim::CartesianState& s, const sim::Attitude321& a);
double S672LossDb(double off_axis_rad, double beamwidth_3dB_rad);
double DishBeamwidthRad(double diameter_m, double frequency_GHz);  // 70 λ/D
double DishPointingLossDb(double error_rad, double diameter_m, double frequency_GHz);

struct BeamSample {
  double beam_error_km = 0.0;  // NaN when the boresight misses the Earth
  double off_axis_deg = 0.0;   // target seen from the boresight
  double eirp_loss_dB = 0.0;
  double pol_error_deg = 0.0;
  double pol_loss_dB = 0.0;
  double xpd_dB = 0.0;         // capped at 99 dB
  double lat_deg = 0.0, lon_deg = 0.0;  // boresight intercept (geodetic)
};

struct StationSample {
  double az_deg = 0.0, el_deg = 0.0, range_km = 0.0;
  double pointing_error_deg = 0.0;
  double loss_dB = 0.0;
  bool link = true;
};

// What does not depend on the attitude at one instant: computed once per frame and shared by
// the truth's and the estimate's beam (the Earth rotation, the orbit frame, the line of sight
// to the target and its wave-front axes).
struct BeamGeometry {
  Eigen::Matrix3d eci_to_ecef = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d orbit_eci = Eigen::Matrix3d::Identity();  // sim::OrbitFrame of the state
  Eigen::Vector3d sat_ecef = Eigen::Vector3d::Zero();
  Eigen::Vector3d k = Eigen::Vector3d::UnitX();  // unit, satellite -> target
  Eigen::Vector3d v = Eigen::Vector3d::UnitY(), h = Eigen::Vector3d::UnitZ();  // wave front at the target
};

// One station's view of the satellite at an instant (what depends on t alone).
struct StationLook {
  sim::AzElRange look{};
  Eigen::Vector3d u = Eigen::Vector3d::UnitZ();         // unit ECEF, station -> satellite
  Eigen::Vector3d pointing = Eigen::Vector3d::UnitZ();  // a fixed or program-track antenna's (unit ECEF)
  // A fixed or program-track antenna's whole sample depends on t alone (not a step-track
  // one's: it follows the signal's history, frame by frame).
  StationSample sample;
};

// What a frame's service needs that depends on the time alone, the orbit being given: the
// beam geometry and every station's look (service/service_lookahead.hpp computes it ahead).
struct TimeGeometry {
  BeamGeometry beam;
  std::vector<StationLook> stations;
};

// The immutable geometry of a scenario's service.
class ServiceModel {
 public:
  explicit ServiceModel(const sim::Scenario& scenario);

  BeamSample Beam(double t_s, const sim::CartesianState& s_eci, const sim::Attitude321& attitude) const;
  BeamGeometry Geometry(double t_s, const sim::CartesianState& s_eci) const;
  // The same sample as Beam(t, s, a) from the frame's geometry.
  BeamSample Beam(const BeamGeometry& g, const sim::Attitude321& attitude) const;
  const sim::Ephemeris& ephemeris() const { return ephemeris_; }
  const sim::ServiceParams& params() const { return params_; }
  double target_lat_rad() const { return target_lat_; }
  double target_lon_rad() const { return target_lon_; }
  double slot_lon_rad() const { return slot_lon_; }
  const Eigen::Vector3d& target_ecef() const { return target_ecef_; }
  // Where a fixed antenna points: the slot on the equator at the orbit's radius.
  const Eigen::Vector3d& slot_ecef() const { return slot_ecef_; }

 private:
  sim::ServiceParams params_;
  sim::Ephemeris ephemeris_;
  double slot_lon_ = 0.0;
  double target_lat_ = 0.0, target_lon_ = 0.0;
  Eigen::Vector3d target_ecef_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d slot_ecef_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d pol_body_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d target_north_ = Eigen::Vector3d::UnitZ();  // geodetic north at the target
  double cos_target_lat_ = 1.0;
};

// Per frame: the beam on the target for the truth (instructor) and the estimate (operator),
// each station's look angles and pointing loss; RMS/max from settle_s on for summary.json.
class ServiceMonitor {
 public:
  explicit ServiceMonitor(const sim::Scenario& scenario);
  ~ServiceMonitor();
  ServiceMonitor(const ServiceMonitor&) = delete;
  ServiceMonitor& operator=(const ServiceMonitor&) = delete;

  void Update(double t_s, const sim::Attitude321& truth, const sim::Attitude321& estimate);
  // The same with the satellite's ECI state given (a secular truth orbit, issue 13): the
  // scenario's two-body ephemeris no longer says where the satellite is.
  void Update(double t_s, const sim::CartesianState& s_eci, const sim::Attitude321& truth, const sim::Attitude321& estimate);
  // Compute the time-only part of Update(t, truth, estimate) ahead on a thread of its own,
  // for frames at multiples of frame_dt_s (service_lookahead.hpp; the numbers do not change).
  void StartLookahead(double frame_dt_s);
  // Frames whose time-only part came from the lookahead, and frames computed inline.
  long lookahead_served() const;

  const BeamSample& truth() const { return truth_; }
  const BeamSample& estimate() const { return estimate_; }
  const std::vector<StationSample>& stations() const { return stations_; }
  const ServiceModel& model() const { return model_; }

  // The telemetry.csv columns after the channels: the truth's beam intercept (beam_lat_deg,
  // beam_lon_deg), pol_loss_dB, xpd_dB, the estimate's pol_loss_est_dB, xpd_est_dB (what the
  // operator's Service panel shows), then per station <name>_az_deg, _el_deg, _range_km,
  // _loss_dB, _link; and their values for the latest frame, in the same order.
  std::vector<std::string> Columns() const;
  // Into `v` (cleared first; the session reuses one buffer a frame).
  void ValuesInto(std::vector<double>& v) const;
  nlohmann::json Summary() const;

 private:
  struct Stat {
    double sum2 = 0.0, max_abs = 0.0, min = 0.0, max = 0.0;
    long n = 0;
    void Add(double v);
    nlohmann::json Json() const;
  };
  struct StationStats {
    Stat az, el, loss, pointing_error;
    long link_frames = 0;
  };
  // One set from the run start, one from settle_s on; Summary reports the second when the
  // run reached it.
  struct Window {
    Stat beam_t, eirp_t, pol_t, xpd_t, beam_e, eirp_e, pol_e;
    std::vector<StationStats> stations;
  };
  static void AddTo(Window& w, const BeamSample& truth, const BeamSample& est,
                    const std::vector<StationSample>& stations);
  nlohmann::json WindowJson(const Window& w) const;
  // The program-track table between its two nodes around t (interpolated in az/el); the
  // nodes of the current table step are remembered per station (a pure function of t).
  struct ProgramNodes {
    double t0 = -1.0;  // the node before t; < 0: none yet
    sim::AzElRange a{}, b{};
  };
  Eigen::Vector3d ProgramPointing(size_t i, const sim::StationParams& st, double t_s,
                                  std::vector<ProgramNodes>& nodes) const;
  // The time-only part of a frame (`nodes`: the program-track cache of whoever computes it).
  void TimeGeometryAt(double t_s, const sim::CartesianState& s_eci, TimeGeometry& out,
                      std::vector<ProgramNodes>& nodes) const;
  void UpdateWith(double t_s, const TimeGeometry& g, const sim::Attitude321& truth, const sim::Attitude321& estimate);
  // A station's fixed geometry, computed once: its ENU frame, where a fixed antenna points,
  // and its dish's beamwidth and side-lobe cap (DishPointingLossDb without the logarithms).
  struct StationGeometry {
    sim::TopocentricFrame frame;
    Eigen::Vector3d fixed_pointing = Eigen::Vector3d::UnitX();  // unit ECEF, toward the slot
    double beamwidth_rad = 1.0, first_sidelobe_dB = 0.0;
    double LossDb(double error_rad) const;
  };
  std::vector<StationGeometry> station_geometry_;
  // A station's sample from its look and where its antenna points.
  static StationSample SampleOf(const sim::StationParams& st, const StationGeometry& geo, const sim::AzElRange& look,
                                const Eigen::Vector3d& u, const Eigen::Vector3d& pointing);

  ServiceModel model_;
  double settle_s_ = 0.0;
  BeamSample truth_, estimate_;
  std::vector<StationSample> stations_;
  std::vector<Eigen::Vector3d> step_pointing_;  // unit ECEF; zero until the first frame
  std::vector<long> repeaks_;
  std::vector<ProgramNodes> program_nodes_;
  Window all_, settled_;
  double window_start_s_ = -1.0;
  TimeGeometry inline_geometry_;  // the frame's, where computed here
  double lookahead_dt_s_ = 0.0;  // > 0: StartLookahead was asked for
  std::unique_ptr<ServiceLookahead> lookahead_;
};

}  // namespace tiltops::service
