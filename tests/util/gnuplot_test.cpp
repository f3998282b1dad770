// util/gnuplot.hpp against gnuplot's own rules: every quoted value is printed back by a real
// gnuplot exactly as given, no shell command in a value runs, and file names gnuplot cannot
// take are refused. Also util/child_process.hpp: arguments reach the program untouched.
#include "util/gnuplot.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "scratch_dir.hpp"

namespace tiltops::util {
namespace {

namespace fs = std::filesystem;

fs::path Scratch() {
  const fs::path p = testing::ProcessScratch("tiltops-gnuplot-test");
  fs::create_directories(p);
  return p;
}

bool HaveGnuplot() { return RunCaptured({"gnuplot", "-e", "exit"}).started; }

// The payloads: each would run `touch MARK` if pasted into a script unquoted or in "...".
std::vector<std::string> Hostile(const std::string& mark) {
  return {"`touch " + mark + "`",
          "a $(touch " + mark + ") b",
          "it's \"quoted\" `touch " + mark + "`",
          "two\nlines\nsystem('touch " + mark + "')",
          "\nprint system(\"touch " + mark + "\")\n",
          "tab\there, return\rthere, bell\a",
          "ends in a backslash \\",
          "@macro #not a comment; ''",
          "'",
          "''",
          "x; '''",
          "'a'''b''",
          "",
          "it's \"q\" \\ @x #y `echo` '@x' \"@x\"",
          "utf-8 φ θ ψ × 50",
          "x\" . system(\"touch " + mark + "\") . \""};
}

// Runs a script in the scratch folder; returns gnuplot's output.
std::string Gnuplot(const std::string& name, const std::string& script) {
  const fs::path path = Scratch() / name;
  std::ofstream(path, std::ios::binary) << script;
  const ChildResult r = RunGnuplot(path.string(), Scratch().string());  // a `touch pwned` would land here
  EXPECT_TRUE(r.started) << r.output;
  EXPECT_EQ(r.exit_code, 0) << script << "\n" << r.output;
  return r.output;
}

TEST(GnuplotQuote, StringsPrintBackExactlyAndRunNothing) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const std::string mark = (Scratch() / "pwned-string").string();
  int k = 0;
  for (const std::string& v : Hostile(mark)) {
    // set print to a file: gnuplot's print writes the string's bytes as they are.
    const fs::path out = Scratch() / ("print" + std::to_string(k) + ".txt");
    Gnuplot("s" + std::to_string(k) + ".gp", "x = 'EXPANDED'\nset print " + GnuplotPath(out.string(), "test") + "\nprint " +
                                                  GnuplotString(v) + "\nset title " + GnuplotString(v) + "\n");
    std::ifstream in(out, std::ios::binary);
    const std::string printed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(printed, v + "\n") << "value " << k;
    ++k;
  }
  EXPECT_FALSE(fs::exists(mark)) << "a value ran a shell command";
}

TEST(GnuplotQuote, FileNamesAreSingleQuotedAndControlCharactersRefused) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const std::string mark = (Scratch() / "pwned-path").string();
  const fs::path dir = Scratch() / "it's `touch x` $(touch y) dir";
  fs::create_directories(dir);
  // (a file name cannot hold the absolute mark: its '/' would be a folder)
  const std::vector<std::string> names = {"a`touch pwned`.png", "b $(touch pwned).png", "c'q'.png", "it's''.png",
                                          "d\".png", "e\\.png", "'", "''", "x; '''"};
  for (const std::string& n : names) {
    const std::string png = (dir / n).string();
    Gnuplot("p.gp", "set terminal png size 100,100\nset output " + GnuplotPath(png, "test") + "\nplot x\nset output\n");
    EXPECT_GT(fs::file_size(png), 0U) << png;
  }
  EXPECT_FALSE(fs::exists(mark));
  EXPECT_FALSE(fs::exists(dir / "pwned"));
  EXPECT_FALSE(fs::exists(Scratch() / "pwned"));
  for (const std::string& bad : {std::string("a\nb.png"), std::string("a\rb"), std::string("a\tb"),
                                 std::string("a\0b", 3), std::string("x\x1b[2J")}) {
    try {
      (void)GnuplotPath(bad, "plot --out");
      ADD_FAILURE() << "accepted a control character";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("plot --out"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("control characters"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)GnuplotString(std::string("a\0b", 3)), std::invalid_argument);
}

TEST(GnuplotQuote, CommentsNeverSwallowTheNextCommand) {
  if (!HaveGnuplot()) GTEST_SKIP() << "gnuplot not installed";
  for (const std::string& c : {std::string("ends in \\"), std::string("line\nprint 'injected'"), std::string("a\\\\")}) {
    EXPECT_EQ(Gnuplot("c.gp", "# " + GnuplotComment(c) + "\nprint 'next'\n"), "next\n") << c;
  }
}

TEST(ChildProcess, ArgumentsReachTheProgramUntouched) {
  const std::string mark = (Scratch() / "pwned-argv").string();
  const std::string arg = "a; touch " + mark + " | `touch " + mark + "` $(touch " + mark + ") 'q' \"d\"\nx";
  const ChildResult r = RunCaptured({"printf", "%s", arg});
  ASSERT_TRUE(r.started);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output, arg);
  EXPECT_FALSE(fs::exists(mark));
  const ChildResult missing = RunCaptured({"tiltops-no-such-program"});
  EXPECT_FALSE(missing.started);
  EXPECT_NE(missing.output.find("not found"), std::string::npos);
  const ChildResult big = RunCaptured({"head", "-c", "200000", "/dev/zero"}, "", 1000);
  EXPECT_EQ(big.output.size(), 1000U);
  EXPECT_TRUE(big.truncated);
  EXPECT_EQ(big.exit_code, 0);
}

}  // namespace
}  // namespace tiltops::util
