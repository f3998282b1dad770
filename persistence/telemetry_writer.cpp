#include "persistence/telemetry_writer.hpp"

#include <utility>

#include "persistence/recorder.hpp"
#include "util/cores.hpp"

namespace tiltops::persistence {

using namespace control;  // the session's types, which this room writes down

bool TelemetryWriter::SecondCoreFree() { return util::SecondCoreFree(); }

TelemetryWriter::TelemetryWriter(RowFile file, std::vector<int> decimals, bool threaded)
    : file_(std::move(file)),
      decimals_(std::move(decimals)),
      worker_("tiltops-tlm", kMaxQueued, [this](Batch& batch) { Write(batch); }, /*keep_written=*/kMaxQueued) {
  current_.values.reserve(kBatchRows * decimals_.size());
  if (threaded) worker_.Start();
}

TelemetryWriter::~TelemetryWriter() {
  Flush();
  worker_.Stop();
}

std::string TelemetryWriter::error() const {
  std::lock_guard<std::mutex> lock(mu_);
  return error_;
}

void TelemetryWriter::AppendText(std::string text) {
  if (current_rows_ > 0) Submit(false);  // a batch writes its text first: keep the order
  current_.text += text;
}

void TelemetryWriter::AppendRow(const double* values) {
  current_.values.insert(current_.values.end(), values, values + decimals_.size());
  if (++current_rows_ == kBatchRows) Submit(false);
}

void TelemetryWriter::Flush() {
  Submit(true);
  worker_.Wait();
}

void TelemetryWriter::Submit(bool flush) {
  Batch batch = std::move(current_);
  batch.flush = flush;
  // The next batch in the buffers of one already written where there is one (batch_worker.hpp).
  if (worker_.TakeWritten(current_)) {
    current_.text.clear();
    current_.values.clear();
    current_.flush = false;
  } else {
    current_ = Batch{};
  }
  current_.values.reserve(kBatchRows * decimals_.size());
  current_rows_ = 0;
  worker_.Submit(std::move(batch));
}

void TelemetryWriter::Write(Batch& batch) {
  if (!batch.text.empty()) file_.Append(batch.text);
  const size_t n = decimals_.size();
  const size_t rows = n == 0 ? 0 : batch.values.size() / n;
  const double* v = batch.values.data();
  for (size_t r = 0; r < rows; ++r, v += n) {
    // At most 48 characters a value (WriteFixed): the row fits what is reserved.
    char* p = file_.Reserve(n * 48 + 2);
    for (size_t i = 0; i < n; ++i) {
      if (i > 0) *p++ = ',';
      p = WriteFixed(p, v[i], decimals_[i]);
    }
    *p++ = '\n';
    file_.Commit(p);
  }
  if (batch.flush) file_.Flush();
  if (file_.failed() && !failed_.load(std::memory_order_relaxed)) {
    std::lock_guard<std::mutex> lock(mu_);
    error_ = file_.error();
    failed_.store(true, std::memory_order_release);
  }
}

}  // namespace tiltops::persistence
