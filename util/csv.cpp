#include "util/csv.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

#include "util/demand.hpp"

namespace tiltops::util {

void AppendFixed(std::string& out, double v, int decimals) {
  if (!std::isfinite(v)) {
    out += std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    return;
  }
  TILTOPS_DEMAND(decimals >= 0 && decimals <= 17);
  // 309 integer digits at most, a sign, a point and 17 decimals.
  char buf[340];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  TILTOPS_DEMAND(ec == std::errc());
  out.append(buf, ptr);
}

void AppendShortest(std::string& out, double v) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  TILTOPS_DEMAND(ec == std::errc());
  out.append(buf, ptr);
}

void AppendCsvField(std::string& out, std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) {
    out += field;
    return;
  }
  out += '"';
  for (const char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

// ----- Writer.

CsvWriter::CsvWriter(std::string path, std::size_t flush_bytes) : path_(std::move(path)), flush_bytes_(flush_bytes) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path_ + ": cannot create: " + std::strerror(errno));
  pending_.reserve(flush_bytes_ + 4096);
}

CsvWriter::CsvWriter(StandardOutput, std::size_t flush_bytes)
    : path_("standard output"), fd_(STDOUT_FILENO), owns_fd_(false), flush_bytes_(flush_bytes) {
  pending_.reserve(flush_bytes_ + 4096);
}

CsvWriter::~CsvWriter() {
  if (fd_ < 0) return;
  try {
    Flush();
  } catch (const std::exception&) {
    // Destructors do not throw; Close() is where a failure is seen.
  }
  if (owns_fd_) ::close(fd_);
}

void CsvWriter::Separator() {
  if (row_open_) {
    pending_ += ',';
  } else {
    row_open_ = true;
    row_start_ = pending_.size();
  }
}

CsvWriter& CsvWriter::Field(std::string_view text) {
  Separator();
  AppendCsvField(pending_, text);
  return *this;
}

CsvWriter& CsvWriter::Fixed(double v, int decimals) {
  Separator();
  AppendFixed(pending_, v, decimals);
  return *this;
}

CsvWriter& CsvWriter::Shortest(double v) {
  Separator();
  AppendShortest(pending_, v);
  return *this;
}

CsvWriter& CsvWriter::Integer(long long v) {
  Separator();
  char buf[24];
  pending_.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  return *this;
}

void CsvWriter::EndRow() {
  TILTOPS_DEMAND_MSG(row_open_, "CsvWriter::EndRow without a field");
  pending_ += '\n';
  row_open_ = false;
  row_start_ = pending_.size();
  ++rows_;
  if (pending_.size() >= flush_bytes_) Flush();
}

void CsvWriter::WriteRow(std::initializer_list<std::string_view> fields) {
  for (const std::string_view f : fields) Field(f);
  EndRow();
}

void CsvWriter::WriteRow(const std::vector<std::string>& fields) {
  for (const std::string& f : fields) Field(f);
  EndRow();
}

void CsvWriter::WriteAll(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw std::runtime_error(path_ + ": write failed: " + (n < 0 ? std::strerror(errno) : "nothing written"));
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

void CsvWriter::Flush() {
  TILTOPS_DEMAND_MSG(fd_ >= 0, "CsvWriter used after Close");
  const std::size_t whole = row_open_ ? row_start_ : pending_.size();
  if (whole == 0) return;
  // Drop what is handed over even if the write fails, so a failure is reported once.
  const std::string rows = pending_.substr(0, whole);
  pending_.erase(0, whole);
  row_start_ = row_open_ ? 0 : pending_.size();
  WriteAll(rows);
}

void CsvWriter::Close() {
  if (fd_ < 0) return;
  TILTOPS_DEMAND_MSG(!row_open_, "CsvWriter::Close inside a row");
  const int fd = fd_;
  try {
    Flush();
  } catch (...) {
    if (owns_fd_) ::close(fd);
    fd_ = -1;
    throw;
  }
  fd_ = -1;
  if (owns_fd_ && ::close(fd) != 0) throw std::runtime_error(path_ + ": close failed: " + std::strerror(errno));
}

// ----- Reader.

std::vector<std::string> ParseCsvLine(std::string_view line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"' && fields.back().empty()) {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  if (quoted) throw std::invalid_argument("a quoted field has no closing '\"'");
  return fields;
}

std::size_t CsvTable::Column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  throw std::invalid_argument(path + ": no column " + std::string(name));
}

std::vector<double> CsvTable::Numbers(std::string_view name) const {
  const std::size_t c = Column(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string& s = rows[r][c];
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
      // Line numbers count the header as line 1.
      throw std::invalid_argument(fmt::format("{}:{}: column {}: expected a number, got \"{}\"", path, r + 2, name,
                                              s.substr(0, 64)));
    }
    out.push_back(v);
  }
  return out;
}

CsvTable ParseCsv(std::string_view text, const std::string& path) {
  CsvTable t;
  t.path = path;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    // A record ends at a newline outside quotes.
    std::size_t end = pos;
    bool quoted = false;
    for (; end < text.size(); ++end) {
      if (text[end] == '"') quoted = !quoted;
      if (text[end] == '\n' && !quoted) break;
    }
    std::string_view record = text.substr(pos, end - pos);
    const std::size_t first_line = ++line_no;
    for (const char c : record) line_no += c == '\n' ? 1 : 0;
    pos = end + 1;
    if (!record.empty() && record.back() == '\r') record.remove_suffix(1);
    if (record.empty() && t.header.empty()) continue;
    std::vector<std::string> fields;
    try {
      fields = ParseCsvLine(record);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("{}:{}: {}", path, first_line, e.what()));
    }
    if (t.header.empty()) {
      t.header = std::move(fields);
    } else if (fields.size() != t.header.size()) {
      throw std::invalid_argument(
          fmt::format("{}:{}: {} fields, the header has {}", path, first_line, fields.size(), t.header.size()));
    } else {
      t.rows.push_back(std::move(fields));
    }
  }
  return t;
}

CsvTable ReadCsv(const std::string& path, const InputKind& kind) {
  return ParseCsv(ReadInputFile(path, kind), path);  // issue 26
}

}  // namespace tiltops::util
