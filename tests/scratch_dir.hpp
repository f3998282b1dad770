// A test process's scratch folder under the system's temp directory,
// `<temp>/<prefix>-<pid>`, removed with everything in it when the process exits (the
// suite ran hundreds of test processes a run, and each left its folder in /tmp).
// TILTOPS_KEEP_TEST_DIRS=1 keeps them, for a look at what a failing test wrote.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <system_error>

namespace tiltops::testing {

inline std::filesystem::path ProcessScratch(const std::string& prefix) {
  struct Roots {
    std::map<std::string, std::filesystem::path> paths;
    ~Roots() {
      const char* keep = std::getenv("TILTOPS_KEEP_TEST_DIRS");
      if (keep != nullptr && std::string(keep) == "1") return;
      for (const auto& [name, path] : paths) {
        std::error_code ec;  // best effort: a folder still in use stays
        std::filesystem::remove_all(path, ec);
      }
    }
  };
  static Roots roots;
  auto [it, inserted] = roots.paths.try_emplace(prefix);
  if (inserted) it->second = std::filesystem::temp_directory_path() / (prefix + "-" + std::to_string(::getpid()));
  return it->second;
}

}  // namespace tiltops::testing
