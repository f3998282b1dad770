#include "control/peak_rss.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <limits>

namespace tiltops::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// VmHWM from /proc/self/status, kB; negative when there is none.
long HighWaterKilobytes() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return -1;
  char line[256];
  long kb = -1;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::strncmp(line, "VmHWM:", 6) == 0) {
      if (std::sscanf(line + 6, "%ld", &kb) != 1) kb = -1;
      break;
    }
  }
  std::fclose(f);
  return kb;
}

}  // namespace

double PeakRssMegabytes() {
  if (const long kb = HighWaterKilobytes(); kb >= 0) return static_cast<double>(kb) / 1024.0;
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return kNaN;
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

bool ResetPeakRss() {
  std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
  if (f == nullptr) return false;
  const bool written = std::fputs("5", f) >= 0;
  return std::fclose(f) == 0 && written;
}

double CurrentRssMegabytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return kNaN;
  long pages_total = 0, pages_resident = 0;
  const int n = std::fscanf(f, "%ld %ld", &pages_total, &pages_resident);
  std::fclose(f);
  if (n != 2) return kNaN;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

}  // namespace tiltops::control
