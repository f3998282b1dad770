// What every terminal of one session shares (issue 29), console/view_cache.cpp.
#pragma once

#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "console/view_model.hpp"
#include "control/session.hpp"
#include "control/telemetry_history.hpp"

namespace tiltops::console {

// What every terminal of one session would otherwise compute alike, frame after frame
// (issue 29: eight stations over one session): each event's log row, made once (events do
// not change), the charts (moved on by each frame's samples), the history's rows and, within
// a station host's pass, whole view models. Owned by
// the ConsoleSession, shared by its terminals; Clear() when a new session starts (a rewind).
class ViewCache {
 public:
  // The row of event e (the session's log, seq first_seq... in order).
  const LogRow& LogRowFor(const control::Event& e);
  // The charts of a window (an index into kChartWindows_s), a width in data columns and with
  // truth or without, at the history's newest sample. Each column is a cell of a fixed grid
  // (window / columns seconds from t = 0), so the charts are kept from frame to frame and
  // moved on by the samples since: a frame reads its new samples, not the whole window.
  struct ChartKey {
    int window = 0, columns = 1;
    bool truth = false;
    bool operator==(const ChartKey&) const = default;
  };
  const std::vector<ChartModel>& Charts(const control::Session& session, const ChartKey& key);
  // What Charts keeps of one key (also made afresh where there is no cache).
  struct ChartState {
    ChartKey key;
    long cell_start = 0;     // the grid cell of column 0
    size_t next_sample = 0;  // the history's first sample not yet in the columns
    std::vector<ChartModel> charts;
  };

  // The share of frames with the torquer on among those of the last `window_s` up to the
  // newest (the attitude panel's duty), slid on by each frame's samples.
  double TorquerDuty(const control::TelemetryHistory& hist, double window_s);

  // A whole view model, shared by the terminals that would make the same one, only inside a
  // pass (a station host's round of screens: the session does not change during one). The
  // key is everything BuildViewModel reads besides the session and its procedures (keep it
  // so: BuildViewModel reads no other UiState field).
  struct ModelKey {
    int chart_columns = 0;
    size_t log_rows = 0, history_rows = 0;
    RunMode mode = RunMode::kRunning;
    double warp = 0.0, effective_warp = 0.0, run_to_s = 0.0;
    bool lagging = false, instructor = false, show_truth = false, show_instructor = false;
    int chart_window = 0;
    std::string paused_by;
    void SetView(const UiState& ui);
    bool operator==(const ModelKey& o) const;  // NaN equals NaN (run_to_s unset)
  };
  std::shared_ptr<const ViewModel> Model(const ModelKey& key) const;  // nullptr: none (or no pass)
  // The history's newest `rows` closed commands when `events` were logged (the history
  // changes only when a command closes, which is logged), made once for every terminal.
  const std::vector<HistoryRow>& History(const control::Session& session, size_t events, size_t rows);
  void KeepModel(const ModelKey& key, std::shared_ptr<const ViewModel> model);
  class Pass {
   public:
    explicit Pass(ViewCache& cache) : cache_(cache) { cache_.in_pass_ = true; }
    ~Pass() {
      cache_.in_pass_ = false;
      cache_.models_.clear();
    }
    Pass(const Pass&) = delete;
    Pass& operator=(const Pass&) = delete;

   private:
    ViewCache& cache_;
  };
  void Clear();

 private:
  long first_seq_ = 0;            // seq of rows_.front()
  std::deque<LogRow> rows_;
  std::vector<ChartState> charts_;
  struct DutyState {
    double window_s = 0.0;
    size_t first = 0, next = 0;  // the samples [first, next) are counted
    long on = 0;
  };
  std::vector<DutyState> duty_;
  bool in_pass_ = false;
  std::vector<std::pair<std::pair<size_t, size_t>, std::vector<HistoryRow>>> history_;  // (events, rows)
  std::vector<std::pair<ModelKey, std::shared_ptr<const ViewModel>>> models_;  // this pass's
};

// The charts of st moved on to the session's newest sample (made afresh when st is empty,
// of another session, or the window jumped past them).
void AdvanceCharts(const control::Session& s, ViewCache::ChartState& st);

}  // namespace tiltops::console
