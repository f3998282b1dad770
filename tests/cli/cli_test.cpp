// The dispatcher (cli/cli.cpp): one table drives dispatch and help; the command line
// uses the one time grammar, with the words the operator language uses.
#include "cli/cli.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tiltops_version.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::cli {
namespace {

using ::testing::HasSubstr;

struct Result {
  int code;
  std::string out, err;
};

Result Cli(std::vector<std::string> words) {
  words.insert(words.begin(), "tiltops");
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int code = RunCli(static_cast<int>(argv.size()), argv.data());
  Result r{code, testing::internal::GetCapturedStdout(), testing::internal::GetCapturedStderr()};
  return r;
}

TEST(Cli, HelpAndVersion) {
  const Result help = Cli({"--help"});
  EXPECT_EQ(help.code, 0);
  for (const char* sub : {"console", "run", "reference", "plot", "check", "test"}) {
    EXPECT_THAT(help.out, HasSubstr(std::string("\n  tiltops ") + sub + " ")) << sub;
    const Result sub_help = Cli({sub, "--help"});
    EXPECT_EQ(sub_help.code, 0) << sub;
    EXPECT_THAT(sub_help.out, HasSubstr(std::string("Usage: tiltops ") + sub)) << sub;
  }
  const Result version = Cli({"--version"});
  EXPECT_EQ(version.out, std::string("tiltops ") + TILTOPS_VERSION + "\nSUNDIALS " + TILTOPS_SUNDIALS_VERSION +
                             ", CVODE " + TILTOPS_CVODE_BUILD + "\n");
}

TEST(Cli, DurationsUseTheOneGrammar) {
  const Result absurd = Cli({"run", "--duration", "1e300d", "--out", "unused"});
  EXPECT_EQ(absurd.code, 2);
  EXPECT_EQ(absurd.err, "tiltops run: --duration: " + util::DurationError("1e300d", "it is longer than 3650 days") + "\n");
  const Result negative = Cli({"run", "--duration=-1h"});
  EXPECT_EQ(negative.code, 2);
  EXPECT_THAT(negative.err, HasSubstr("it is negative"));
}

TEST(Cli, UnknownCommandsAndOptionsAreNamed) {
  Result r = Cli({"frobnicate"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "tiltops unknown command 'frobnicate' (see tiltops --help)\n");
  r = Cli({"reference", "--dayz", "3"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "tiltops reference: unknown option --dayz (see tiltops reference --help)\n");
  r = Cli({"--wrap", "60"});  // options only: the console's
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "tiltops console: unknown option --wrap (see tiltops console --help)\n");
  r = Cli({"run", "a.lua", "b.lua"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "tiltops run: one procedure at most, got 2\n");
}

}  // namespace
}  // namespace tiltops::cli
