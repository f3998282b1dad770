// A program run as a child process without a shell: argv is passed as is (no word
// splitting, no quoting, no `$(...)`), its stdout and stderr captured together.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace tiltops::util {

struct ChildResult {
  bool started = false;  // false: not found on PATH or not executable (output says which)
  int exit_code = -1;    // its exit status, -1 when killed by a signal
  int signal = 0;        // the signal that killed it, 0 if it exited
  std::string output;    // stdout and stderr interleaved, at most max_output bytes kept
  bool truncated = false;
};

// Runs args[0] (looked up on PATH when it has no '/') with args, stdin from /dev/null, in
// `cwd` when not empty. Throws std::runtime_error when pipe or fork fails and
// std::invalid_argument for an empty args or a NUL byte in an argument.
ChildResult RunCaptured(const std::vector<std::string>& args, const std::string& cwd = "",
                        std::size_t max_output = std::size_t{64} << 10);

}  // namespace tiltops::util
