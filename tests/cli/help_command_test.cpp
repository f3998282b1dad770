// cli/help_command: `tiltops help` lists the sub-command table and the topics; a topic
// prints its page; an unknown topic is bad input naming the known ones.
#include "cli/help_command.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "cli/cli.hpp"

namespace tiltops::cli {
namespace {

int Help(std::vector<std::string> args, std::string* out = nullptr) {
  args.insert(args.begin(), {"tiltops", "help"});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStdout();
  int rc = -1;
  try {
    rc = RunHelpCommand(static_cast<int>(argv.size()), argv.data());
  } catch (...) {
    ::testing::internal::GetCapturedStdout();
    throw;
  }
  const std::string text = ::testing::internal::GetCapturedStdout();
  if (out != nullptr) *out = text;
  return rc;
}

TEST(HelpCommand, NoTopicListsEverySubcommandAndTheTopics) {
  std::string out;
  EXPECT_EQ(Help({}, &out), 0);
  for (const Subcommand& c : Subcommands()) EXPECT_NE(out.find("\n  " + std::string(c.name) + " "), std::string::npos) << c.name;
  for (const char* topic : {"api", "scenario", "commands", "instructor"}) {
    EXPECT_NE(out.find("\n  " + std::string(topic) + " "), std::string::npos) << topic;
  }
}

TEST(HelpCommand, TopicsPrintTheirPages) {
  std::string out;
  EXPECT_EQ(Help({"commands"}, &out), 0);
  EXPECT_NE(out.find("pivot step DEG"), std::string::npos);
  EXPECT_EQ(Help({"instructor", "--markdown"}, &out), 0);
  EXPECT_EQ(out.rfind("# The instructor's language", 0), 0u) << out.substr(0, 80);
}

TEST(HelpCommand, UnknownTopicNamesTheKnownOnes) {
  try {
    Help({"apii"});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown topic"), std::string::npos) << what;
    EXPECT_NE(what.find("apii"), std::string::npos) << what;
    EXPECT_NE(what.find("api, scenario, commands, instructor"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace tiltops::cli
