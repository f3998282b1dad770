// telemetry.csv formatted and written beside the session (issue 10). The session hands over
// each recorded frame as numbers; they are turned into text and written in batches, on a
// second thread where the machine has a second core and inline otherwise. The file is the
// same either way, byte for byte: the same rows in the same order, in whole rows only
// (persistence/row_file.hpp), so a `kill -9` still leaves whole rows.
//
// What the session sees: Append copies a row and returns; Flush returns when everything
// appended is on disk; a write failure (the disk full) is kept and reported by failed() /
// error() at the next Append after the writer saw it, and by Flush.
#pragma once

#include <atomic>
#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

#include "persistence/batch_worker.hpp"
#include "persistence/row_file.hpp"

namespace tiltops::persistence {

class TelemetryWriter {
 public:
  // `decimals`: one per column, 0–9 (as WriteFixed). `threaded`: format on a thread of its
  // own; by default where std::thread::hardware_concurrency() says there are two cores.
  TelemetryWriter(RowFile file, std::vector<int> decimals, bool threaded);
  static bool SecondCoreFree();
  ~TelemetryWriter();  // writes what is left and joins the thread
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  // Text before the rows (the header): whole lines.
  void AppendText(std::string text);
  // One row of columns() values.
  void AppendRow(const double* values);
  // Everything appended is written (or failed) when this returns.
  void Flush();

  size_t columns() const { return decimals_.size(); }
  bool threaded() const { return worker_.threaded(); }
  bool failed() const { return failed_.load(std::memory_order_acquire); }
  std::string error() const;

 private:
  struct Batch {
    std::string text;            // written first
    std::vector<double> values;  // rows × columns
    bool flush = false;          // Flush the file after it
  };
  // A batch is one wake-up of the writer (a futex call when it sleeps): 512 rows make them
  // rare (≈ 340 for 4 days of 2-s frames). The session waits beyond kMaxQueued batches: with
  // the one being written and the one being filled, at most 5 × 242 kB in flight (59 columns).
  static constexpr size_t kBatchRows = 512;
  static constexpr size_t kMaxQueued = 3;

  void Submit(bool flush);
  void Write(Batch& batch);  // on the worker (or inline)

  RowFile file_;  // touched by the worker only, once it runs
  std::vector<int> decimals_;
  Batch current_;
  size_t current_rows_ = 0;

  mutable std::mutex mu_;  // error_
  std::string error_;
  std::atomic<bool> failed_{false};
  BatchWorker<Batch> worker_;  // last: its thread uses the rest
};

}  // namespace tiltops::persistence
