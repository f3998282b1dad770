// Memory that does not grow with the run (issue 10): a 1-day and a 10-day headless run,
// peak RSS from each run's summary.json. Not a timed test: only sizes are compared.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;

double PeakRss(const std::string& duration) {
  const fs::path out = fs::temp_directory_path() / ("tiltops-memory-" + duration);
  fs::remove_all(out);
  const std::string cmd = std::string(TILTOPS_BINARY) + " run --duration " + duration + " --out " + out.string() +
                          " > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const double mb = j.at("performance").at("peak_rss_MB").get<double>();
  // Commands retired from memory two days after they closed are all still in commands.csv,
  // once each, in id order.
  std::ifstream commands(out / "commands.csv");
  std::string line;
  std::getline(commands, line);
  long expected_id = 1;
  for (; std::getline(commands, line); ++expected_id) {
    const long id = std::stol(line.substr(0, line.find(',')));
    EXPECT_EQ(id, expected_id) << duration;
    if (id != expected_id) break;
  }
  EXPECT_EQ(expected_id - 1, j.at("commands").at("total").get<long>()) << duration;
  fs::remove_all(out);
  return mb;
}

TEST(LongRunMemory, PeakRssDoesNotGrowWithTheRun) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the address sanitizer's shadow memory is not the program's";
#endif
  const double one_day = PeakRss("1d"), three_days = PeakRss("3d"), ten_days = PeakRss("10d");
  std::printf("peak RSS: 1 d %.1f MB, 3 d %.1f MB, 10 d %.1f MB\n", one_day, three_days, ten_days);
  // The telemetry window (50 h of frames, 29 MB) fills during the first two days: the 1-day
  // run holds half of it. After that, commands leave memory two days after they close
  // (control/command_queue.hpp) and only the event log grows (≈ 40 kB a day): from 3 to
  // 10 days the peak may grow by allocator noise, not by 4320 pitch commands a day
  // (≈ 1.2 MB a day before they were retired). Between 1 and 10 days: the window's second
  // half (≈ 15 MB), two days of commands kept after closing (≈ 2.5 MB), the telemetry
  // writer's rows in flight (≤ 1.2 MB) and allocator slack; measured 21.6 MB before the
  // writer threads, 22.0 MB with them (telemetry.csv and the journal), and 20.4 MB with the
  // window's next block prepared ahead (which the 1-day run already holds).
  EXPECT_LT(ten_days - one_day, 24.0);
  EXPECT_LT(ten_days - three_days, 7 * 0.6);
  EXPECT_LT(ten_days, 80.0);
}

}  // namespace
