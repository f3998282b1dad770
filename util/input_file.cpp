#include "util/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "util/echo_value.hpp"
#include "util/names.hpp"

namespace tiltops::util {
namespace {

std::string TypeOf(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void Refuse(const std::string& path, std::string_view what, const std::string& why) {
  throw std::invalid_argument(fmt::format("{}: cannot read the {}: {}", EchoPath(path), what, why));
}

[[noreturn]] void RefuseOpen(const std::string& path, std::string_view what, int err) {
  throw std::invalid_argument(fmt::format("{}: cannot open the {}: {}", EchoPath(path), what,
                                          err == ENOENT ? std::string("no such file") : std::strerror(err)));
}

// Closes the descriptor on every way out.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// Opens `path` for reading without blocking and checks it is what is asked (a regular file,
// or a directory when `directory`). The descriptor is blocking again on return.
Fd OpenChecked(const std::string& path, std::string_view what, bool directory, struct stat& st) {
  CheckPathText(path, fmt::format("cannot open the {}", what));
  Fd f;
  // O_NONBLOCK: opening a FIFO for reading with no writer returns at once instead of waiting
  // for one; O_NOCTTY: a terminal device never becomes our controlling terminal.
  f.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (f.fd < 0) {
    RefuseOpen(path, what, errno);
  }
  if (::fstat(f.fd, &st) != 0) RefuseOpen(path, what, errno);
  if (directory) {
    if (!S_ISDIR(st.st_mode)) Refuse(path, what, fmt::format("it is {}, not a directory", TypeOf(st.st_mode)));
    return f;
  }
  if (!S_ISREG(st.st_mode)) Refuse(path, what, fmt::format("it is {}, not a regular file", TypeOf(st.st_mode)));
  // A regular file never blocks; clear O_NONBLOCK so that reads are ordinary.
  const int flags = ::fcntl(f.fd, F_GETFL);
  if (flags >= 0) (void)::fcntl(f.fd, F_SETFL, flags & ~O_NONBLOCK);
  return f;
}

}  // namespace

std::string DescribeFileType(const std::string& path) {
  struct stat st {};
  if (path.find('\0') != std::string::npos) return "a path with a NUL byte";
  if (::stat(path.c_str(), &st) != 0) return errno == ENOENT ? "missing" : std::strerror(errno);
  return TypeOf(st.st_mode);
}

std::string ReadInputFile(const std::string& path, std::string_view what, std::uint64_t max_bytes, bool text) {
  struct stat st {};
  const Fd f = OpenChecked(path, what, false, st);
  const auto size = static_cast<std::uint64_t>(st.st_size);
  auto too_large = [&](std::uint64_t n, bool at_least) {
    Refuse(path, what,
           fmt::format("it is too large: {}{} bytes > the limit of {} bytes for a {}", at_least ? "more than " : "", n,
                       max_bytes, what));
  };
  if (size > max_bytes) too_large(size, false);
  std::string out;
  out.reserve(static_cast<std::size_t>(size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(f.fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      Refuse(path, what, std::strerror(errno));
    }
    if (n == 0) break;
    // Enforced while reading: a file that grew since fstat stops here.
    if (out.size() + static_cast<std::size_t>(n) > max_bytes) too_large(max_bytes, true);
    out.append(buf, static_cast<std::size_t>(n));
  }
  if (text) {
    if (const auto nul = out.find('\0'); nul != std::string::npos) {
      std::size_t line = 1;
      for (std::size_t i = 0; i < nul; ++i) line += out[i] == '\n' ? 1 : 0;
      throw std::invalid_argument(fmt::format(
          "{}:{}: cannot read the {}: it holds a NUL byte (at byte {}); a text file was expected", EchoPath(path), line,
          what, nul));
    }
  }
  return out;
}

std::string ReadInputFile(const std::string& path, const InputKind& kind) {
  return ReadInputFile(path, kind.what, kind.max_bytes, kind.text);
}

std::uint64_t CheckInputFile(const std::string& path, std::string_view what, std::uint64_t max_bytes) {
  struct stat st {};
  (void)OpenChecked(path, what, false, st);
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    Refuse(path, what, fmt::format("it is too large: {} bytes > the limit of {} bytes for a {}", size, max_bytes, what));
  }
  return size;
}

void CheckInputDirectory(const std::string& path, std::string_view what) {
  struct stat st {};
  (void)OpenChecked(path, what, true, st);
}

}  // namespace tiltops::util
