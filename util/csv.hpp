// The one CSV reader and writer (RFC 4180 quoting; '\n' line ends).
//
// Writer: fields are appended to an in-memory row (numbers in fixed precision through
// std::to_chars: no locale, no printf, shortest exact digits); EndRow() closes the row.
// Only whole rows ever reach the file: the buffer is handed to write(2) at row
// boundaries, so a run killed with SIGKILL leaves a file that ends on a complete row.
// Every write is checked; a failed or short write throws std::runtime_error naming the
// file, and whatever was written before stays readable.
//
// Reader: a header row and rows of fields; numbers are parsed with std::from_chars and
// a bad one is reported as "FILE:LINE: column NAME: ...".
#pragma once

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "util/input_file.hpp"

namespace tiltops::util {

// Appends `v` with `decimals` digits after the point ("-0.125"; "nan", "inf", "-inf" for
// non-finite values). Identical to printf("%.*f") for finite values.
void AppendFixed(std::string& out, double v, int decimals);
// Appends the shortest text that reads back as exactly `v` (std::to_chars).
void AppendShortest(std::string& out, double v);
// Appends `field` quoted when it holds a comma, a quote, CR or LF.
void AppendCsvField(std::string& out, std::string_view field);

class CsvWriter {
 public:
  // Creates (truncates) `path`. Throws std::runtime_error "PATH: cannot create: ..." .
  explicit CsvWriter(std::string path, std::size_t flush_bytes = 1 << 16);
  // Writes to the process's standard output (not closed at the end), named "standard output".
  struct StandardOutput {};
  explicit CsvWriter(StandardOutput, std::size_t flush_bytes = 1 << 16);
  ~CsvWriter();  // flushes; a failure there is not reported (call Close() to see it)
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // One whole row of text fields (a header, for instance).
  void WriteRow(std::initializer_list<std::string_view> fields);
  void WriteRow(const std::vector<std::string>& fields);

  // Field by field: the separator is added before every field but the first of a row.
  CsvWriter& Field(std::string_view text);            // quoted when needed
  CsvWriter& Fixed(double v, int decimals);
  CsvWriter& Shortest(double v);
  CsvWriter& Integer(long long v);
  // Ends the row; flushes whole rows once `flush_bytes` are pending.
  void EndRow();

  // Hands every complete row to the file (a row being built stays in memory).
  void Flush();
  // Flushes and closes; throws std::runtime_error on a failed write or close.
  void Close();

  const std::string& path() const { return path_; }
  long long rows() const { return rows_; }

 private:
  void Separator();
  void WriteAll(std::string_view bytes);

  std::string path_;
  int fd_ = -1;
  bool owns_fd_ = true;
  std::size_t flush_bytes_;
  std::string pending_;       // whole rows not yet written
  std::size_t row_start_ = 0;  // where the row being built begins in pending_
  bool row_open_ = false;
  long long rows_ = 0;
};

struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // each as long as the header

  // Index of column `name`; throws std::invalid_argument "PATH: no column NAME" .
  std::size_t Column(std::string_view name) const;
  // Column `name` as numbers; throws "PATH:LINE: column NAME: expected a number, got ..." .
  std::vector<double> Numbers(std::string_view name) const;
};

// Splits one CSV record (no line end) into fields; throws std::invalid_argument on an
// unclosed quote.
std::vector<std::string> ParseCsvLine(std::string_view line);
// The whole of `text`; `path` names it in messages. Rows with a different number of
// fields than the header are errors ("PATH:LINE: 3 fields, the header has 5").
CsvTable ParseCsv(std::string_view text, const std::string& path);
// Reads the file through ReadInputFile (issue 26: a regular file within the kind's cap);
// throws std::invalid_argument "PATH: cannot read the ...: ..." .
CsvTable ReadCsv(const std::string& path, const InputKind& kind = input::kResultCsv);

}  // namespace tiltops::util
