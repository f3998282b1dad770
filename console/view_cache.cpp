// console::ViewCache (view_cache.hpp): what every terminal of a session shares.
#include "console/view_cache.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "sim/units.hpp"

namespace tiltops::console {

using control::Channel;

// The charts' columns are cells of a grid from t = 0 (window / n seconds each); the newest
// sample's cell is the last column once the window is full (before, the charts fill from
// the left). Made afresh, or moved on from what `st` holds by the samples since.
void AdvanceCharts(const control::Session& s, ViewCache::ChartState& st) {
  const ViewCache::ChartKey& key = st.key;
  const double window = kChartWindows_s[static_cast<size_t>(key.window)];
  const int n = std::max(1, key.columns);
  const double cell_s = window / n;
  const control::TelemetryHistory& hist = s.history();
  const double t_last = hist.empty() ? s.time() : hist.latest()[control::kChT];
  const auto cell_of = [cell_s](double t) { return static_cast<long>(std::floor(t / cell_s)); };
  const long cell_start = std::max(0L, cell_of(t_last) - n + 1);
  const long shift = cell_start - st.cell_start;
  const bool fresh = st.charts.empty() || shift < 0 || shift >= n || st.next_sample > hist.size() ||
                     (st.next_sample < hist.size() && !hist.retained(st.next_sample));
  if (fresh) {
    struct SeriesSpec {
      const char* name;
      Channel channel;
      Style style;
    };
    struct ChartSpec {
      const char* title;
      std::vector<SeriesSpec> series;
    };
    std::vector<ChartSpec> specs = {
        {"roll", {{"ref", control::kChRollRef, Style::kRef}, {"est", control::kChRollEst, Style::kEst}}},
        {"yaw", {{"ref", control::kChYawRef, Style::kRef}, {"est", control::kChYawEst, Style::kEst}}},
        {"pivot", {{"pivot", control::kChPivot, Style::kBold}}},
    };
    if (key.truth) {
      specs[0].series.push_back({"truth", control::kChRoll, Style::kTruth});
      specs[1].series.push_back({"truth", control::kChYaw, Style::kTruth});
    }
    st.charts.clear();
    for (const ChartSpec& spec : specs) {
      ChartModel c;
      c.title = spec.title;
      c.unit = "deg";
      if (c.title == "pivot") c.limit = deg(s.scenario().spacecraft.pivot_max_rad);
      for (const SeriesSpec& ss : spec.series) {
        SeriesModel sm;
        sm.name = ss.name;
        sm.style = ss.style;
        sm.channel = ss.channel;
        sm.lo.assign(static_cast<size_t>(n), kNoValue);
        sm.hi.assign(static_cast<size_t>(n), kNoValue);
        c.series.push_back(std::move(sm));
      }
      st.charts.push_back(std::move(c));
    }
    st.next_sample = hist.LowerBound(static_cast<double>(cell_start) * cell_s);
  } else if (shift > 0) {
    // The window moved on by `shift` cells: the oldest columns go, empty ones come.
    for (ChartModel& c : st.charts) {
      for (SeriesModel& sm : c.series) {
        for (std::vector<double>* v : {&sm.lo, &sm.hi}) {
          std::move(v->begin() + shift, v->end(), v->begin());
          std::fill(v->end() - shift, v->end(), kNoValue);
        }
      }
    }
  }
  st.cell_start = cell_start;
  for (ChartModel& c : st.charts) {
    c.t_start = static_cast<double>(cell_start) * cell_s;
    c.t_end = c.t_start + window;
  }
  // Each new sample read once, for every series.
  for (size_t i = st.next_sample; i < hist.size(); ++i) {
    const control::FrameRecord& row = hist[i];
    const long col = cell_of(row[control::kChT]) - cell_start;
    if (col < 0 || col >= n) continue;  // older than the window (a frame at its very start)
    const auto c = static_cast<size_t>(col);
    for (ChartModel& chart : st.charts) {
      for (SeriesModel& sm : chart.series) {
        const double v = row[static_cast<size_t>(sm.channel)];
        if (!std::isfinite(v)) continue;
        if (std::isnan(sm.lo[c]) || v < sm.lo[c]) sm.lo[c] = v;
        if (std::isnan(sm.hi[c]) || v > sm.hi[c]) sm.hi[c] = v;
        sm.last = v;
      }
    }
  }
  st.next_sample = hist.size();
}

const LogRow& ViewCache::LogRowFor(const control::Event& e) {
  // Rows for a contiguous run of seqs; anything else (a new session, rows memory no longer
  // keeps) starts the run again at e.
  if (rows_.empty() || e.seq < first_seq_ || e.seq > first_seq_ + static_cast<long>(rows_.size())) {
    rows_.clear();
    first_seq_ = e.seq;
  }
  const auto at = static_cast<size_t>(e.seq - first_seq_);
  if (at == rows_.size()) {
    rows_.push_back(LogRowOf(e));
    // Memory keeps at most EventLog::kRetained events; the cache as many.
    while (rows_.size() > control::EventLog::kRetained) {
      rows_.pop_front();
      ++first_seq_;
    }
    return rows_.back();
  }
  return rows_[at];
}

const std::vector<ChartModel>& ViewCache::Charts(const control::Session& session, const ChartKey& key) {
  auto at = std::find_if(charts_.begin(), charts_.end(), [&](const ChartState& c) { return c.key == key; });
  if (at == charts_.end()) {
    if (charts_.size() >= 8) charts_.erase(charts_.begin());  // the oldest: a window nobody shows now
    ChartState st;
    st.key = key;
    charts_.push_back(std::move(st));
    at = charts_.end() - 1;
  }
  AdvanceCharts(session, *at);
  return at->charts;
}

double ViewCache::TorquerDuty(const control::TelemetryHistory& hist, double window_s) {
  if (hist.empty()) return 0.0;
  const size_t first = hist.LowerBound(hist.latest()[control::kChT] - window_s);
  auto at = std::find_if(duty_.begin(), duty_.end(), [&](const DutyState& d) { return d.window_s == window_s; });
  if (at == duty_.end()) {
    duty_.push_back({window_s, 0, 0, 0});
    at = duty_.end() - 1;
  }
  DutyState& d = *at;
  const auto on = [&](size_t i) { return hist[i][control::kChTorquer] != 0.0 ? 1L : 0L; };
  // Slid on when what leaves is still there to subtract; counted afresh otherwise.
  bool slide = d.next > 0 && d.first <= first && d.next <= hist.size() && first <= d.next;
  for (size_t i = d.first; slide && i < first; ++i) slide = hist.retained(i);
  if (!slide) {
    d = {window_s, first, first, 0};
  } else {
    for (size_t i = d.first; i < first; ++i) d.on -= on(i);
    d.first = first;
  }
  for (size_t i = d.next; i < hist.size(); ++i) d.on += on(i);
  d.next = hist.size();
  return static_cast<double>(d.on) / static_cast<double>(std::max<size_t>(1, hist.size() - first));
}

void ViewCache::ModelKey::SetView(const UiState& ui) {
  mode = ui.mode;
  warp = ui.warp;
  effective_warp = ui.effective_warp;
  run_to_s = ui.run_to_s;
  lagging = ui.lagging;
  instructor = ui.instructor;
  show_truth = ui.show_truth;
  show_instructor = ui.show_instructor;
  chart_window = ui.chart_window;
  paused_by = ui.paused_by;
}

bool ViewCache::ModelKey::operator==(const ModelKey& o) const {
  const auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  return chart_columns == o.chart_columns && log_rows == o.log_rows && history_rows == o.history_rows &&
         mode == o.mode && same(warp, o.warp) && same(effective_warp, o.effective_warp) && same(run_to_s, o.run_to_s) &&
         lagging == o.lagging && instructor == o.instructor && show_truth == o.show_truth &&
         show_instructor == o.show_instructor && chart_window == o.chart_window && paused_by == o.paused_by;
}

std::shared_ptr<const ViewModel> ViewCache::Model(const ModelKey& key) const {
  if (!in_pass_) return nullptr;
  for (const auto& [k, model] : models_) {
    if (k == key) return model;
  }
  return nullptr;
}

void ViewCache::KeepModel(const ModelKey& key, std::shared_ptr<const ViewModel> model) {
  if (in_pass_) models_.emplace_back(key, std::move(model));
}

const std::vector<HistoryRow>& ViewCache::History(const control::Session& session, size_t events, size_t rows) {
  const std::pair<size_t, size_t> key{events, rows};
  // A new event drops the older events' histories.
  std::erase_if(history_, [&](const auto& h) { return h.first.first != events; });
  for (const auto& [k, made] : history_) {
    if (k == key) return made;
  }
  history_.emplace_back(key, BuildHistoryRows(session, rows));
  return history_.back().second;
}

void ViewCache::Clear() {
  history_.clear();
  duty_.clear();
  rows_.clear();
  first_seq_ = 0;
  charts_.clear();
  models_.clear();
}

}  // namespace tiltops::console
