#include "persistence/recorder.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "control/session.hpp"
#include "sim/units.hpp"

namespace tiltops::persistence {

using namespace control;  // the session's types, which this room writes down
namespace {

// CSV-quoted s appended to out (CsvQuote is this into a new string).
void AppendCsv(std::string& out, std::string_view s) {
  if (s.find_first_of(",\"\n") == std::string_view::npos) {
    out.append(s);
    return;
  }
  out += '"';
  for (char c : s) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  out += '"';
}

// One commands.csv row appended to out: built in place, it costs a third of what joining
// twenty-one temporary strings did (the run's commands are written at its end).
void AppendCommandRow(std::string& out, const Command& c) {
  const bool pivot_rate = c.kind == CommandKind::kPivotPair;
  const bool angle = c.kind == CommandKind::kPitchReference || c.kind == CommandKind::kPitchBias ||
                     c.kind == CommandKind::kPivotStep;
  const double scale = (pivot_rate || angle) ? kRadToDeg : 1.0;
  char id[24];
  out.append(id, std::to_chars(id, id + sizeof id, c.id).ptr);
  out += ',';
  out.append(ToString(c.kind));
  out += ',';
  out.append(ToString(c.source));
  out += ',';
  AppendCsv(out, c.origin);
  out += ',';
  out.append(ToString(c.state));
  for (double t : {c.t_created, c.t_tag, c.t_armed, c.t_sent, c.t_executed, c.t_closed}) {
    out += ',';
    AppendFixed(out, t, 3);
  }
  out += ',';
  out.append(pivot_rate ? "deg/s" : angle ? "deg" : "polarity");
  out += ',';
  AppendFixed(out, c.planned * scale, 7);
  out += ',';
  AppendFixed(out, c.final_value * scale, 7);
  out += ',';
  out += c.closed_loop ? '1' : '0';
  out += ',';
  AppendFixed(out, c.tau, 3);
  out += ',';
  AppendFixed(out, c.gap, 3);
  out += ',';
  AppendCsv(out, DescribeArgs(c));
  out += ',';
  AppendCsv(out, c.why);
  out += ',';
  AppendCsv(out, c.reason);
  out += '\n';
}

}  // namespace

char* WriteFixed(char* out, double v, int decimals) {
  static constexpr double kPow10[] = {1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  if (!std::isfinite(v)) {
    const char* text = std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    while (*text != '\0') *out++ = *text++;
    return out;
  }
  const double scaled = v * kPow10[decimals];
  if (std::abs(scaled) > 9e15) {  // too large for fixed point: general format
    return std::to_chars(out, out + 32, v).ptr;
  }
  // Round half away from zero, as llround does.
  const long long q = static_cast<long long>(scaled < 0 ? scaled - 0.5 : scaled + 0.5);
  // Digits right to left (two at a time) into a small buffer, then one fixed-size copy: at
  // most 19 characters (|q| <= 9e15 is 16 digits, the point, a sign, a leading 0), and the
  // caller's room is 48, so the copy's tail is scratch that the next value overwrites.
  constexpr size_t kCopy = 24;
  char buf[2 * kCopy];
  char* const end = buf + kCopy;
  std::memset(end, 0, kCopy);  // what the copy reads past the digits
  char* p = end;
  const bool negative = q < 0;
  unsigned long long u = negative ? static_cast<unsigned long long>(-q) : static_cast<unsigned long long>(q);
  int k = 0;
  for (; k + 2 <= decimals; k += 2) {
    const unsigned d = static_cast<unsigned>(u % 100);
    u /= 100;
    *--p = kPairs[2 * d + 1];
    *--p = kPairs[2 * d];
  }
  if (k < decimals) {
    *--p = static_cast<char>('0' + u % 10);
    u /= 10;
  }
  if (decimals > 0) *--p = '.';
  while (u >= 100) {
    const unsigned d = static_cast<unsigned>(u % 100);
    u /= 100;
    *--p = kPairs[2 * d + 1];
    *--p = kPairs[2 * d];
  }
  if (u >= 10) {
    *--p = kPairs[2 * u + 1];
    *--p = kPairs[2 * u];
  } else {
    *--p = static_cast<char>('0' + u);
  }
  if (negative) *--p = '-';
  const size_t n = static_cast<size_t>(end - p);
  std::memcpy(out, p, kCopy);  // a constant size: a few moves, no call
  return out + n;
}

void AppendFixed(std::string& out, double v, int decimals) {
  char buf[48];
  out.append(buf, WriteFixed(buf, v, decimals));
}

std::string CsvQuote(const std::string& s) {
  std::string q;
  AppendCsv(q, s);
  return q;
}

std::string JsonQuote(const std::string& s) {
  std::string q = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': q += "\\\""; break;
      case '\\': q += "\\\\"; break;
      case '\n': q += "\\n"; break;
      case '\t': q += "\\t"; break;
      default:
        if (c < 0x20) {
          q += fmt::format("\\u{:04x}", c);
        } else {
          q += static_cast<char>(c);
        }
    }
  }
  return q + "\"";
}

namespace {

constexpr char kCommandsHeader[] =
    "id,kind,source,origin,state,t_created_s,t_tag_s,t_armed_s,t_sent_s,t_executed_s,t_closed_s,"
    "unit,planned,final,closed_loop,tau_s,gap_s,args,why,reason\n";
constexpr size_t kTelemetryFlushBytes = 1 << 20;
constexpr size_t kEventsFlushBytes = 1 << 16;

}  // namespace

Recorder::Recorder(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw std::invalid_argument("cannot create output folder " + dir + ": " + (ec ? ec.message() : "not a folder"));
  }
  telemetry_file_ = RowFile(dir + "/telemetry.csv", kTelemetryFlushBytes);
  events_ = RowFile(dir + "/events.csv", kEventsFlushBytes);
  operator_ = RowFile(dir + "/operator.txt", 0);
  events_.Append("seq,t_s,kind,source,command_id,text\n");
  events_.Flush();
  operator_.Append("# tiltops operator inputs: simulated time (s since the run start) and the line as typed.\n"
                   "# Replay: tiltops run PROCEDURE --scenario S --seed N --operator operator.txt\n");
  // commands.csv exists from the start: retired commands' rows as they retire, the others
  // at Finish.
  commands_ = RowFile(dir + "/commands.csv", kEventsFlushBytes);
  commands_.Append(kCommandsHeader);
  commands_.Flush();
  CheckFiles();
}

Recorder::~Recorder() = default;

void Recorder::CheckFiles() {
  if (!error_.empty()) return;
  if (telemetry_ && telemetry_->failed()) {
    error_ = telemetry_->error();
    return;
  }
  for (const RowFile* f : {&telemetry_file_, &events_, &operator_, &commands_}) {
    if (f->failed()) {
      error_ = f->error();
      return;
    }
  }
}

void Recorder::SetExtraColumns(std::vector<std::string> names) {
  if (!header_written_) extra_columns_ = std::move(names);
}

// The header waits for the first frame, so that the service columns (issue 14) set after
// construction are in it.
void Recorder::WriteHeaderOnce() {
  if (header_written_) return;
  header_written_ = true;
  std::string header;
  for (int i = 0; i < kChannelCount; ++i) {
    if (i > 0) header += ',';
    header += InfoOf(static_cast<Channel>(i)).name;
  }
  for (const std::string& name : extra_columns_) header += ',' + name;
  header += '\n';
  std::vector<int> decimals;
  for (int i = 0; i < kChannelCount; ++i) decimals.push_back(InfoOf(static_cast<Channel>(i)).decimals);
  decimals.insert(decimals.end(), extra_columns_.size(), 4);
  row_.assign(decimals.size(), 0.0);
  telemetry_ = std::make_unique<TelemetryWriter>(std::move(telemetry_file_), std::move(decimals), threaded_writer_);
  telemetry_->AppendText(std::move(header));
  telemetry_->Flush();
  CheckFiles();
}

bool Recorder::WantsFrame(double t) {
  if (telemetry_every_s_ <= 0.0) return true;
  if (t < next_frame_t_) return false;
  next_frame_t_ = (std::floor(t / telemetry_every_s_) + 1.0) * telemetry_every_s_;
  return true;
}

void Recorder::WriteFrame(const FrameRecord& r, const std::vector<double>& extra) {
  WriteHeaderOnce();
  std::copy(r.begin(), r.end(), row_.begin());
  // Issue 14: the per-station columns; a frame replayed from history has no values (nan).
  for (size_t i = 0; i < extra_columns_.size(); ++i) {
    row_[kChannelCount + i] = i < extra.size() ? extra[i] : std::numeric_limits<double>::quiet_NaN();
  }
  telemetry_->AppendRow(row_.data());
  if (telemetry_->failed()) CheckFiles();
}

void Recorder::WriteEvent(const Event& e) {
  char t[48];
  char* t_end = std::to_chars(t, t + sizeof t, e.t_s, std::chars_format::fixed, 3).ptr;  // as %.3f
  std::string row = std::to_string(e.seq) + ',';
  row.append(t, static_cast<size_t>(t_end - t));
  row += ',';
  row += ToString(e.kind);
  row += ',' + CsvQuote(e.source) + ',' + std::to_string(e.command_id) + ',' + CsvQuote(e.text) + '\n';
  events_.Append(row);
  if (e.kind != EventKind::kCommand) events_.Flush();
  if (events_.failed()) CheckFiles();
}

void Recorder::WriteOperatorInput(double t, const std::string& line) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, t, std::chars_format::general, 17);
  (void)ec;
  std::string row(buf, end);
  row += ' ';
  // One line a record: a newline inside would split it.
  for (char c : line) row += c == '\n' ? ' ' : c;
  row += '\n';
  operator_.Append(row);
  operator_.Flush();
  if (operator_.failed()) CheckFiles();
}

void Recorder::Flush() {
  WriteHeaderOnce();
  telemetry_->Flush();
  events_.Flush();
  operator_.Flush();
  CheckFiles();
}

void Recorder::WriteCommand(const Command& c) {
  std::string row;
  AppendCommandRow(row, c);
  commands_.Append(row);
  if (commands_.failed()) CheckFiles();
}

void Recorder::Finish(const Session& session, const std::string& summary_json) {
  Flush();
  std::string tail;
  tail.reserve(session.queue().retained().size() * 96);  // a row is ≈ 80 characters
  for (const Command& c : session.queue().retained()) AppendCommandRow(tail, c);
  commands_.WriteTail(tail);
  CheckFiles();
  if (std::string e = WriteWholeFile(dir_ + "/summary.json", summary_json); !e.empty() && error_.empty()) error_ = e;
  if (!error_.empty()) throw std::runtime_error(error_);
}

}  // namespace tiltops::persistence
