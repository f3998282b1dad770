// Child processes without a shell (see child_process.hpp). Between fork and exec only
// async-signal-safe calls (chdir, open, dup2, execvp, _exit); everything else is prepared
// before the fork.
#include "util/child_process.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace tiltops::util {

ChildResult RunCaptured(const std::vector<std::string>& args, const std::string& cwd, std::size_t max_output) {
  if (args.empty() || args.front().empty()) throw std::invalid_argument("RunCaptured: no program given");
  for (const std::string& a : args) {
    if (a.find('\0') != std::string::npos) {
      throw std::invalid_argument(args.front() + ": an argument holds a NUL byte (" + std::to_string(a.size()) +
                                  " bytes)");
    }
  }
  if (cwd.find('\0') != std::string::npos) throw std::invalid_argument(args.front() + ": a NUL byte in the folder");
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(err));
  }
  if (pid == 0) {
    // The child: async-signal-safe calls only.
    const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (null_fd < 0 || ::dup2(null_fd, 0) < 0 || ::dup2(fds[1], 1) < 0 || ::dup2(fds[1], 2) < 0) ::_exit(126);
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::execvp(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  ChildResult r;
  std::array<char, 4096> buf{};
  while (true) {
    const ssize_t n = ::read(fds[0], buf.data(), buf.size());
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto got = static_cast<std::size_t>(n);
    const std::size_t room = max_output - r.output.size();  // keep reading: the child must not block
    if (got > room) r.truncated = true;
    r.output.append(buf.data(), std::min(got, room));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.started = true;
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
    if (r.exit_code == 127 || r.exit_code == 126) {
      r.started = false;
      r.output = args.front() + (r.exit_code == 127 ? ": not found on PATH or not executable" : ": could not be started");
    }
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
  }
  return r;
}

}  // namespace tiltops::util
