// A run-folder file written in whole rows: rows are collected in memory and written with
// write(2) at row boundaries only, so a reader (or a `kill -9` at any instant) never sees a
// row cut in the middle. Every write is checked: after a failed or short write the file is
// cut back to its last whole row, the error is kept (naming the file), and later rows are
// dropped; the run reports it (exit 2). The descriptor is owned once (closed by the
// destructor on every path).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace tiltops::persistence {

class RowFile {
 public:
  RowFile() = default;
  // Creates or truncates `path`; `flush_bytes`: write once this much is collected.
  // Throws std::invalid_argument naming the file when it cannot be opened.
  RowFile(const std::string& path, size_t flush_bytes);
  ~RowFile();
  RowFile(RowFile&& other) noexcept;
  RowFile& operator=(RowFile&& other) noexcept;
  RowFile(const RowFile&) = delete;
  RowFile& operator=(const RowFile&) = delete;

  // Room for one row of at most `max_chars`; Commit(end) ends it (end past the '\n').
  char* Reserve(size_t max_chars);
  void Commit(const char* end);
  void Append(std::string_view rows);  // one or more whole rows, each ending in '\n'
  // Writes what is collected. Returns false (and keeps error()) when the write failed.
  // A provisional tail (WriteTail) is cut off first.
  bool Flush();
  // Writes what is collected, then `rows` after it as a provisional tail: on disk until the
  // next Flush or WriteTail replaces it (commands.csv: the commands still in memory after
  // the retired ones). Returns false (and keeps error()) when a write failed.
  bool WriteTail(std::string_view rows);

  bool is_open() const { return fd_ >= 0; }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }  // "cannot write PATH: REASON"
  const std::string& path() const { return path_; }
  size_t bytes_written() const { return written_; }

 private:
  void Close() noexcept;

  std::string path_;
  int fd_ = -1;
  size_t flush_bytes_ = 0;
  std::vector<char> buf_;
  size_t used_ = 0;
  size_t written_ = 0;  // bytes on disk, always a whole number of rows
  bool has_tail_ = false;  // bytes beyond written_ are a provisional tail
  bool CutTail();
  std::string error_;
};

// Writes `text` to `path` through a temporary file renamed over it, so that the file is
// either its old content or the whole new one. Returns an empty string or
// "cannot write PATH: REASON".
std::string WriteWholeFile(const std::string& path, std::string_view text);

}  // namespace tiltops::persistence
