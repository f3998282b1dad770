// util::ReadInputFile refuses every file that is not a regular file of a sensible size,
// at once and naming the file and what it is (issue 26).
#include "util/input_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "scratch_dir.hpp"

namespace tiltops::util {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path Dir() {
  const fs::path d = tiltops::testing::ProcessScratch("tiltops-input-file");
  fs::create_directories(d);
  return d;
}

std::string Write(const std::string& name, const std::string& bytes) {
  const fs::path p = Dir() / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

// The message of the refusal of reading `path` as a scenario (cap `cap`).
std::string Refusal(const std::string& path, std::uint64_t cap = input::kScenario.max_bytes) {
  try {
    (void)ReadInputFile(path, "scenario", cap);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " was read";
  return {};
}

TEST(ReadInputFile, ReadsARegularFileWhole) {
  const std::string text = "name = \"x\"\n" + std::string(200000, 'a') + "\n";
  EXPECT_EQ(ReadInputFile(Write("ok.lua", text), input::kScenario), text);
  EXPECT_EQ(ReadInputFile(Write("empty.lua", ""), input::kScenario), "");
}

TEST(ReadInputFile, AFifoWithNoWriterIsRefusedAtOnce) {
  const std::string fifo = (Dir() / "pipe.lua").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string m = Refusal(fifo);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
  EXPECT_THAT(m, HasSubstr(fifo));
  EXPECT_THAT(m, HasSubstr("scenario"));
  EXPECT_THAT(m, HasSubstr("FIFO"));
  // The same for a file checked, not read (SQLite's).
  EXPECT_THROW(CheckInputFile(fifo, "session journal"), std::invalid_argument);
}

TEST(ReadInputFile, DevicesDirectoriesAndLinksToThemAreRefusedByWhatTheyAre) {
  EXPECT_THAT(Refusal(Dir().string()), HasSubstr("a directory, not a regular file"));
  EXPECT_THAT(Refusal("/dev/zero"), HasSubstr("/dev/zero: cannot read the scenario: it is a character device"));
  EXPECT_THAT(Refusal("/dev/null"), HasSubstr("character device"));
  const fs::path link = Dir() / "zero.lua";
  fs::create_symlink("/dev/zero", link);
  const std::string m = Refusal(link.string());
  EXPECT_THAT(m, HasSubstr(link.string()));
  EXPECT_THAT(m, HasSubstr("character device"));
  const fs::path dir_link = Dir() / "dir.lua";
  fs::create_directory_symlink(Dir(), dir_link);
  EXPECT_THAT(Refusal(dir_link.string()), HasSubstr("directory"));
}

TEST(ReadInputFile, AFileOverItsCapIsRefusedWithBothSizes) {
  const std::string big = Write("big.opm", std::string(2000, 'x'));
  const std::string m = Refusal(big, 1000);
  EXPECT_THAT(m, HasSubstr(big));
  EXPECT_THAT(m, HasSubstr("too large: 2000 bytes > the limit of 1000 bytes"));
  EXPECT_EQ(ReadInputFile(big, "OPM", 2000).size(), 2000u);  // exactly at the cap: read
  // The cap of a kind is the one table's.
  const std::string over = Write("over.opm", std::string(input::kOpm.max_bytes + 1, ' '));
  EXPECT_THROW((void)ReadInputFile(over, input::kOpm), std::invalid_argument);
}

TEST(ReadInputFile, AFileWhoseSizeLiesIsCutAtItsCapWhileReading) {
  // /proc files report size 0 and hold more: the cap is enforced while reading.
  if (!fs::exists("/proc/self/maps")) GTEST_SKIP() << "no /proc";
  const std::string m = [] {
    try {
      (void)ReadInputFile("/proc/self/maps", "OPM", 16, true);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("read");
  }();
  EXPECT_THAT(m, HasSubstr("too large: more than 16 bytes"));
}

TEST(ReadInputFile, ANulByteInATextFileIsRefusedWithItsLine) {
  const std::string f = Write("nul.lua", std::string("a = 1\nb = 2\nname = \"x\0y\"\n", 24));
  const std::string m = Refusal(f);
  EXPECT_THAT(m, HasSubstr(f + ":3: cannot read the scenario: it holds a NUL byte (at byte 21)"));
  // A binary kind takes it.
  EXPECT_EQ(ReadInputFile(f, "data", 100, false).size(), 24u);
}

TEST(ReadInputFile, ANulOrAControlCharacterInThePathIsRefusedBeforeOpening) {
  const std::string real = Write("real.lua", "x = 1\n");
  const std::string cut = real + std::string("\0.other", 7);  // C would open `real`
  const std::string m = Refusal(cut);
  EXPECT_THAT(m, HasSubstr("NUL byte"));
  EXPECT_THAT(m, HasSubstr("\\x00.other"));  // shown escaped, whole
  EXPECT_THAT(Refusal(real + "\nx"), HasSubstr("control character"));
  EXPECT_THAT(Refusal(""), HasSubstr("empty"));
}

TEST(ReadInputFile, AMissingFileIsNamed) {
  const std::string missing = (Dir() / "missing.lua").string();
  EXPECT_THAT(Refusal(missing), HasSubstr(missing + ": cannot open the scenario: no such file"));
}

TEST(ReadInputFile, AnUnreadableFileSaysWhy) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads every file";
  const std::string f = Write("secret.lua", "x = 1\n");
  fs::permissions(f, fs::perms::none);
  EXPECT_THAT(Refusal(f), HasSubstr("Permission denied"));
}

TEST(CheckInputDirectory, TakesAFolderAndRefusesEverythingElse) {
  EXPECT_NO_THROW(CheckInputDirectory(Dir().string(), "run folder"));
  const std::string file = Write("notdir", "x");
  auto refusal = [](const std::string& p) {
    try {
      CheckInputDirectory(p, "run folder");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("taken");
  };
  EXPECT_THAT(refusal(file), HasSubstr("it is a regular file, not a directory"));
  EXPECT_THAT(refusal("/dev/zero"), HasSubstr("character device, not a directory"));
  EXPECT_THAT(refusal((Dir() / "nope").string()), HasSubstr("cannot open the run folder: no such file"));
  const std::string fifo = (Dir() / "pipe-dir").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(refusal(fifo), HasSubstr("FIFO"));
}

TEST(DescribeFileType, NamesWhatIsThere) {
  EXPECT_EQ(DescribeFileType("/dev/zero"), "a character device");
  EXPECT_EQ(DescribeFileType(Dir().string()), "a directory");
  EXPECT_EQ(DescribeFileType((Dir() / "nothing").string()), "missing");
}

}  // namespace
}  // namespace tiltops::util
