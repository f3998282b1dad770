// The operator language's word table (operator_language.hpp): what each command looks like
// and does. A new command is a branch of Parse (operator_language.cpp) and a row here; the
// tests hold every row's example to parse and every first word of the table to be known.
#include "control/operator_language.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tiltops::control {
namespace {

constexpr OperatorSyntax kSyntax[] = {
    {"hold", "hold pivot|pitch|torquer|all", "suspend automatic commands on an axis", "hold pivot"},
    {"release", "release pivot|pitch|torquer|all", "resume them", "release all"},
    {"pivot", "pivot step DEG [at TIME]", "one pivot pulse at the rate limit", "pivot step -0.1 at +00:10:00"},
    {"pivot", "pivot pair [rate DEG_S|auto] [tau S] [at TIME]", "a pulse pair (auto: Eq. 37)",
     "pivot pair rate 0.005 tau 10"},
    {"torquer", "torquer +|-|0", "force the polarity (automatic logic off)", "torquer -"},
    {"torquer", "torquer auto|manual", "the Eq. 32 yaw logic on or off", "torquer auto"},
    {"pitch", "pitch bias DEG [at TIME]", "bias the pitch reference", "pitch bias 0.01"},
    {"cancel", "cancel ID", "cancel a planned command", "cancel 17"},
    {"insert", "insert TIME COMMAND", "a time-tagged command (TIME: +HH:MM:SS, 5400, 1.5h)",
     "insert +00:30:00 pivot pair rate auto"},
    {"schedule", "schedule pivot auto|off", "the ground loop's own pivot schedule", "schedule pivot off"},
    {"ack", "ack [ID]", "acknowledge every alarm, or alarm ID", "ack 3"},
    {"proc", "proc run NAME [KEY=VALUE...]",
     "start procedures/NAME.lua (or a path) beside the plan, in its own sandbox; KEY=VALUE: its params",
     "proc run pivot_anomaly"},
    {"proc", "proc list", "the procedures started: state, current step", "proc list"},
    {"proc", "proc pause|resume|step|abort [NAME]",
     "control the procedure NAME (default: the live one started last, else the plan)", "proc pause"},
    {"answer", "answer KEY [VALUE...]", "answer the procedure's ask/confirm prompt KEY (no VALUE: its default)",
     "answer \"step:acquire yaw\" retry"},
    {"note", "note TEXT", "write a note into the log", "note pivot trim by hand"},
    {"mark", "mark NAME", "a named point of the session (rewind NAME comes back to it)", "mark before-node"},
    {"orbit", "orbit update FILE.opm", "replace the ground's orbit knowledge (CCSDS OPM)", "orbit update k.opm"},
    {"limit", "limit [list|NAME]", "every limit: levels, watched from, state, value", "limit yaw_err"},
    {"limit", "limit NAME yellow|red VALUE|off",
     "change an alarm limit (roll_err, pitch_err, yaw_err deg; pivot deg; wheel N·m·s margin; nis; tlm_age s; "
     "schedule s left)",
     "limit yaw_err red 0.4"},
};

}  // namespace

std::span<const OperatorSyntax> OperatorSyntaxTable() { return kSyntax; }

std::vector<std::string> OperatorCommandWords() {
  std::vector<std::string> words;
  for (const OperatorSyntax& s : kSyntax) {
    if (std::find(words.begin(), words.end(), s.word) == words.end()) words.emplace_back(s.word);
  }
  return words;
}

std::string OperatorLanguageHelp() {
  std::string text;
  for (const OperatorSyntax& s : kSyntax) {
    const std::string syntax = s.syntax;
    text += syntax.size() < 33 ? fmt::format("{:<33}{}\n", syntax, s.doc) : fmt::format("{}   {}\n", syntax, s.doc);
  }
  return text;
}

}  // namespace tiltops::control
