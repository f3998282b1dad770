// The operator command language: one parser for the console's `:` line and for headless
// `--operator` files. Every line goes through the session's one command path.
//
//   hold pivot|pitch|torquer|all          release pivot|pitch|torquer|all
//   pivot step DEG [at TIME]              pivot pair [rate DEG_S|auto] [tau S] [at TIME]
//   torquer +|-|0                         (forces the polarity; the Eq. 32 logic goes manual)
//   torquer auto|manual                   pitch bias DEG [at TIME]
//   cancel ID                             insert TIME COMMAND...   (= COMMAND ... at TIME)
//   schedule pivot auto|off               ack
//   proc pause|resume|step|abort [NAME]   note TEXT
//   proc run NAME [KEY=VALUE...]          proc list   (issue 29: live procedures)
//   answer KEY [VALUE...]                 (the running procedure's ask/confirm prompt KEY)
//   limit NAME yellow|red VALUE|off       (an alarm limit, control/limits.hpp)
//   mark NAME                             (a named point: `rewind NAME`, `--at NAME`; issue 11)
// TIME: the one time grammar (util/time_grammar.hpp): seconds since the run start ("5400"),
// a duration since the start ("1.5h", "90m", "[Nd]HH:MM:SS"), or "+HH:MM:SS" / "+90m"
// relative to now. A line is text of at most 4096 bytes (TAB is a blank; other control
// characters are refused), and `insert` takes one command, never another insert.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "control/session.hpp"

namespace tiltops::control {

// What the language needs from the procedure engine (scripting/ implements it).
class ProcedureControl {
 public:
  virtual ~ProcedureControl() = default;
  // verb: "pause", "resume", "step", "abort". Returns a message; throws
  // std::invalid_argument when it cannot be done ("no procedure is running").
  virtual std::string ControlProcedure(const std::string& verb) = 0;
  virtual bool procedure_paused() const = 0;
  // Answers the open ask/confirm prompt `key` (empty value: the prompt's default). Returns a
  // message; throws std::invalid_argument when it cannot be done ("no prompt 'KEY' is
  // open", an answer that is not one of the choices).
  virtual std::string AnswerPrompt(const std::string& key, const std::string& value) = 0;
  // Issue 29: `proc run NAME [KEY=VALUE...]` starts a procedure beside the running ones;
  // `proc list` lists them; `proc VERB NAME` controls the one called NAME. Throw
  // std::invalid_argument when it cannot be done (this default: no live procedures here).
  virtual std::string RunProcedure(const std::string& name, const std::vector<std::string>& args);
  virtual std::string ListProcedures();
  virtual std::string ControlNamedProcedure(const std::string& verb, const std::string& name);
};

struct OperatorResult {
  bool ok = false;
  std::string message;
};

// Issue 28: how the console records an input that did not run (operator.txt, the journal's
// inputs): "# not run: LINE  (REASON)", a comment the operator language reads (a line whose
// first non-blank is '#') and does nothing with, so a replay runs what the session ran.
std::string NotRunComment(const std::string& line, const std::string& reason);
// Runs one line at the session's current time. Parse errors change nothing and return
// ok = false with the reason; lines that reach the session are recorded for replay.
OperatorResult ExecuteOperatorLine(Session& session, const std::string& line, ProcedureControl* procedures);
// Throws std::invalid_argument with the reason if the line does not parse (no effect).
void ValidateOperatorLine(const std::string& line);
// The prompt to confirm before a line that could harm the spacecraft or surprise the
// plan, empty when none is needed: out-of-family pivot steps, a torquer polarity forced
// against the automatic logic, a release while a procedure is paused.
std::string ConfirmationNeeded(const Session& session, const std::string& line, const ProcedureControl* procedures);

// `answer KEY [VALUE...]`: KEY is a word, or "double quoted" (\" and \\ inside) when it has
// blanks; VALUE is the rest of the line as typed (blanks inside kept, '#' included), trimmed.
// Returns {KEY, VALUE} for an answer line, nullopt for any other line; throws
// std::invalid_argument for an answer line that does not parse.
std::optional<std::pair<std::string, std::string>> ParseAnswerLine(const std::string& line);
// The `answer` line that gives `value` to the prompt `key` (quoting the key when needed):
// ParseAnswerLine(AnswerLine(k, v)) == {k, trimmed v}.
std::string AnswerLine(const std::string& key, const std::string& value);

// The language's word table (operator_words.cpp): one row per form of a command, with its
// syntax, what it does and an example line that parses (a test runs every example through
// ValidateOperatorLine). The console's help, its completion, `tiltops help commands` and
// docs/commands.md are made from it.
struct OperatorSyntax {
  const char* word;     // the first word: "pivot"
  const char* syntax;   // "pivot step DEG [at TIME]"
  const char* doc;      // what it does
  const char* example;  // a line of this form: "pivot step -0.1 at +00:10:00"
};
std::span<const OperatorSyntax> OperatorSyntaxTable();
std::vector<std::string> OperatorCommandWords();  // first words, for completion (the table's, in order)
std::string OperatorLanguageHelp();               // "SYNTAX   what it does", one line a row
// Issue 29: whether `line` is `proc run ...` (a headless run then hosts live procedures).
bool StartsProcedure(const std::string& line);

// TIME as above; `now` for the "+" form (util::ParseTimeTag).
double ParseTimeTag(const std::string& text, double now);

struct TimedOperatorLine {
  double t_s = 0.0;
  std::string line;
  int line_no = 0;
  bool instructor = false;  // an instructor's line (a rewind's replay of live faults)
};
// "TIME COMMAND..." per line, '#' comments, blank lines ignored. Throws
// std::invalid_argument "operator FILE:LINE: ..." on a bad time or command.
std::vector<TimedOperatorLine> LoadOperatorFile(const std::string& path);

// Issue 29: a run folder's inputs.txt, every station's lines in the order they were entered,
// "TIME ROLE LINE" with ROLE operator or instructor (TIME exact: 17 significant digits).
// The same grammar otherwise (an instructor line is a `fault ...` line, checked when it
// runs). Throws std::invalid_argument "inputs FILE:LINE: ...". `tiltops run --inputs FILE`
// replays it: operator and instructor lines at their times, in their order.
inline constexpr const char* kOperatorRole = "operator";
inline constexpr const char* kInstructorRole = "instructor";
inline constexpr const char* kInputsFileHeader =
    "# tiltops session inputs: simulated time (s since the run start), who entered the line (operator or\n"
    "# instructor) and the line as typed, in the order entered. Replay the whole session:\n"
    "#   tiltops run PROCEDURE --scenario S --seed N --inputs inputs.txt --duration T\n";
std::vector<TimedOperatorLine> LoadInputsFile(const std::string& path);

}  // namespace tiltops::control
