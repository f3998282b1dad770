// Service geometry and the per-frame monitor (equations in service/service.hpp).
#include "service/service.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "service/service_lookahead.hpp"
#include "sim/earth.hpp"
#include "sim/units.hpp"

namespace tiltops::service {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kXpdCap_dB = 99.0;
constexpr double kLightSpeed_m_s = 299792458.0;

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Eigen::Vector3d GeodeticNorth(double lat, double lon) {
  return {-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat)};
}

// The ideal body frame (columns x, y, z in ECEF): −x from `sat` to `target`, z in the plane of
// x and the Earth's axis: the geometric reference of control/reference.hpp.
Eigen::Matrix3d PointingFrame(const Eigen::Vector3d& sat, const Eigen::Vector3d& target) {
  const Eigen::Vector3d x = -(target - sat).normalized();
  const Eigen::Vector3d pole = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z = (pole - pole.dot(x) * x).normalized();
  Eigen::Matrix3d m;
  m.col(0) = x;
  m.col(1) = z.cross(x);
  m.col(2) = z;
  return m;
}

// Polarization reference at the target for a wave travelling along k: the target's north
// projected on the wave front (v) and h = k × v.
void WaveFrontAxes(const Eigen::Vector3d& north, const Eigen::Vector3d& k, Eigen::Vector3d& v, Eigen::Vector3d& h) {
  v = (north - north.dot(k) * k).normalized();
  h = k.cross(v);
}

double Round(double v, double scale) { return std::isfinite(v) ? std::round(v * scale) / scale : v; }

// Haversine with cos(lat2) given: the target's is fixed, so the monitor computes it once.
double GreatCircle(double lat1, double lon1, double lat2, double lon2, double cos_lat2) {
  const double s_lat = std::sin(0.5 * (lat2 - lat1)), s_lon = std::sin(0.5 * (lon2 - lon1));
  const double h = s_lat * s_lat + std::cos(lat1) * cos_lat2 * s_lon * s_lon;
  return 2.0 * kMeanEarthRadius_m * std::asin(std::min(1.0, std::sqrt(h)));
}

// The first side lobe below the peak, (20 log(D/λ) + 7.7) − (2 + 15 log(D/λ)) dB (S.465/S.580).
double FirstSidelobeDb(double diameter_m, double frequency_GHz) {
  const double lambda = kLightSpeed_m_s / (frequency_GHz * 1e9);
  const double d_over_lambda = diameter_m / lambda;
  return (20.0 * std::log10(d_over_lambda) + 7.7) - (2.0 + 15.0 * std::log10(d_over_lambda));
}

}  // namespace

double GreatCircleDistanceM(double lat1, double lon1, double lat2, double lon2) {
  return GreatCircle(lat1, lon1, lat2, lon2, std::cos(lat2));
}

std::optional<Eigen::Vector3d> EllipsoidIntercept(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  const double a = sim::kWgs84A_m, b = sim::kWgs84A_m * (1.0 - sim::kWgs84F);
  const Eigen::Vector3d o(origin.x() / a, origin.y() / a, origin.z() / b);
  const Eigen::Vector3d d(dir.x() / a, dir.y() / a, dir.z() / b);
  const double A = d.squaredNorm(), B = 2.0 * o.dot(d), C = o.squaredNorm() - 1.0;
  const double disc = B * B - 4.0 * A * C;
  if (disc < 0.0) return std::nullopt;
  const double s = (-B - std::sqrt(disc)) / (2.0 * A);  // the near side
  if (s < 0.0) return std::nullopt;
  return origin + s * dir;
}

Eigen::Matrix3d BodyAxesInEci(const sim::CartesianState& s, const sim::Attitude321& a) {
  return sim::OrbitFrame(s) * sim::DcmFromEuler(a).transpose();
}

double S672LossDb(double psi, double theta3dB) {
  const double psi0 = 0.5 * theta3dB;
  const double q = psi / psi0;
  if (q <= 2.58) return 3.0 * q * q;
  if (q <= 6.32) return 20.0;
  return 20.0 + 25.0 * std::log10(q / 6.32);
}

double DishBeamwidthRad(double diameter_m, double frequency_GHz) {
  const double lambda = kLightSpeed_m_s / (frequency_GHz * 1e9);
  return rad(70.0 * lambda / diameter_m);
}

double DishPointingLossDb(double error_rad, double diameter_m, double frequency_GHz) {
  const double first_sidelobe_dB = FirstSidelobeDb(diameter_m, frequency_GHz);
  const double q = error_rad / DishBeamwidthRad(diameter_m, frequency_GHz);
  return std::min(12.0 * q * q, first_sidelobe_dB);
}

ServiceModel::ServiceModel(const sim::Scenario& sc) : params_(sc.service), ephemeris_(sc.orbit) {
  slot_lon_ = std::isfinite(sc.orbit.slot_lon_rad) ? sc.orbit.slot_lon_rad : ephemeris_.MeanLongitudeRad(0.0);
  target_lat_ = params_.target_given ? params_.target_lat_rad : 0.0;
  target_lon_ = params_.target_given ? params_.target_lon_rad : slot_lon_;
  target_ecef_ = sim::GeodeticToEcef(target_lat_, target_lon_, 0.0);
  const double a = sc.orbit.elements.a_m;
  slot_ecef_ = Eigen::Vector3d(a * std::cos(slot_lon_), a * std::sin(slot_lon_), 0.0);
  // The body-fixed polarization vector that the ideal satellite delivers at angle α.
  const Eigen::Matrix3d ideal = PointingFrame(slot_ecef_, target_ecef_);
  const Eigen::Vector3d k = (target_ecef_ - slot_ecef_).normalized();
  Eigen::Vector3d v, h;
  WaveFrontAxes(GeodeticNorth(target_lat_, target_lon_), k, v, h);
  const Eigen::Vector3d p = std::cos(params_.pol_angle_rad) * v + std::sin(params_.pol_angle_rad) * h;
  pol_body_ = ideal.transpose() * p;
  target_north_ = GeodeticNorth(target_lat_, target_lon_);
  cos_target_lat_ = std::cos(target_lat_);
}

BeamSample ServiceModel::Beam(double t_s, const sim::CartesianState& s_eci, const sim::Attitude321& attitude) const {
  return Beam(Geometry(t_s, s_eci), attitude);
}

BeamGeometry ServiceModel::Geometry(double t_s, const sim::CartesianState& s_eci) const {
  BeamGeometry g;
  g.eci_to_ecef = ephemeris_.ItrsFromInertial(t_s);
  g.orbit_eci = sim::OrbitFrame(s_eci);
  g.sat_ecef = g.eci_to_ecef * s_eci.r_m;
  g.k = (target_ecef_ - g.sat_ecef).normalized();
  WaveFrontAxes(target_north_, g.k, g.v, g.h);
  return g;
}

BeamSample ServiceModel::Beam(const BeamGeometry& g, const sim::Attitude321& attitude) const {
  const Eigen::Matrix3d body_eci = g.orbit_eci * sim::DcmFromEuler(attitude).transpose();  // BodyAxesInEci
  const Eigen::Matrix3d B = g.eci_to_ecef * body_eci;
  const Eigen::Vector3d bore = -B.col(0);
  BeamSample out;
  if (const auto hit = EllipsoidIntercept(g.sat_ecef, bore)) {
    double lat = 0, lon = 0;
    sim::SurfaceLatLon(*hit, lat, lon);
    out.lat_deg = deg(lat);
    out.lon_deg = deg(lon);
    out.beam_error_km = GreatCircle(lat, lon, target_lat_, target_lon_, cos_target_lat_) / 1e3;
  } else {
    out.lat_deg = out.lon_deg = out.beam_error_km = kNaN;
  }
  const Eigen::Vector3d& k = g.k;
  const double psi = AngleBetween(bore, k);
  out.off_axis_deg = deg(psi);
  out.eirp_loss_dB = S672LossDb(psi, params_.beamwidth_3dB_rad);

  const Eigen::Vector3d p = B * pol_body_;
  const Eigen::Vector3d p_t = p - p.dot(k) * k;
  const double delta = std::remainder(std::atan2(p_t.dot(g.h), p_t.dot(g.v)) - params_.pol_angle_rad, kPi);
  out.pol_error_deg = deg(delta);
  out.pol_loss_dB = -20.0 * std::log10(std::abs(std::cos(delta)));
  const double t = std::abs(std::tan(delta));
  out.xpd_dB = t > 0.0 ? std::min(kXpdCap_dB, -20.0 * std::log10(t)) : kXpdCap_dB;
  return out;
}

// ----- The monitor.

void ServiceMonitor::Stat::Add(double v) {
  if (!std::isfinite(v)) return;
  if (n == 0) min = max = v;
  min = std::min(min, v);
  max = std::max(max, v);
  max_abs = std::max(max_abs, std::abs(v));
  sum2 += v * v;
  ++n;
}

nlohmann::json ServiceMonitor::Stat::Json() const {
  if (n == 0) return nullptr;
  return {{"rms", Round(std::sqrt(sum2 / static_cast<double>(n)), 1e6)},
          {"max_abs", Round(max_abs, 1e6)},
          {"min", Round(min, 1e6)},
          {"max", Round(max, 1e6)}};
}

ServiceMonitor::ServiceMonitor(const sim::Scenario& sc) : model_(sc), settle_s_(sc.tolerances.settle_s) {
  const size_t n = sc.service.stations.size();
  stations_.resize(n);
  step_pointing_.assign(n, Eigen::Vector3d::Zero());
  repeaks_.assign(n, 0);
  program_nodes_.assign(n, ProgramNodes{});
  all_.stations.resize(n);
  settled_.stations.resize(n);
  station_geometry_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const sim::StationParams& st = sc.service.stations[i];
    StationGeometry& g = station_geometry_[i];
    g.frame = sim::MakeTopocentricFrame(st.lat_rad, st.lon_rad, st.alt_m);
    g.fixed_pointing = (model_.slot_ecef() - g.frame.origin_ecef).normalized();
    g.beamwidth_rad = DishBeamwidthRad(st.antenna_diameter_m, st.frequency_GHz);
    g.first_sidelobe_dB = FirstSidelobeDb(st.antenna_diameter_m, st.frequency_GHz);
  }
}

ServiceMonitor::~ServiceMonitor() = default;

void ServiceMonitor::StartLookahead(double frame_dt_s) {
  if (frame_dt_s > 0.0) lookahead_dt_s_ = frame_dt_s;  // the thread starts at the first Update
}

long ServiceMonitor::lookahead_served() const { return lookahead_ ? lookahead_->served() : 0; }

double ServiceMonitor::StationGeometry::LossDb(double error_rad) const {
  const double q = error_rad / beamwidth_rad;  // as DishPointingLossDb, with its constants kept
  return std::min(12.0 * q * q, first_sidelobe_dB);
}

Eigen::Vector3d ServiceMonitor::ProgramPointing(size_t i, const sim::StationParams& st, double t_s,
                                                std::vector<ProgramNodes>& program_nodes) const {
  const double step = st.program_step_s;
  const double t0 = std::floor(t_s / step) * step;
  const sim::TopocentricFrame& enu = station_geometry_[i].frame;
  const auto look = [&](double t) { return sim::LookAngles(enu, model_.ephemeris().EcefAt(t)); };
  ProgramNodes& nodes = program_nodes[i];
  if (nodes.t0 != t0) {
    nodes.a = nodes.t0 >= 0.0 && nodes.t0 + step == t0 ? nodes.b : look(t0);
    nodes.b = look(t0 + step);
    nodes.t0 = t0;
  }
  const sim::AzElRange& a = nodes.a;
  const sim::AzElRange& b = nodes.b;
  const double f = (t_s - t0) / step;
  const double az = a.az_rad + f * std::remainder(b.az_rad - a.az_rad, 2.0 * kPi);
  const double el = a.el_rad + f * (b.el_rad - a.el_rad);
  // DirectionFromAzEl with the station's axes kept.
  return std::cos(el) * (std::sin(az) * enu.east + std::cos(az) * enu.north) + std::sin(el) * enu.up;
}

void ServiceMonitor::Update(double t_s, const sim::Attitude321& truth, const sim::Attitude321& estimate) {
  if (!lookahead_ && lookahead_dt_s_ > 0.0) {
    // The worker has its own program-track cache: what it computes is a function of t alone.
    lookahead_ = std::make_unique<ServiceLookahead>(
        lookahead_dt_s_, t_s,
        [this, nodes = std::vector<ProgramNodes>(station_geometry_.size())](double t, TimeGeometry& out) mutable {
          TimeGeometryAt(t, model_.ephemeris().EciAt(t), out, nodes);
        });
  }
  if (lookahead_) {
    if (const TimeGeometry* g = lookahead_->Get(t_s)) return UpdateWith(t_s, *g, truth, estimate);
  }
  Update(t_s, model_.ephemeris().EciAt(t_s), truth, estimate);
}

void ServiceMonitor::Update(double t_s, const sim::CartesianState& s_eci, const sim::Attitude321& truth,
                            const sim::Attitude321& estimate) {
  TimeGeometryAt(t_s, s_eci, inline_geometry_, program_nodes_);
  UpdateWith(t_s, inline_geometry_, truth, estimate);
}

void ServiceMonitor::TimeGeometryAt(double t_s, const sim::CartesianState& s_eci, TimeGeometry& out,
                                    std::vector<ProgramNodes>& nodes) const {
  out.beam = model_.Geometry(t_s, s_eci);
  const Eigen::Vector3d& sat = out.beam.sat_ecef;
  const auto& list = model_.params().stations;
  out.stations.resize(list.size());
  for (size_t i = 0; i < list.size(); ++i) {
    const StationGeometry& geo = station_geometry_[i];
    StationLook& s = out.stations[i];
    s.look = sim::LookAngles(geo.frame, sat);
    s.u = (sat - geo.frame.origin_ecef).normalized();
    switch (list[i].tracking) {
      case sim::TrackingMode::kFixed: s.pointing = geo.fixed_pointing; break;
      case sim::TrackingMode::kProgram: s.pointing = ProgramPointing(i, list[i], t_s, nodes); break;
      case sim::TrackingMode::kStep: break;  // follows the signal: UpdateWith
    }
    if (list[i].tracking != sim::TrackingMode::kStep) s.sample = SampleOf(list[i], geo, s.look, s.u, s.pointing);
  }
}

StationSample ServiceMonitor::SampleOf(const sim::StationParams& st, const StationGeometry& geo,
                                       const sim::AzElRange& look, const Eigen::Vector3d& u,
                                       const Eigen::Vector3d& pointing) {
  StationSample out;
  out.az_deg = deg(look.az_rad);
  out.el_deg = deg(look.el_rad);
  out.range_km = look.range_m / 1e3;
  const double err = AngleBetween(pointing, u);
  out.pointing_error_deg = deg(err);
  out.loss_dB = geo.LossDb(err);
  out.link = out.loss_dB <= st.loss_limit_dB && look.el_rad > 0.0;
  return out;
}

void ServiceMonitor::UpdateWith(double t_s, const TimeGeometry& tg, const sim::Attitude321& truth,
                                const sim::Attitude321& estimate) {
  truth_ = model_.Beam(tg.beam, truth);
  estimate_ = model_.Beam(tg.beam, estimate);
  const auto& list = model_.params().stations;
  for (size_t i = 0; i < list.size(); ++i) {
    const sim::StationParams& st = list[i];
    const StationLook& sl = tg.stations[i];
    if (st.tracking != sim::TrackingMode::kStep) {
      stations_[i] = sl.sample;  // TimeGeometryAt's
      continue;
    }
    const StationGeometry& geo = station_geometry_[i];
    const Eigen::Vector3d& u = sl.u;
    Eigen::Vector3d& p = step_pointing_[i];
    if (p.isZero() || geo.LossDb(AngleBetween(p, u)) > st.step_threshold_dB) {
      if (!p.isZero()) ++repeaks_[i];
      p = u;  // the ACU steps onto the signal peak
    }
    stations_[i] = SampleOf(st, geo, sl.look, u, p);
  }
  AddTo(all_, truth_, estimate_, stations_);
  if (t_s >= settle_s_) {
    if (window_start_s_ < 0.0) window_start_s_ = t_s;
    AddTo(settled_, truth_, estimate_, stations_);
  }
}

void ServiceMonitor::AddTo(Window& w, const BeamSample& t, const BeamSample& e, const std::vector<StationSample>& st) {
  w.beam_t.Add(t.beam_error_km);
  w.eirp_t.Add(t.eirp_loss_dB);
  w.pol_t.Add(t.pol_error_deg);
  w.xpd_t.Add(t.xpd_dB);
  w.beam_e.Add(e.beam_error_km);
  w.eirp_e.Add(e.eirp_loss_dB);
  w.pol_e.Add(e.pol_error_deg);
  for (size_t i = 0; i < st.size(); ++i) {
    StationStats& s = w.stations[i];
    s.az.Add(st[i].az_deg);
    s.el.Add(st[i].el_deg);
    s.loss.Add(st[i].loss_dB);
    s.pointing_error.Add(st[i].pointing_error_deg);
    if (st[i].link) ++s.link_frames;
  }
}

std::vector<std::string> ServiceMonitor::Columns() const {
  std::vector<std::string> c = {"beam_lat_deg", "beam_lon_deg", "pol_loss_dB", "xpd_dB",  // truth
                                "pol_loss_est_dB", "xpd_est_dB"};                         // estimate
  for (const sim::StationParams& st : model_.params().stations) {
    for (const char* suffix : {"_az_deg", "_el_deg", "_range_km", "_loss_dB", "_link"}) c.push_back(st.name + suffix);
  }
  return c;
}

void ServiceMonitor::ValuesInto(std::vector<double>& v) const {
  v.clear();
  v.insert(v.end(), {truth_.lat_deg, truth_.lon_deg, truth_.pol_loss_dB, truth_.xpd_dB, estimate_.pol_loss_dB,
                     estimate_.xpd_dB});
  for (const StationSample& s : stations_) {
    v.insert(v.end(), {s.az_deg, s.el_deg, s.range_km, s.loss_dB, s.link ? 1.0 : 0.0});
  }
}

nlohmann::json ServiceMonitor::WindowJson(const Window& w) const {
  nlohmann::json j;
  j["frames"] = w.eirp_t.n;
  j["truth"] = {{"beam_error_km", w.beam_t.Json()}, {"eirp_loss_dB", w.eirp_t.Json()},
                {"pol_error_deg", w.pol_t.Json()}, {"xpd_dB", w.xpd_t.Json()}};
  j["estimate"] = {{"beam_error_km", w.beam_e.Json()}, {"eirp_loss_dB", w.eirp_e.Json()},
                   {"pol_error_deg", w.pol_e.Json()}};
  nlohmann::json stations = nlohmann::json::object();
  const auto& list = model_.params().stations;
  for (size_t i = 0; i < list.size(); ++i) {
    const StationStats& s = w.stations[i];
    const sim::StationParams& st = list[i];
    const char* mode = st.tracking == sim::TrackingMode::kFixed ? "fixed"
                       : st.tracking == sim::TrackingMode::kStep ? "step"
                                                                 : "program";
    stations[st.name] = {
        {"tracking", mode},
        {"antenna_diameter_m", st.antenna_diameter_m},
        {"frequency_GHz", st.frequency_GHz},
        {"beamwidth_3dB_deg", Round(deg(DishBeamwidthRad(st.antenna_diameter_m, st.frequency_GHz)), 1e6)},
        {"az_deg", s.az.Json()},
        {"el_deg", s.el.Json()},
        {"pointing_error_deg", s.pointing_error.Json()},
        {"loss_dB", s.loss.Json()},
        {"loss_limit_dB", st.loss_limit_dB},
        {"link_kept_fraction", s.loss.n > 0 ? Round(static_cast<double>(s.link_frames) / static_cast<double>(s.loss.n), 1e6) : 0.0},
        {"repeaks", repeaks_[i]},
    };
  }
  j["stations"] = stations;
  return j;
}

nlohmann::json ServiceMonitor::Summary() const {
  const bool settled = settled_.eirp_t.n > 0;
  nlohmann::json j = WindowJson(settled ? settled_ : all_);
  j["window_start_s"] = settled ? Round(window_start_s_, 1e3) : 0.0;
  j["target"] = {{"lat_deg", Round(deg(model_.target_lat_rad()), 1e6)},
                 {"lon_deg", Round(deg(model_.target_lon_rad()), 1e6)},
                 {"given", model_.params().target_given}};
  j["slot_lon_deg"] = Round(deg(model_.slot_lon_rad()), 1e6);
  j["beam"] = {{"peak_eirp_dBW", model_.params().peak_eirp_dBW},
               {"beamwidth_3dB_deg", Round(deg(model_.params().beamwidth_3dB_rad), 1e6)}};
  j["polarization_angle_deg"] = Round(deg(model_.params().pol_angle_rad), 1e6);
  return j;
}

}  // namespace tiltops::service
