// `tiltops help`: with no topic the sub-commands (from the sub-command table, one line each)
// and the topics; with a topic its page. docs/procedures.md, docs/scenarios.md and
// docs/commands.md are these pages with --markdown (scripts/gen-docs.sh writes them; a test
// fails when they differ).
#include "cli/help_command.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/cli.hpp"
#include "cli/subcommand.hpp"
#include "control/language_docs.hpp"
#include "scripting/api_docs.hpp"
#include "scripting/scenario_schema_docs.hpp"
#include "util/doc_text.hpp"
#include "util/echo_value.hpp"

namespace tiltops::cli {
namespace {

struct Topic {
  const char* name;
  const char* summary;
  std::string (*page)(bool markdown);
};

constexpr Topic kTopics[] = {
    {"api", "the procedure API: every function a procedure can call (docs/procedures.md)",
     scripting::ProcedureApiReference},
    {"scenario", "the scenario schema: field, unit, range, default, meaning (docs/scenarios.md)",
     scripting::ScenarioSchemaReference},
    {"commands", "the operator language of the : line and --operator files (docs/commands.md)",
     control::OperatorLanguageReference},
    {"instructor", "the instructor's fault lines (docs/commands.md)", control::InstructorLanguageReference},
};

std::string TopicNames() {
  std::string out;
  for (const Topic& t : kTopics) out += (out.empty() ? "" : ", ") + std::string(t.name);
  return out;
}

std::string Overview() {
  std::string out = "usage: tiltops COMMAND [OPTIONS]   (`tiltops COMMAND --help`: its options)\n\ncommands:\n";
  // One entry a row, its summary wrapped to 80 columns beside the name.
  const auto add = [&out](const char* name, const char* summary) {
    const std::vector<std::string> lines = util::WrapWords(summary, util::kDocWidth, 15);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      out += i == 0 ? fmt::format("  {:<13}{}\n", name, lines[i].substr(15)) : lines[i] + "\n";
    }
  };
  for (const Subcommand& c : Subcommands()) add(c.name, c.summary);
  out += "\ntopics (`tiltops help TOPIC [--markdown]`):\n";
  for (const Topic& t : kTopics) add(t.name, t.summary);
  return out;
}

}  // namespace

int RunHelpCommand(int argc, char** argv) {
  CLI::App app("Reference pages printed from the code that defines them. Topics: " + TopicNames() + ".",
               "tiltops help");
  std::string topic;
  bool markdown = false;
  app.add_option("topic", topic, "the page: " + TopicNames())->type_name("TOPIC");
  app.add_flag("--markdown", markdown, "markdown (docs/*.md are this output) instead of 80-column text");
  bool help = false;
  const std::vector<std::string> extra = ParseSubcommand(app, argc, argv, help);
  if (help) return 0;
  if (!extra.empty()) throw std::invalid_argument("help: one topic at a time, got also " + util::EchoValue(extra[0]));
  if (topic.empty()) {
    std::fputs(Overview().c_str(), stdout);
    return 0;
  }
  for (const Topic& t : kTopics) {
    if (topic == t.name) {
      std::fputs(t.page(markdown).c_str(), stdout);
      return 0;
    }
  }
  throw std::invalid_argument("help: unknown topic " + util::EchoValue(topic) + " (topics: " + TopicNames() + ")");
}

}  // namespace tiltops::cli
