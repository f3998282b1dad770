#include "console/service_view.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "console/panel_view.hpp"
#include "console/view_model.hpp"  // FormatClock

namespace tiltops::console {
namespace {

// A line of styled pieces, drawn left to right and clipped at the panel's edge.
struct Piece {
  std::string text;
  Style style = Style::kNormal;
};
using Line = std::vector<Piece>;

std::string Km(double v) { return std::isfinite(v) ? fmt::format("{:.1f} km", v) : "off Earth"; }
std::string Db(double v) { return std::isfinite(v) ? fmt::format("{:.3f} dB", v) : "—"; }
std::string Deg(double v, const Glyphs& g) {
  return std::isfinite(v) ? fmt::format("{:+.3f}{}", v, g.utf8 ? "°" : " deg") : "—";
}
std::string Target(const ServicePanelModel& m, const Glyphs& g) {
  const char* d = g.utf8 ? "°" : " deg ";
  if (!m.target_given) return fmt::format("sub-satellite point {:.2f}{}E", m.target_lon_deg, d);
  return fmt::format("{:.2f}{}{} {:.2f}{}{}", std::abs(m.target_lat_deg), d, m.target_lat_deg >= 0 ? "N" : "S",
                     std::abs(m.target_lon_deg), d, m.target_lon_deg >= 0 ? "E" : "W");
}

void DrawLine(Canvas& canvas, int x, int y, int right, const Line& line) {
  for (const Piece& p : line) {
    if (x >= right) return;
    x += canvas.Put(x, y, Clip(p.text, right - x), p.style, right - x);
  }
}

Line StationLine(const ServiceStationRow& s, int name_w, bool wide, const Glyphs& g) {
  const Style loss_style = s.loss_dB > s.loss_limit_dB ? Style::kAlarm : Style::kNormal;
  const std::string mark = s.link ? (g.utf8 ? "✓" : "ok") : (g.utf8 ? "✗" : "X");
  const Style mark_style = s.link ? Style::kGood : Style::kAlarm;
  if (wide) {
    return {{Fit(s.name, name_w, g.utf8) + " ", Style::kBold},
            {fmt::format("{:<8}", s.tracking), Style::kDim},
            {fmt::format("{:.1f} m  az {:6.2f} el {:5.2f}  ", s.diameter_m, s.az_deg, s.el_deg), Style::kNormal},
            {fmt::format("loss {:5.2f} dB", s.loss_dB), loss_style},
            {fmt::format(" / {:.1f}  ", s.loss_limit_dB), Style::kDim},
            {s.link ? "link" : "LOST", mark_style}};
  }
  return {{Fit(s.name, name_w, g.utf8) + " ", Style::kBold},
          {fmt::format("{:<7} ", s.tracking), Style::kDim},
          {fmt::format("{:6.2f} {:5.2f} ", s.az_deg, s.el_deg), Style::kNormal},
          {fmt::format("{:5.2f}", s.loss_dB), loss_style},
          {" " + mark, mark_style}};
}

std::vector<Line> ColumnLines(const ServicePanelModel& m, int width, const Glyphs& g) {
  std::vector<Line> out;
  out.push_back({{"target ", Style::kDim}, {Target(m, g), Style::kNormal}});
  if (!m.have_frame) {
    out.push_back({{"no telemetry yet", Style::kDim}});
    return out;
  }
  constexpr int kLabel = 6, kValue = 12;
  if (m.show_truth) {
    out.push_back({{std::string(kLabel, ' ') + fmt::format("{:>{}}", "est", kValue), Style::kDim},
                   {fmt::format("{:>{}}", "truth", kValue), Style::kTruth}});
  }
  const auto row = [&](const char* label, const std::string& est, control::AlarmLevel level, const std::string& truth) {
    Line l = {{fmt::format("{:<{}}", label, kLabel), Style::kBold},
              {fmt::format("{:>{}}", est, kValue), LevelStyle(level)}};
    if (m.show_truth) l.push_back({fmt::format("{:>{}}", truth, kValue), Style::kTruth});
    out.push_back(std::move(l));
  };
  row("beam", Km(m.est.beam_error_km), m.beam_limit.level, Km(m.truth.beam_error_km));
  row("EIRP", Db(m.est.eirp_loss_dB), m.eirp_limit.level, Db(m.truth.eirp_loss_dB));
  row("pol", Deg(m.est.pol_error_deg, g), m.pol_limit.level, Deg(m.truth.pol_error_deg, g));
  out.push_back({{fmt::format("  loss {:.3f} dB  XPD {:.1f} dB", m.est.pol_loss_dB, m.est.xpd_dB), Style::kDim}});
  if (m.show_truth) {
    out.push_back({{fmt::format("  truth {:.3f} dB  XPD {:.1f} dB", m.truth.pol_loss_dB, m.truth.xpd_dB), Style::kTruth}});
  }
  Line links = {{"links ", Style::kBold},
                {fmt::format("{}/{}", m.links_kept, m.stations.size()),
                 m.links_kept < static_cast<int>(m.stations.size()) ? Style::kWarn : Style::kGood}};
  if (!m.watched) links.push_back({"  limits from " + FormatClock(m.settle_s), Style::kDim});
  out.push_back(std::move(links));
  if (m.stations.empty()) return out;
  const int name_w = std::max(6, width - 1 - 29 - 1);
  out.push_back({{fmt::format("{:<{}} {:<7} {:>6} {:>5} {:>5}", "station", name_w, "mode", g.utf8 ? "az°" : "az",
                              g.utf8 ? "el°" : "el", "dB"),
                  Style::kDim}});
  for (const ServiceStationRow& s : m.stations) out.push_back(StationLine(s, name_w, false, g));
  return out;
}

std::vector<Line> WideLines(const ServicePanelModel& m, int width, const Glyphs& g) {
  std::vector<Line> out;
  if (!m.have_frame) {
    out.push_back({{"no telemetry yet; target " + Target(m, g), Style::kDim}});
    return out;
  }
  const auto beam = [&](const ServiceBeamValues& v, bool truth) {
    const auto st = [&](control::AlarmLevel level) { return truth ? Style::kTruth : LevelStyle(level); };
    Line l;
    if (truth) l.push_back({"truth  ", Style::kTruth});
    l.push_back({"beam ", Style::kBold});
    l.push_back({Km(v.beam_error_km), st(m.beam_limit.level)});
    l.push_back({"  EIRP ", Style::kBold});
    l.push_back({Db(v.eirp_loss_dB), st(m.eirp_limit.level)});
    l.push_back({"  pol ", Style::kBold});
    l.push_back({Deg(v.pol_error_deg, g), st(m.pol_limit.level)});
    l.push_back({fmt::format(" ({:.3f} dB, XPD {:.1f} dB)", v.pol_loss_dB, v.xpd_dB), truth ? Style::kTruth : Style::kDim});
    return l;
  };
  Line first = beam(m.est, false);
  first.push_back({"  links ", Style::kBold});
  first.push_back({fmt::format("{}/{}", m.links_kept, m.stations.size()),
                   m.links_kept < static_cast<int>(m.stations.size()) ? Style::kWarn : Style::kGood});
  int used = 1;
  for (const Piece& p : first) used += Columns(p.text);
  const std::string target = "  target " + Target(m, g);
  if (used + Columns(target) <= width) first.push_back({target, Style::kDim});  // when it fits
  out.push_back(std::move(first));
  if (m.show_truth) out.push_back(beam(m.truth, true));
  int name_w = 7;
  for (const ServiceStationRow& s : m.stations) name_w = std::max(name_w, Columns(s.name));
  for (const ServiceStationRow& s : m.stations) out.push_back(StationLine(s, name_w, true, g));
  return out;
}

}  // namespace

void DrawService(Canvas& canvas, const Rect& r, const ServicePanelModel& m, bool focused, const Glyphs& g,
                 const std::string& tabs, double stale_age_s) {
  if (r.empty()) return;
  const bool stale = stale_age_s > 0.0 && m.have_frame;
  std::string extra = m.show_truth ? "TRUTH (instructor)" : "from the estimate";
  if (stale) extra = "telemetry " + FormatAge(stale_age_s) + " old?";
  DrawPanelTitle(canvas, r, tabs.empty() ? "Service" : tabs, focused, g, extra,
                 stale ? Style::kCaution : m.show_truth ? Style::kTruth : Style::kDim);
  const bool wide = r.w >= 70;
  std::vector<Line> lines = wide ? WideLines(m, r.w, g) : ColumnLines(m, r.w, g);
  if (stale) {  // older than its frame: every value dim (the title says how old)
    for (Line& l : lines) {
      for (Piece& p : l) {
        if (p.style != Style::kBold) p.style = Style::kDim;
      }
    }
  }
  for (size_t i = 0; i < lines.size() && r.y + 1 + static_cast<int>(i) < r.bottom(); ++i) {
    DrawLine(canvas, r.x + 1, r.y + 1 + static_cast<int>(i), r.right(), lines[i]);
  }
}

std::string ServiceRecordText(const ServicePanelModel& m) {
  std::string s;
  const auto beam = [&s](const char* who, const ServiceBeamValues& v) {
    s += fmt::format("{}: beam error {:.3f} km (boresight at {:.4f} N {:.4f} E, target {:.4f} deg off axis)\n", who,
                     v.beam_error_km, v.beam_lat_deg, v.beam_lon_deg, v.off_axis_deg);
    s += fmt::format("{}: EIRP loss {:.4f} dB; polarization error {:+.4f} deg, mismatch loss {:.4f} dB, XPD {:.1f} dB\n",
                     who, v.eirp_loss_dB, v.pol_error_deg, v.pol_loss_dB, v.xpd_dB);
  };
  const auto limit = [](const ServiceLimitState& l, const char* unit) {
    return fmt::format("yellow {} red {} {}", std::isnan(l.yellow) ? "off" : fmt::format("{:.3f}", l.yellow),
                       std::isnan(l.red) ? "off" : fmt::format("{:.3f}", l.red), unit);
  };
  s += fmt::format("target {:.4f} N {:.4f} E ({}); beam {:.1f} dBW peak, {:.2f} deg 3-dB (ITU-R S.672); linear "
                   "polarization {:.2f} deg from north\n",
                   m.target_lat_deg, m.target_lon_deg, m.target_given ? "given" : "the slot's sub-satellite point",
                   m.peak_eirp_dBW, m.beamwidth_deg, m.pol_angle_deg);
  s += fmt::format("limits (watched from {}): beam_err {}; eirp_loss {}; pol_err {}\n", FormatClock(m.settle_s),
                   limit(m.beam_limit, "km"), limit(m.eirp_limit, "dB"), limit(m.pol_limit, "deg"));
  if (!m.have_frame) return s + "no telemetry yet\n";
  beam("estimate", m.est);
  if (m.show_truth) beam("truth", m.truth);
  for (const ServiceStationRow& st : m.stations) {
    s += fmt::format("{}: {} tracking, {:.2f} m at {:.2f} GHz (3-dB beam {:.3f} deg): az {:.4f} el {:.4f} deg, "
                     "range {:.1f} km; pointing error {:.4f} deg, loss {:.4f} dB (limit {:.2f}): {}\n",
                     st.name, st.tracking, st.diameter_m, st.frequency_GHz, st.beamwidth_deg, st.az_deg, st.el_deg,
                     st.range_km, st.pointing_error_deg, st.loss_dB, st.loss_limit_dB,
                     st.link ? "link kept" : "LINK LOST");
  }
  return s;
}

}  // namespace tiltops::console
