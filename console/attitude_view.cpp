#include "console/attitude_view.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "console/panel_view.hpp"

namespace tiltops::console {
namespace {

enum class Column { kMeas, kEst, kRef, kErr, kSigma, kTruth, kTruthErr };

}  // namespace

std::string PivotGauge(double value, double limit, int width, const Glyphs& g) {
  if (width < 5 || !(limit > 0.0)) return {};
  const int inner = width - 2;
  std::string s = g.left_end;
  const int center = inner / 2;
  const int pos = std::isfinite(value)
                      ? std::clamp(static_cast<int>(std::lround((value / limit + 1.0) * 0.5 * (inner - 1))), 0, inner - 1)
                      : -1;
  for (int i = 0; i < inner; ++i) {
    if (i == pos) {
      s += g.marker;
    } else if (i == center) {
      s += g.center;
    } else if (pos >= 0 && ((i > center && i < pos) || (i < center && i > pos))) {
      s += g.gauge;
    } else {
      s += g.gauge_empty;
    }
  }
  s += g.right_end;
  return s;
}

void DrawAttitude(Canvas& canvas, const Rect& r, const AttitudeModel& m, const Glyphs& g) {
  if (r.empty()) return;
  // The title says what the values are: the truth, stale (a telemetry gap), or not yet
  // watched by their limits (the first settle_s of a run).
  std::string extra = m.show_truth ? "TRUTH (instructor)" : "";
  Style extra_style = Style::kTruth;
  if (m.have_frame && m.stale) {
    extra = "telemetry " + FormatAge(m.frame_age_s) + " old?" + (extra.empty() ? "" : " " + extra);
    extra_style = Style::kCaution;
  } else if (!m.limits_watched) {
    extra += std::string(extra.empty() ? "" : " ") + "limits from " + FormatClock(m.limits_from_s);
    if (!m.show_truth) extra_style = Style::kWarn;
  }
  DrawPanelTitle(canvas, r, std::string("Attitude (") + (g.utf8 ? "°" : "deg") + ")", false, g, extra, extra_style);
  if (r.h < 2) return;
  // Columns by priority, shown in their natural order.
  std::vector<Column> priority = {Column::kEst, Column::kRef, Column::kErr, Column::kMeas};
  if (m.show_truth) {
    priority.push_back(Column::kTruth);
    priority.push_back(Column::kTruthErr);
  }
  priority.push_back(Column::kSigma);
  constexpr int kLabel = 6, kCol = 9;
  const size_t fit = static_cast<size_t>(std::max(0, (r.w - kLabel) / kCol));
  std::vector<Column> cols(priority.begin(), priority.begin() + static_cast<long>(std::min(fit, priority.size())));
  std::sort(cols.begin(), cols.end());

  auto label = [&](Column c) -> std::string {
    switch (c) {
      case Column::kMeas: return "meas";
      case Column::kEst: return "est";
      case Column::kRef: return "ref";
      case Column::kErr: return "est-ref";
      case Column::kSigma: return std::string("1") + g.sigma;
      case Column::kTruth: return "truth";
      case Column::kTruthErr: return "true err";
    }
    return {};
  };
  int y = r.y + 1;
  {
    int x = r.x + kLabel;
    for (Column c : cols) {
      const std::string t = label(c);
      const Style st = (c == Column::kTruth || c == Column::kTruthErr) ? Style::kTruth : Style::kDim;
      canvas.Put(x + kCol - 1 - Columns(t), y, t, st);
      x += kCol;
    }
  }
  const std::string dash = g.utf8 ? "—" : "-";
  for (size_t i = 0; i < 3 && y + 1 < r.bottom(); ++i) {
    ++y;
    const AttitudeRow& row = m.rows[i];
    const bool yaw = i == 2;
    canvas.Put(r.x, y, yaw ? "YAW" : row.axis, Style::kBold);
    int x = r.x + kLabel;
    for (Column c : cols) {
      double v = kNoValue;
      int dec = 4;
      Style st = Style::kNormal;
      switch (c) {
        case Column::kMeas: v = row.meas; break;
        case Column::kEst: v = row.est; st = Style::kEst; break;
        case Column::kRef: v = row.ref; st = Style::kRef; break;
        case Column::kErr: v = row.err; st = LevelStyle(row.err_level); break;
        case Column::kSigma: v = row.sigma; dec = 4; st = Style::kDim; break;
        case Column::kTruth: v = row.truth; st = Style::kTruth; break;
        case Column::kTruthErr: v = row.truth_err; st = Style::kTruth; break;
      }
      std::string t = !m.have_frame ? "" : std::isnan(v) ? dash : c == Column::kSigma ? fmt::format("{:.4f}", v) : FormatSigned(v, dec);
      if (m.have_frame && m.stale && !std::isnan(v)) {  // older than its frame: dim and "?"
        t += "?";
        if (c != Column::kTruth && c != Column::kTruthErr) st = Style::kDim;
      }
      canvas.Put(x + kCol - 1 - Columns(t), y, t, st);
      x += kCol;
    }
  }
  // Wheel momentum.
  if (++y < r.bottom()) {
    int x = r.x;
    x += canvas.Put(x, y, "wheel", Style::kBold) + 1;
    std::string t = m.have_frame ? fmt::format("h {:.3f} {}", m.h_meas, g.nms) : "h " + dash;
    if (m.have_frame && !std::isnan(m.h_est)) t += fmt::format("  est {:.3f} {}{:.3f}", m.h_est, g.pm, m.h_sigma);
    if (m.have_frame && m.stale) t += "?";
    x += canvas.Put(x, y, t, m.stale ? Style::kDim : LevelStyle(m.wheel_level), r.right() - x);
    const std::string range = fmt::format("  [{:.1f}, {:.1f}]", m.h_min, m.h_max);
    if (r.right() - x >= Columns(range)) x += canvas.Put(x, y, range, Style::kDim);
    if (m.show_truth && !std::isnan(m.h_truth)) canvas.Put(x, y, fmt::format("  truth {:.3f}", m.h_truth), Style::kTruth, r.right() - x);
  }
  // Pivot angle against its limits.
  if (++y < r.bottom()) {
    int x = r.x;
    x += canvas.Put(x, y, "pivot", Style::kBold) + 1;
    const std::string v =
        m.have_frame ? FormatSigned(m.pivot_deg, 3) + (m.stale ? "?" : g.utf8 ? "°" : "") : dash;
    x += canvas.Put(x, y, Fit(v, 7, g.utf8), m.stale ? Style::kDim : LevelStyle(m.pivot_level)) + 1;
    std::string tail = fmt::format(" {}{:.1f}", g.pm, m.pivot_max_deg);
    if (m.have_frame && std::abs(m.pivot_projected_deg - m.pivot_deg) > 5e-4) {
      tail += " " + std::string(g.arrow) + FormatSigned(m.pivot_projected_deg, 3);
    }
    if (m.pivot_held) tail += " HELD";
    const int gauge_w = std::clamp(r.right() - x - Columns(tail), 0, 25);
    if (gauge_w >= 5) {
      x += canvas.Put(x, y, PivotGauge(m.pivot_deg, m.pivot_max_deg, gauge_w, g),
                      LevelStyle(m.pivot_level, Style::kRef));
    }
    canvas.Put(x, y, tail, m.pivot_held ? Style::kAlarm : Style::kDim, r.right() - x);
  }
  // Torquer polarity, mode and duty.
  if (++y < r.bottom()) {
    int x = r.x;
    x += canvas.Put(x, y, "torq", Style::kBold) + 2;
    std::string t = fmt::format("{:+d} ", m.torquer_polarity);
    x += canvas.Put(x, y, t, m.torquer_polarity != 0 ? Style::kWarn : Style::kNormal);
    t = std::string(m.torquer_auto ? "auto" : "MANUAL") + (m.torquer_auto ? " (" + m.torquer_law + ")" : "");
    x += canvas.Put(x, y, t, m.torquer_auto ? Style::kNormal : Style::kOperator, r.right() - x);
    if (!std::isnan(m.torquer_duty)) {
      x += canvas.Put(x, y, fmt::format("  duty {:.0f}% / {}", 100.0 * m.torquer_duty, WindowName(m.duty_window_s)),
                      Style::kDim, r.right() - x);
    }
    if (m.torquer_held) canvas.Put(x, y, " HELD", Style::kAlarm, r.right() - x);
  }
  // Estimator health.
  // Estimator health: DIVERGING? while the NIS now is beyond its limit (not while an old
  // alarm waits for its acknowledgement); blank, it says why.
  if (++y < r.bottom() && (!std::isnan(m.nis_mean) || !m.ekf_note.empty())) {
    int x = r.x;
    x += canvas.Put(x, y, "EKF", Style::kBold) + 3;
    if (!std::isnan(m.nis_mean)) {
      const bool diverging = m.nis_level != control::AlarmLevel::kNone;
      canvas.Put(x, y, fmt::format("NIS {:.1f} (60 s mean, expect 3){}", m.nis_mean, diverging ? "  DIVERGING?" : ""),
                 LevelStyle(m.nis_level, Style::kDim), r.right() - x);
    } else {
      canvas.Put(x, y, m.ekf_note, Style::kWarn, r.right() - x);
    }
  }
}

}  // namespace tiltops::console
