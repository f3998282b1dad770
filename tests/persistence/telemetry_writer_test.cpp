// The telemetry writer (persistence/telemetry_writer.hpp): on its own thread or inline, the same
// file byte for byte, everything on disk at Flush, a failed write reported naming the file.
#include "persistence/telemetry_writer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "persistence/recorder.hpp"

namespace tiltops::persistence {

using namespace control;  // the session whose record these tests read
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Rows of four columns with every kind of value WriteFixed meets, n of them.
std::vector<double> Row(int k) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {2.0 * k, std::sin(0.01 * k) * 1e-3, k % 97 == 0 ? nan : -1.5 * k, k % 2 == 0 ? 1.0 : 0.0};
}
const std::vector<int> kDecimals = {3, 9, 6, 0};

std::string Write(const fs::path& path, bool threaded, int rows, bool flush_in_between) {
  TelemetryWriter w(RowFile(path.string(), 1 << 16), kDecimals, threaded);
  EXPECT_EQ(w.threaded(), threaded);
  w.AppendText("t,a,b,link\n");
  for (int k = 0; k < rows; ++k) {
    w.AppendRow(Row(k).data());
    if (flush_in_between && k % 1000 == 999) {
      w.Flush();
      // Everything appended is on disk: whole rows, the last one k.
      const std::string text = Slurp(path);
      EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), k + 2) << "after row " << k;
    }
  }
  w.Flush();
  EXPECT_FALSE(w.failed()) << w.error();
  return Slurp(path);
}

TEST(TelemetryWriter, ThreadedAndInlineWriteTheSameFile) {
  const fs::path dir = fs::temp_directory_path() / "tiltops-telemetry-writer-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int rows = 5 * 512 + 17;  // whole batches and a part of one
  const std::string inline_text = Write(dir / "inline.csv", false, rows, false);
  const std::string threaded_text = Write(dir / "threaded.csv", true, rows, true);
  EXPECT_EQ(threaded_text, inline_text);
  // And what each row says: WriteFixed of each value, in order.
  std::istringstream lines(inline_text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "t,a,b,link");
  for (int k = 0; k < rows; ++k) {
    ASSERT_TRUE(std::getline(lines, line));
    std::string want;
    const std::vector<double> v = Row(k);
    for (size_t i = 0; i < v.size(); ++i) {
      if (i > 0) want += ',';
      AppendFixed(want, v[i], kDecimals[i]);
    }
    ASSERT_EQ(line, want) << "row " << k;
  }
  EXPECT_FALSE(std::getline(lines, line));
}

TEST(TelemetryWriter, TextKeepsItsPlaceBetweenRows) {
  const fs::path path = fs::temp_directory_path() / "tiltops-telemetry-writer-order.csv";
  {
    TelemetryWriter w(RowFile(path.string(), 1 << 16), {0}, true);
    const double one = 1.0, two = 2.0;
    w.AppendText("# a\n");
    w.AppendRow(&one);
    w.AppendText("# b\n");
    w.AppendRow(&two);
  }  // the destructor writes what is left
  EXPECT_EQ(Slurp(path), "# a\n1\n# b\n2\n");
}

TEST(TelemetryWriter, AFullDiskIsReportedNamingTheFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  for (bool threaded : {false, true}) {
    TelemetryWriter w(RowFile("/dev/full", 4096), kDecimals, threaded);
    for (int k = 0; k < 5000; ++k) w.AppendRow(Row(k).data());
    w.Flush();
    EXPECT_TRUE(w.failed()) << "threaded=" << threaded;
    EXPECT_NE(w.error().find("/dev/full"), std::string::npos) << w.error();
  }
}

}  // namespace
}  // namespace tiltops::persistence
