// The sub-command parser every `tiltops COMMAND` shares (cli/subcommand.cpp): unknown
// options are named, CLI11's own errors keep the command's name, --help is generated.
#include "cli/subcommand.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace tiltops::cli {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

struct Argv {
  std::vector<std::string> words;
  std::vector<char*> ptrs;
  explicit Argv(std::vector<std::string> w) : words(std::move(w)) {
    for (std::string& s : words) ptrs.push_back(s.data());
  }
  int argc() const { return static_cast<int>(ptrs.size()); }
  char** argv() { return ptrs.data(); }
};

TEST(Subcommand, OptionsPositionalsAndLeftovers) {
  CLI::App app("test", "tiltops demo");
  std::string duration, first;
  bool quiet = false;
  app.add_option("--duration", duration);
  app.add_flag("--quiet", quiet);
  app.add_option("first", first);
  Argv a({"tiltops", "demo", "p.lua", "--duration=1.5h", "extra", "--quiet", "more"});
  bool help = true;
  const std::vector<std::string> rest = ParseSubcommand(app, a.argc(), a.argv(), help);
  EXPECT_FALSE(help);
  EXPECT_EQ(first, "p.lua");
  EXPECT_EQ(duration, "1.5h");
  EXPECT_TRUE(quiet);
  EXPECT_THAT(rest, ElementsAre("extra", "more"));
}

TEST(Subcommand, UnknownOptionsAreNamed) {
  for (const char* bad : {"--durashun", "--durashun=3", "-x"}) {
    CLI::App app("test", "tiltops run");
    std::string duration;
    app.add_option("--duration", duration);
    Argv a({"tiltops", "run", bad, "1d"});
    bool help = false;
    const std::string option = std::string(bad).substr(0, std::string(bad).find('='));
    EXPECT_THAT([&] { ParseSubcommand(app, a.argc(), a.argv(), help); },
                ThrowsMessage<std::invalid_argument>(
                    "run: unknown option " + option + " (see tiltops run --help)")) << bad;
  }
  CLI::App app("test", "tiltops run");
  std::string duration;
  app.add_option("--duration", duration);
  Argv a({"tiltops", "run", "--duration"});
  bool help = false;
  EXPECT_THAT([&] { ParseSubcommand(app, a.argc(), a.argv(), help); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("run: --duration: 1 required")));
}

TEST(Subcommand, HelpIsGeneratedFromTheOptions) {
  CLI::App app("what it does", "tiltops demo");
  std::string out;
  app.add_option("--out", out, "the run folder")->type_name("DIR");
  Argv a({"tiltops", "demo", "--help"});
  bool help = false;
  testing::internal::CaptureStdout();
  EXPECT_TRUE(ParseSubcommand(app, a.argc(), a.argv(), help).empty());
  const std::string text = testing::internal::GetCapturedStdout();
  EXPECT_TRUE(help);
  EXPECT_THAT(text, HasSubstr("Usage: tiltops demo [OPTIONS]"));
  EXPECT_THAT(text, HasSubstr("--out DIR"));
  EXPECT_THAT(text, HasSubstr("the run folder"));
}

}  // namespace
}  // namespace tiltops::cli
