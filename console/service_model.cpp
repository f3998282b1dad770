#include "console/service_model.hpp"

#include <cmath>

#include "service/service.hpp"
#include "sim/units.hpp"

namespace tiltops::console {
namespace {

ServiceBeamValues From(const service::BeamSample& b) {
  ServiceBeamValues v;
  v.beam_error_km = b.beam_error_km;
  v.eirp_loss_dB = b.eirp_loss_dB;
  v.pol_error_deg = b.pol_error_deg;
  v.pol_loss_dB = b.pol_loss_dB;
  v.xpd_dB = b.xpd_dB;
  v.off_axis_deg = b.off_axis_deg;
  v.beam_lat_deg = b.lat_deg;
  v.beam_lon_deg = b.lon_deg;
  return v;
}

const char* TrackingName(sim::TrackingMode m) {
  switch (m) {
    case sim::TrackingMode::kFixed: return "fixed";
    case sim::TrackingMode::kStep: return "step";
    case sim::TrackingMode::kProgram: return "program";
  }
  return "?";
}

ServiceLimitState LimitState(const control::Session& s, control::LimitId id) {
  ServiceLimitState out;
  out.yellow = s.limits().at(id).yellow;
  out.red = s.limits().at(id).red;
  const std::string_view key = control::LimitDefinitions()[static_cast<size_t>(id)].alarm_key;
  for (const control::Alarm& a : s.alarms()) {
    if (a.key != key || (!a.active && a.acknowledged)) continue;
    if (static_cast<int>(a.level) > static_cast<int>(out.level)) out.level = a.level;
  }
  return out;
}

}  // namespace

ServicePanelModel BuildServicePanel(const control::Session& s, bool show_truth) {
  ServicePanelModel m;
  const service::ServiceMonitor& mon = s.service();
  const service::ServiceModel& model = mon.model();
  const sim::ServiceParams& p = model.params();
  m.show_truth = show_truth;
  m.settle_s = s.limits().settle_s();
  m.watched = s.time() >= m.settle_s;
  m.target_given = p.target_given;
  m.target_lat_deg = deg(model.target_lat_rad());
  m.target_lon_deg = std::remainder(deg(model.target_lon_rad()), 360.0);
  m.peak_eirp_dBW = p.peak_eirp_dBW;
  m.beamwidth_deg = deg(p.beamwidth_3dB_rad);
  m.pol_angle_deg = deg(p.pol_angle_rad);
  m.beam_limit = LimitState(s, control::kLimBeamErr);
  m.eirp_limit = LimitState(s, control::kLimEirpLoss);
  m.pol_limit = LimitState(s, control::kLimPolErr);
  m.have_frame = s.latest() != nullptr;
  for (size_t i = 0; i < p.stations.size(); ++i) {
    const sim::StationParams& st = p.stations[i];
    ServiceStationRow row;
    row.name = st.name;
    row.tracking = TrackingName(st.tracking);
    row.diameter_m = st.antenna_diameter_m;
    row.frequency_GHz = st.frequency_GHz;
    row.beamwidth_deg = deg(service::DishBeamwidthRad(st.antenna_diameter_m, st.frequency_GHz));
    row.loss_limit_dB = st.loss_limit_dB;
    if (m.have_frame && i < mon.stations().size()) {
      const service::StationSample& x = mon.stations()[i];
      row.az_deg = x.az_deg;
      row.el_deg = x.el_deg;
      row.range_km = x.range_km;
      row.pointing_error_deg = x.pointing_error_deg;
      row.loss_dB = x.loss_dB;
      row.link = x.link;
      m.links_kept += x.link ? 1 : 0;
    }
    m.stations.push_back(std::move(row));
  }
  if (!m.have_frame) return m;
  m.est = From(mon.estimate());
  if (show_truth) m.truth = From(mon.truth());
  return m;
}

}  // namespace tiltops::console
