#include "persistence/row_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "util/demand.hpp"

namespace tiltops::persistence {
namespace {

std::string Reason(int err) { return std::error_code(err, std::generic_category()).message(); }

// write(2) until done; returns the bytes written and sets *err on failure.
size_t WriteAll(int fd, const char* data, size_t n, int* err) {
  size_t done = 0;
  *err = 0;
  while (done < n) {
    const ssize_t k = ::write(fd, data + done, n - done);
    if (k < 0) {
      if (errno == EINTR) continue;
      *err = errno;
      break;
    }
    if (k == 0) {
      *err = ENOSPC;
      break;
    }
    done += static_cast<size_t>(k);
  }
  return done;
}

}  // namespace

RowFile::RowFile(const std::string& path, size_t flush_bytes) : path_(path), flush_bytes_(flush_bytes) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::invalid_argument("cannot write " + path + ": " + Reason(errno));
  buf_.resize(flush_bytes + 4096);
}

RowFile::~RowFile() {
  Flush();
  Close();
}

RowFile::RowFile(RowFile&& o) noexcept
    : path_(std::move(o.path_)), fd_(std::exchange(o.fd_, -1)), flush_bytes_(o.flush_bytes_),
      buf_(std::move(o.buf_)), used_(std::exchange(o.used_, 0)), written_(o.written_), error_(std::move(o.error_)) {}

RowFile& RowFile::operator=(RowFile&& o) noexcept {
  if (this != &o) {
    Flush();
    Close();
    path_ = std::move(o.path_);
    fd_ = std::exchange(o.fd_, -1);
    flush_bytes_ = o.flush_bytes_;
    buf_ = std::move(o.buf_);
    used_ = std::exchange(o.used_, 0);
    written_ = o.written_;
    error_ = std::move(o.error_);
  }
  return *this;
}

void RowFile::Close() noexcept {
  if (fd_ >= 0) {
    if (::close(fd_) != 0 && error_.empty()) error_ = "cannot write " + path_ + ": " + Reason(errno);
    fd_ = -1;
  }
}

char* RowFile::Reserve(size_t max_chars) {
  TILTOPS_DEMAND(is_open() || failed());
  if (used_ + max_chars > buf_.size()) buf_.resize(used_ + max_chars);
  return buf_.data() + used_;
}

void RowFile::Commit(const char* end) {
  const size_t n = static_cast<size_t>(end - (buf_.data() + used_));
  TILTOPS_DEMAND(n > 0 && end[-1] == '\n' && used_ + n <= buf_.size());
  used_ += n;
  if (used_ >= flush_bytes_) Flush();
}

void RowFile::Append(std::string_view rows) {
  if (rows.empty()) return;
  char* p = Reserve(rows.size());
  std::memcpy(p, rows.data(), rows.size());
  Commit(p + rows.size());
}

bool RowFile::CutTail() {
  if (!has_tail_ || fd_ < 0) return true;
  has_tail_ = false;
  if (::ftruncate(fd_, static_cast<off_t>(written_)) != 0 ||
      ::lseek(fd_, static_cast<off_t>(written_), SEEK_SET) < 0) {
    if (error_.empty()) error_ = "cannot write " + path_ + ": " + Reason(errno);
    return false;
  }
  return true;
}

bool RowFile::WriteTail(std::string_view rows) {
  if (!Flush() || !CutTail()) return false;
  if (rows.empty()) return true;
  int err = 0;
  WriteAll(fd_, rows.data(), rows.size(), &err);
  has_tail_ = true;  // whatever reached the disk is cut off before the next rows
  if (err != 0) {
    CutTail();
    if (error_.empty()) error_ = "cannot write " + path_ + ": " + Reason(err);
    return false;
  }
  return true;
}

bool RowFile::Flush() {
  if (used_ == 0) return !failed();
  if (!CutTail()) {
    used_ = 0;
    return false;
  }
  if (failed() || fd_ < 0) {  // a failed file keeps what it has: later rows are dropped
    used_ = 0;
    return false;
  }
  int err = 0;
  const size_t k = WriteAll(fd_, buf_.data(), used_, &err);
  if (err != 0) {
    // Cut back to the last whole row that reached the disk.
    size_t keep = k;
    while (keep > 0 && buf_[keep - 1] != '\n') --keep;
    written_ += keep;
    if (keep < k && ::ftruncate(fd_, static_cast<off_t>(written_)) != 0) {
      error_ = "cannot write " + path_ + ": " + Reason(err) + " (and cannot cut it back to whole rows: " +
               Reason(errno) + ")";
    } else {
      error_ = "cannot write " + path_ + ": " + Reason(err);
    }
    used_ = 0;
    return false;
  }
  written_ += k;
  used_ = 0;
  return true;
}

std::string WriteWholeFile(const std::string& path, std::string_view text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return "cannot write " + path + ": " + Reason(errno);
  int err = 0;
  WriteAll(fd, text.data(), text.size(), &err);
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && std::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    return "cannot write " + path + ": " + Reason(err);
  }
  return {};
}

}  // namespace tiltops::persistence
