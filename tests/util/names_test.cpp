// The one check of names and output folders, and the echo of offending values (issue 26).
#include "util/names.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "scratch_dir.hpp"
#include "util/echo_value.hpp"

namespace tiltops::util {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

std::string NameRefusal(std::string_view name) {
  try {
    CheckPlainName(name, "campaign: run id");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "taken";
}

TEST(CheckPlainName, TakesPlainNames) {
  for (const char* ok : {"r0001", "koreasat_i2", "a.b-c", "...x", "x..", "Ünïcode", "with space"}) {
    EXPECT_TRUE(IsPlainName(ok)) << ok;
    EXPECT_EQ(NameRefusal(ok), "taken");
  }
  EXPECT_TRUE(IsPlainName(std::string(255, 'a')));
}

TEST(CheckPlainName, RefusesEveryWayOutOfTheFolder) {
  EXPECT_THAT(NameRefusal(""), HasSubstr("run id must not be empty"));
  EXPECT_THAT(NameRefusal("."), HasSubstr("'.' or '..'"));
  EXPECT_THAT(NameRefusal(".."), HasSubstr("'.' or '..'"));
  EXPECT_THAT(NameRefusal("../escape"), HasSubstr("no '/'"));
  EXPECT_THAT(NameRefusal("/etc/passwd"), HasSubstr("no '/'"));
  EXPECT_THAT(NameRefusal("a/b"), HasSubstr("no '/'"));
  EXPECT_THAT(NameRefusal(std::string("a\0b", 3)), HasSubstr("NUL byte (at byte 1)"));
  EXPECT_THAT(NameRefusal("a\nb"), HasSubstr("control character (byte 1 is 0x0a)"));
  EXPECT_THAT(NameRefusal("a\x1b[2Jb"), HasSubstr("control character"));
  EXPECT_THAT(NameRefusal(std::string(256, 'a')), HasSubstr("at most 255 bytes, got 256"));
}

TEST(CheckPathText, RefusesNulAndControlCharacters) {
  EXPECT_NO_THROW(CheckPathText("dir/a b/ü.lua", "--scenario"));
  EXPECT_THROW(CheckPathText("", "--scenario"), std::invalid_argument);
  EXPECT_THROW(CheckPathText(std::string("a.opm\0x", 7), "--opm"), std::invalid_argument);
  EXPECT_THROW(CheckPathText("a\rb", "--opm"), std::invalid_argument);
}

fs::path Dir() {
  const fs::path d = tiltops::testing::ProcessScratch("tiltops-names");
  fs::create_directories(d);
  return d;
}

std::string FolderRefusal(const std::string& out, const std::vector<NamedInput>& inputs, const std::string& parent = {}) {
  try {
    CheckOutputFolder(out, "run: --out", inputs, {"operator.txt", "session.db", "telemetry.csv"}, parent);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "taken";
}

TEST(CheckOutputFolder, NeverOverwritesAnInput) {
  const fs::path run = Dir() / "run-a";
  fs::create_directories(run);
  std::ofstream(run / "operator.txt") << "0 pivot auto\n";
  std::ofstream(run / "s.lua") << "x = 1\n";
  const std::string op = (run / "operator.txt").string();
  // The operator file of the run is the operator.txt the run writes, by every spelling.
  for (const std::string& out : {run.string(), run.string() + "/", (run / "." ).string(), (run / "../run-a").string()}) {
    EXPECT_THAT(FolderRefusal(out, {{"--operator", op}}), HasSubstr("writes operator.txt there, which is its --operator"))
        << out;
  }
  // An input beside the outputs is not overwritten: taken.
  EXPECT_EQ(FolderRefusal(run.string(), {{"--scenario", (run / "s.lua").string()}}), "taken");
  // The output folder may not be an input file.
  EXPECT_THAT(FolderRefusal((run / "s.lua").string(), {{"--scenario", (run / "s.lua").string()}}),
              HasSubstr("the output folder is the --scenario file"));
  EXPECT_EQ(FolderRefusal((Dir() / "elsewhere").string(), {{"--operator", op}}), "taken");
}

TEST(CheckOutputFolder, ABranchIsNeverItsParentNorInsideIt) {
  const fs::path parent = Dir() / "parent";
  fs::create_directories(parent / "sub");
  EXPECT_THAT(FolderRefusal(parent.string(), {}, parent.string()), HasSubstr("is the parent run"));
  EXPECT_THAT(FolderRefusal(parent.string() + "/", {}, parent.string()), HasSubstr("is the parent run"));
  EXPECT_THAT(FolderRefusal((parent / "b1").string(), {}, parent.string()), HasSubstr("inside the parent run"));
  EXPECT_THAT(FolderRefusal((parent / "sub/../sub/x").string(), {}, parent.string()), HasSubstr("inside"));
  fs::create_directory_symlink(parent, Dir() / "alias");
  EXPECT_THAT(FolderRefusal((Dir() / "alias").string(), {}, parent.string()), HasSubstr("is the parent run"));
  EXPECT_EQ(FolderRefusal((Dir() / "parent-b1").string(), {}, parent.string()), "taken");
  EXPECT_EQ(FolderRefusal(Dir().string(), {}, parent.string()), "taken");  // beside it, above it
}

TEST(CheckOutputFile, IsNoInput) {
  std::ofstream(Dir() / "in.lua") << "x = 1\n";
  EXPECT_THROW(CheckOutputFile((Dir() / "in.lua").string(), "--out", {{"--scenario", (Dir() / "in.lua").string()}}),
               std::invalid_argument);
  EXPECT_NO_THROW(CheckOutputFile((Dir() / "out.csv").string(), "--out", {{"--scenario", (Dir() / "in.lua").string()}}));
}

TEST(EchoValue, CutsLongValuesAndNamesTheirLength) {
  EXPECT_EQ(EchoValue("abc"), "'abc'");
  const std::string huge(10 * 1024 * 1024, 'A');
  const std::string e = EchoValue(huge);
  EXPECT_LT(e.size(), 140u);
  EXPECT_THAT(e, HasSubstr(std::string(100, 'A') + "…' (10485760 bytes)"));
  EXPECT_EQ(EchoValue(std::string(100, 'b')), "'" + std::string(100, 'b') + "'");  // not cut at the limit
}

TEST(EchoValue, EscapesControlCharactersAndNul) {
  EXPECT_EQ(EchoValue(std::string("a\0b\n\x1b[2J\t\\", 10)), "'a\\x00b\\n\\x1b[2J\\t\\\\'");
  EXPECT_EQ(EchoValue("ünï"), "'ünï'");  // UTF-8 passes
  // A cut never splits a UTF-8 character.
  const std::string e = EchoValue(std::string(99, 'x') + "éééé");
  EXPECT_THAT(e, HasSubstr(std::string(99, 'x') + "…'"));
}

TEST(BoundMessage, KeepsStderrUnder64KiB) {
  EXPECT_EQ(BoundMessage("short"), "short");
  const std::string m = BoundMessage(std::string(1 << 20, 'm'));
  EXPECT_LT(m.size(), 64u * 1024u + 64u);
  EXPECT_THAT(m, HasSubstr("(message cut: 1048576 bytes)"));
  EXPECT_THAT(BoundMessage("x"), Not(HasSubstr("cut")));
}

}  // namespace
}  // namespace tiltops::util
