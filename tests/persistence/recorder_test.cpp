// The run-folder writer: the fixed-point formatter against std::to_chars, whole rows only,
// every write checked.
#include "persistence/recorder.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <charconv>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "persistence/row_file.hpp"
#include "control/session.hpp"
#include "sim/koreasat_model.hpp"

namespace tiltops::persistence {

using namespace control;  // the session whose record these tests read
namespace {

namespace fs = std::filesystem;

std::string Fixed(double v, int d) {
  char buf[64];
  return std::string(buf, WriteFixed(buf, v, d));
}
std::string ToChars(double v, int d) {
  char buf[400];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, d).ptr);
}

TEST(WriteFixed, AgreesWithToCharsToTheLastDigit) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-8, 8), digits(0, 9);
  long same = 0, total = 0;
  for (int k = 0; k < 200000; ++k) {
    const int d = digits(rng);
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    if (std::abs(v) * std::pow(10.0, d) > 9e15) continue;  // general format there (below)
    const std::string a = Fixed(v, d);
    std::string b = ToChars(v, d);
    if (b[0] == '-' && std::stod(b) == 0.0) b.erase(0, 1);  // WriteFixed never prints "-0.000"
    ++total;
    if (a == b) {
      ++same;
      continue;
    }
    // Otherwise only a rounding of the scaled value (v·10^d is itself rounded): one unit
    // in the last place, never more (stod's own rounding allowed for).
    const double ulp = std::pow(10.0, -d);
    ASSERT_NEAR(std::stod(a), std::stod(b), 1.0001 * ulp + 4e-16 * std::abs(v)) << v << " at " << d << ": " << a << " vs " << b;
  }
  EXPECT_GT(static_cast<double>(same) / static_cast<double>(total), 0.99);  // measured 99.5 %
}

TEST(WriteFixed, ExactCasesAndTies) {
  EXPECT_EQ(Fixed(0.0, 3), "0.000");
  EXPECT_EQ(Fixed(-1.5, 0), "-2");      // half away from zero (as llround)
  EXPECT_EQ(Fixed(0.0625, 3), "0.063"); // to_chars rounds this exact tie to even: 0.062
  EXPECT_EQ(Fixed(123456.75, 1), "123456.8");
  EXPECT_EQ(Fixed(-0.000001, 6), "-0.000001");
  EXPECT_EQ(Fixed(1e300, 6), "1e+300");  // beyond fixed point: shortest general form
  EXPECT_EQ(Fixed(std::nan(""), 3), "nan");
  EXPECT_EQ(Fixed(-INFINITY, 3), "-inf");
}

TEST(RowFile, AFullDiskIsAnErrorNamingTheFile) {
  RowFile f("/dev/full", 0);
  f.Append("a,b\n");
  EXPECT_FALSE(f.Flush());
  ASSERT_TRUE(f.failed());
  EXPECT_NE(f.error().find("/dev/full"), std::string::npos) << f.error();
  EXPECT_NE(f.error().find("No space left"), std::string::npos) << f.error();
  f.Append("c,d\n");  // dropped, the error kept
  EXPECT_FALSE(f.Flush());
  EXPECT_EQ(f.bytes_written(), 0u);
}

// Lowers the file-size limit for the scope (SIGXFSZ ignored: write returns EFBIG instead).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit l = saved_;
    l.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &l);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, old_handler_);
  }

 private:
  rlimit saved_{};
  void (*old_handler_)(int) = nullptr;
};

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tiltops-recorder-test-" + name);
  fs::remove_all(d);
  return d;
}

TEST(RowFile, ACutWriteLeavesWholeRowsOnly) {
  const fs::path dir = TempDir("rows");
  fs::create_directories(dir);
  const std::string path = (dir / "t.csv").string();
  {
    const FileSizeLimit limit(10000);
    RowFile f(path, 3000);
    std::string row;
    for (int i = 0; i < 1000 && !f.failed(); ++i) f.Append("row," + std::to_string(i) + ",0.123456789\n");
    f.Flush();
    EXPECT_TRUE(f.failed());
    EXPECT_NE(f.error().find(path), std::string::npos) << f.error();
    EXPECT_EQ(f.bytes_written(), fs::file_size(path));
  }
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  EXPECT_LE(text.size(), 10000u);
  EXPECT_EQ(text.back(), '\n');
  std::istringstream lines(text);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) ASSERT_EQ(line, "row," + std::to_string(n) + ",0.123456789");
  EXPECT_GT(n, 100);
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// commands.csv: the retired commands' rows stream, the rest is a tail rewritten at every
// Finish; the file is always whole rows, the tail never stays behind new rows.
TEST(RowFile, AProvisionalTailIsReplacedNotAppended) {
  const fs::path dir = TempDir("tail");
  fs::create_directories(dir);
  const std::string path = (dir / "c.csv").string();
  RowFile f(path, 1 << 20);
  f.Append("header\n");
  ASSERT_TRUE(f.WriteTail("open 1\nopen 2\n"));
  EXPECT_EQ(Slurp(path), "header\nopen 1\nopen 2\n");
  f.Append("retired 1\n");
  ASSERT_TRUE(f.Flush());
  EXPECT_EQ(Slurp(path), "header\nretired 1\n");
  ASSERT_TRUE(f.WriteTail("open 2\n"));
  ASSERT_TRUE(f.WriteTail("open 2\nopen 3\n"));
  EXPECT_EQ(Slurp(path), "header\nretired 1\nopen 2\nopen 3\n");
  EXPECT_EQ(f.bytes_written(), std::string("header\nretired 1\n").size());
}

TEST(Recorder, CommandsFileExistsFromTheStart) {
  const fs::path dir = TempDir("start");
  Recorder r(dir.string());
  for (const char* f : {"telemetry.csv", "events.csv", "operator.txt", "commands.csv"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  std::ifstream in(dir / "commands.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("id,kind,source,", 0), 0u);
}

TEST(Recorder, AFailedWriteStopsTheRunNamingTheFile) {
  const fs::path dir = TempDir("full");
  Session session(testing::KoreasatScenario());
  session.AttachRecorder(std::make_unique<Recorder>(dir.string()));
  AdvanceResult result;
  {
    const FileSizeLimit limit(3 << 20);  // telemetry.csv reaches 3 MiB in about 5 h
    result = session.AdvanceTo(86400.0);
  }
  EXPECT_EQ(result.status, AdvanceResult::Status::kFailed);
  EXPECT_NE(result.message.find((dir / "telemetry.csv").string()), std::string::npos) << result.message;
  EXPECT_LT(session.time(), 86400.0);
  ASSERT_TRUE(session.recorder()->failed());
  // What was written is readable: whole rows, each with every channel.
  std::ifstream in(dir / "telemetry.csv");
  std::string line;
  long rows = 0;
  long columns = -1;  // the channels and the service columns, as the header names them
  while (std::getline(in, line)) {
    const long commas = std::count(line.begin(), line.end(), ',');
    if (columns < 0) {
      columns = commas;
      EXPECT_GE(columns, kChannelCount - 1);
    }
    ASSERT_EQ(commas, columns) << "row " << rows;
    ++rows;
  }
  EXPECT_GT(rows, 1000);
  EXPECT_THROW(session.Finish(1.0), std::runtime_error);
}

}  // namespace
}  // namespace tiltops::persistence
