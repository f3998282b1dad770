#include "control/operator_language.hpp"

#include <fmt/format.h>
#include "control/instructor_language.hpp"  // issue 29: inputs.txt
#include "control/limits_table.hpp"  // issue 28
#include "control/orbit_knowledge.hpp"  // issue 13

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "sim/units.hpp"
#include "util/input_file.hpp"
#include "util/number.hpp"
#include "util/time_grammar.hpp"
#include "util/echo_value.hpp"

namespace tiltops::control {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::string text = line.substr(0, line.find('#'));
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The operator's numbers, by the one parse-and-bound path (util/number.hpp). The ranges are
// what a line can mean at all; the session then checks a command against the spacecraft
// (pivot travel, rate limit, pulse gap) when it is queued.
const util::Field kPivotStepField{"pivot step", "deg", -180.0, 180.0};  // twice the travel of a pivot ≤ 90 deg
const util::Field kPitchBiasField{"pitch bias", "deg", -90.0, 90.0};
const util::Field kRateField{"rate", "deg/s", -10.0, 10.0};
const util::Field kTauField{"tau", "s", 0.0, 86400.0, "", /*min_open=*/true};
const util::Field kLimitField{"limit value", "(the limit's unit)", -1e9, 1e9};

double ParseNumber(const std::string& s, const util::Field& field) { return util::ParseNumber(s, field); }

// Operator lines are short text typed at a terminal or read from a file. Longer lines and
// control characters are refused before parsing: a NUL would cut the line where it is
// recorded (operator.txt), so the replay would differ from what was executed.
constexpr std::size_t kMaxLineBytes = 4096;

void CheckLineText(const std::string& line) {
  if (line.size() > kMaxLineBytes) {
    throw std::invalid_argument(fmt::format("line is {} bytes long; operator lines are at most {}", line.size(), kMaxLineBytes));
  }
  for (std::size_t i = 0; i < line.size(); ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    if ((c < 0x20 && c != '\t') || c == 0x7f) {
      throw std::invalid_argument(fmt::format("control character \\x{:02x} at column {} (operator lines are text)", c, i + 1));
    }
  }
}

// "17" or "#17": a command id from 1 to INT_MAX.
int ParseCommandId(const std::string& word) {
  const std::string id = !word.empty() && word[0] == '#' ? word.substr(1) : word;
  int n = 0;
  const auto [ptr, ec] = std::from_chars(id.data(), id.data() + id.size(), n);
  if (id.empty() || ec != std::errc() || ptr != id.data() + id.size() || n < 1) {
    throw std::invalid_argument(fmt::format("command id must be a whole number from 1 to {}, got {}",
                                            std::numeric_limits<int>::max(), util::QuoteForMessage(word)));
  }
  return n;
}

// A parsed line: what it does, without doing it.
struct Parsed {
  enum class Verb { kHold, kRelease, kCommand, kTorquerMode, kCancel, kSchedule, kAck, kProc, kProcRun, kProcList, kNote, kAnswer, kOrbitUpdate, kLimit, kLimitList, kMark, kComment } verb;
  std::vector<Axis> axes;
  CommandRequest request;
  bool torquer_auto = false;
  int cancel_id = 0;
  bool schedule_on = false;
  std::string text;  // proc verb, note text, answer value
  std::string key;   // answer: the prompt's key
  LimitId limit = kLimRollErr;            // limit: which, at which level, to what
  AlarmLevel limit_level = AlarmLevel::kYellow;
  double limit_value = 0.0;
  std::vector<std::string> args;  // proc run: KEY=VALUE
};

constexpr const char* kBlanks = " \t\r\n";

// `answer KEY [VALUE...]` from the raw line (not Split: a value keeps its blanks and '#').
// `rest` is what follows the verb.
std::pair<std::string, std::string> ParseAnswerRest(const std::string& rest) {
  size_t i = rest.find_first_not_of(kBlanks);
  if (i == std::string::npos) throw std::invalid_argument("answer needs the prompt's key, e.g. answer go yes");
  std::string key;
  if (rest[i] == '"') {
    bool closed = false;
    for (++i; i < rest.size(); ++i) {
      const char c = rest[i];
      if (c == '\\' && i + 1 < rest.size() && (rest[i + 1] == '"' || rest[i + 1] == '\\')) {
        key += rest[++i];
      } else if (c == '"') {
        closed = true;
        ++i;
        break;
      } else {
        key += c;
      }
    }
    if (!closed) throw std::invalid_argument("answer: the quoted key has no closing '\"'");
    if (i < rest.size() && std::string_view(kBlanks).find(rest[i]) == std::string_view::npos) {
      throw std::invalid_argument("answer: a blank must follow the quoted key");
    }
    if (key.empty()) throw std::invalid_argument("answer: the key is empty");
  } else {
    const size_t end = std::min(rest.find_first_of(kBlanks, i), rest.size());
    key = rest.substr(i, end - i);
    i = end;
  }
  std::string value;
  if (const size_t b = rest.find_first_not_of(kBlanks, i); b != std::string::npos) {
    value = rest.substr(b, rest.find_last_not_of(kBlanks) + 1 - b);
  }
  return {key, value};
}

bool NeedsQuotes(const std::string& key) {
  return key.empty() || key[0] == '"' || key.find_first_of(kBlanks) != std::string::npos;
}

std::vector<Axis> ParseAxes(const std::vector<std::string>& w, size_t i) {
  if (i >= w.size()) throw std::invalid_argument(w[0] + " needs an axis: pivot, pitch, torquer or all");
  if (i + 1 < w.size()) throw std::invalid_argument("unexpected '" + w[i + 1] + "' after " + w[0] + " " + w[i]);
  if (w[i] == "all") return {Axis::kPitch, Axis::kPivot, Axis::kTorquer};
  if (auto a = ParseAxis(w[i])) return {*a};
  throw std::invalid_argument("unknown axis '" + w[i] + "' (pivot, pitch, torquer or all)");
}

// Options "at TIME", "rate X|auto", "tau S" from position i on.
void ParseOptions(const std::vector<std::string>& w, size_t i, CommandRequest& r, double now, bool allow_rate) {
  for (; i < w.size(); i += 2) {
    if (i + 1 >= w.size()) throw std::invalid_argument(util::EchoValue(w[i]) + " needs a value");
    const std::string& key = w[i];
    const std::string& val = w[i + 1];
    if (key == "at") {
      r.t_tag = ParseTimeTag(val, now);
    } else if (allow_rate && key == "rate") {
      if (val == "auto") {
        r.closed_loop = true;
      } else {
        r.rate = ParseNumber(val, kRateField) * kDegToRad;
        r.closed_loop = false;
      }
    } else if (allow_rate && key == "tau") {
      r.tau = ParseNumber(val, kTauField);
    } else {
      throw std::invalid_argument("unknown option " + util::EchoValue(key));
    }
  }
}

Parsed Parse(const std::string& line, double now) {
  CheckLineText(line);
  Parsed p{};
  if (const size_t b = line.find_first_not_of(kBlanks); b != std::string::npos && line[b] == '#') {
    p.verb = Parsed::Verb::kComment;  // issue 28: a recorded input that did not run (NotRunComment)
    return p;
  }
  const std::vector<std::string> w = Split(line);
  if (w.empty()) throw std::invalid_argument("empty command");
  p.request.source = CommandSource::kOperator;
  p.request.origin = "operator";
  const std::string& v = w[0];
  if (v == "hold" || v == "release") {
    p.verb = v == "hold" ? Parsed::Verb::kHold : Parsed::Verb::kRelease;
    p.axes = ParseAxes(w, 1);
  } else if (v == "pivot" || v == "pivot_step" || v == "pivot_pair") {
    std::string what = v == "pivot" ? (w.size() > 1 ? w[1] : "") : v.substr(6);
    const size_t next = v == "pivot" ? 2 : 1;
    p.verb = Parsed::Verb::kCommand;
    if (what == "step") {
      if (w.size() <= next) throw std::invalid_argument("pivot step needs an angle in degrees, e.g. pivot step -0.1");
      p.request.kind = CommandKind::kPivotStep;
      p.request.value = ParseNumber(w[next], kPivotStepField) * kDegToRad;
      ParseOptions(w, next + 1, p.request, now, false);
    } else if (what == "pair") {
      p.request.kind = CommandKind::kPivotPair;
      p.request.closed_loop = true;
      ParseOptions(w, next, p.request, now, true);
    } else {
      throw std::invalid_argument("pivot needs 'step DEG' or 'pair [rate DEG_S|auto] [tau S]'");
    }
  } else if (v == "torquer") {
    if (w.size() != 2 && !(w.size() == 4 && w[2] == "at")) {
      throw std::invalid_argument("torquer needs one of +, -, 0, auto, manual");
    }
    const std::string& a = w[1];
    if (a == "auto" || a == "manual") {
      if (w.size() != 2) throw std::invalid_argument("torquer " + a + " takes no time tag");
      p.verb = Parsed::Verb::kTorquerMode;
      p.torquer_auto = a == "auto";
    } else if (a == "+" || a == "+1" || a == "-" || a == "-1" || a == "0" || a == "off") {
      p.verb = Parsed::Verb::kCommand;
      p.request.kind = CommandKind::kTorquer;
      p.request.polarity = (a[0] == '+') ? 1 : (a[0] == '-') ? -1 : 0;
      ParseOptions(w, 2, p.request, now, false);
    } else {
      throw std::invalid_argument("torquer needs one of +, -, 0, auto, manual; got " + util::EchoValue(a));
    }
  } else if (v == "pitch" || v == "pitch_bias") {
    const size_t next = v == "pitch" ? 2 : 1;
    if (v == "pitch" && (w.size() < 2 || w[1] != "bias")) throw std::invalid_argument("pitch needs 'bias DEG'");
    if (w.size() <= next) throw std::invalid_argument("pitch bias needs an angle in degrees");
    p.verb = Parsed::Verb::kCommand;
    p.request.kind = CommandKind::kPitchBias;
    p.request.value = ParseNumber(w[next], kPitchBiasField) * kDegToRad;
    ParseOptions(w, next + 1, p.request, now, false);
  } else if (v == "cancel") {
    if (w.size() != 2) throw std::invalid_argument("cancel needs a command id, e.g. cancel 17");
    p.verb = Parsed::Verb::kCancel;
    p.cancel_id = ParseCommandId(w[1]);
  } else if (v == "insert") {
    if (w.size() < 3) throw std::invalid_argument("insert needs a time and a command, e.g. insert +00:30:00 pivot_pair");
    // One level only: an insert inside an insert has no meaning (and 12,000 of them in one
    // line would recurse 12,000 deep).
    if (w[2] == "insert") throw std::invalid_argument("insert takes one spacecraft command, not another insert");
    std::string rest;
    for (size_t i = 2; i < w.size(); ++i) rest += w[i] + " ";
    Parsed inner = Parse(rest, now);
    if (inner.verb != Parsed::Verb::kCommand) throw std::invalid_argument("insert takes a spacecraft command (pivot, torquer, pitch)");
    inner.request.t_tag = ParseTimeTag(w[1], now);
    return inner;
  } else if (v == "schedule") {
    if (w.size() != 3 || w[1] != "pivot" || (w[2] != "auto" && w[2] != "off")) {
      throw std::invalid_argument("schedule needs 'pivot auto' or 'pivot off'");
    }
    p.verb = Parsed::Verb::kSchedule;
    p.schedule_on = w[2] == "auto";
  } else if (v == "ack") {  // issue 28: `ack` every alarm, `ack ID` one
    if (w.size() > 2) throw std::invalid_argument("ack takes at most an alarm id, e.g. ack or ack 3");
    p.verb = Parsed::Verb::kAck;
    if (w.size() == 2) p.cancel_id = ParseCommandId(w[1]);
  } else if (v == "proc") {
    // issue 29: proc run NAME [KEY=VALUE...] | proc list | proc pause|resume|step|abort [NAME]
    const std::string usage = "proc needs run NAME [KEY=VALUE...], list, or pause|resume|step|abort [NAME]";
    const std::string what = w.size() > 1 ? w[1] : "";
    if (what == "run") {
      if (w.size() < 3) throw std::invalid_argument("proc run needs a procedure, e.g. proc run pivot_anomaly");
      p.verb = Parsed::Verb::kProcRun;
      p.text = w[2];
      for (size_t i = 3; i < w.size(); ++i) {
        const size_t eq = w[i].find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == w[i].size()) {
          throw std::invalid_argument("proc run " + w[2] + ": argument " + util::EchoValue(w[i]) +
                                      " must be KEY=VALUE (a param() of the procedure)");
        }
        p.args.push_back(w[i]);
      }
    } else if (what == "list") {
      if (w.size() != 2) throw std::invalid_argument("proc list takes nothing after it");
      p.verb = Parsed::Verb::kProcList;
    } else if (what == "pause" || what == "resume" || what == "step" || what == "abort") {
      if (w.size() > 3) throw std::invalid_argument("proc " + what + " takes at most a procedure's name");
      p.verb = Parsed::Verb::kProc;
      p.text = what;
      if (w.size() == 3) p.key = w[2];
    } else {
      throw std::invalid_argument(what.empty() ? usage : usage + ", got " + util::EchoValue(what));
    }
  } else if (v == "answer") {
    const size_t b = line.find_first_not_of(kBlanks);
    auto [key, value] = ParseAnswerRest(line.substr(b + v.size()));
    p.verb = Parsed::Verb::kAnswer;
    p.key = std::move(key);
    p.text = std::move(value);
  } else if (v == "orbit") {  // issue 13
    if (w.size() != 3 || w[1] != "update") throw std::invalid_argument("orbit needs 'update FILE.opm'");
    p.verb = Parsed::Verb::kOrbitUpdate;
    p.text = w[2];
  } else if (v == "limit") {
    // limit NAME yellow|red VALUE|off   (VALUE in the limit's unit: deg, N·m·s, s)
    // limit, limit list, limit NAME: the table (issue 28, control/limits_table.hpp)
    if (w.size() <= 2) {
      p.verb = Parsed::Verb::kLimitList;
      if (w.size() == 2 && w[1] != "list") {
        const auto id = FindLimit(w[1]);
        if (!id) throw std::invalid_argument("unknown limit '" + w[1] + "' (" + LimitNames() + ")");
        p.limit = *id;
        p.text = w[1];
      }
      return p;
    }
    if (w.size() != 4) throw std::invalid_argument("limit needs NAME yellow|red VALUE|off, e.g. limit yaw_err red 0.4");
    const auto id = FindLimit(w[1]);
    if (!id) throw std::invalid_argument("unknown limit '" + w[1] + "' (" + LimitNames() + ")");
    if (w[2] != "yellow" && w[2] != "red") throw std::invalid_argument("limit " + w[1] + ": the level must be yellow or red, got " + util::EchoValue(w[2]));
    p.verb = Parsed::Verb::kLimit;
    p.limit = *id;
    p.limit_level = w[2] == "red" ? AlarmLevel::kRed : AlarmLevel::kYellow;
    p.limit_value = w[3] == "off" ? std::numeric_limits<double>::quiet_NaN() : ParseNumber(w[3], kLimitField);
  } else if (v == "mark") {  // issue 11: an instructor's named point to rewind to
    if (w.size() != 2) throw std::invalid_argument("mark needs one name, e.g. mark before-node");
    const std::string& n = w[1];
    const bool ok = n.size() <= 64 && std::isalpha(static_cast<unsigned char>(n[0])) != 0 &&
                    std::all_of(n.begin(), n.end(), [](char c) {
                      return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '_' || c == '.';
                    });
    if (!ok) throw std::invalid_argument("mark: the name must start with a letter, then letters, digits, - _ . (at most 64), got " + util::EchoValue(n));
    p.verb = Parsed::Verb::kMark;
    p.text = n;
  } else if (v == "note") {
    p.verb = Parsed::Verb::kNote;
    p.text = line.substr(line.find("note") + 4);
    if (p.text.find_first_not_of(' ') == std::string::npos) throw std::invalid_argument("note needs a text");
    p.text = p.text.substr(p.text.find_first_not_of(' '));
  } else if (v == "fault") {  // issue 11: control/instructor_language.hpp
    throw std::invalid_argument("fault is an instructor command (start tiltops --instructor; a scenario schedules faults with faults = {...})");
  } else {
    throw std::invalid_argument("unknown command " + util::EchoValue(v) + " (type ? or help for the list)");
  }
  return p;
}

}  // namespace

double ParseTimeTag(const std::string& text, double now) { return util::ParseTimeTag(text, now); }

std::string NotRunComment(const std::string& line, const std::string& reason) {
  std::string out = "# not run: ";
  const auto add = [&out](const std::string& text, size_t max) {
    size_t n = 0;
    for (const char c : text) {
      if (n++ == max) {
        out += fmt::format("... ({} bytes)", text.size());
        break;
      }
      const auto u = static_cast<unsigned char>(c);
      out += (u < 0x20 || u == 0x7f) ? '?' : c;  // a comment is a line of text too
    }
  };
  add(line, 100);
  out += "  (";
  add(reason, 100);
  out += ")";
  return out;
}

void ValidateOperatorLine(const std::string& line) { (void)Parse(line, 0.0); }

OperatorResult ExecuteOperatorLine(Session& session, const std::string& line, ProcedureControl* procedures) {
  Parsed p;
  try {
    p = Parse(line, session.time());
    if ((p.verb == Parsed::Verb::kProc || p.verb == Parsed::Verb::kAnswer || p.verb == Parsed::Verb::kProcList ||
         p.verb == Parsed::Verb::kProcRun) && procedures == nullptr) {
      throw std::invalid_argument("no procedure is running");
    }
  } catch (const std::invalid_argument& e) {
    return {false, e.what()};
  }
  session.RecordOperatorInput(line);
  const CommandSource op = CommandSource::kOperator;
  switch (p.verb) {
    case Parsed::Verb::kHold:
      for (Axis a : p.axes) session.Hold(a, op, "operator");
      return {true, "held " + std::string(p.axes.size() == 3 ? "all axes" : ToString(p.axes[0]))};
    case Parsed::Verb::kRelease: {
      const bool any_held = std::any_of(p.axes.begin(), p.axes.end(), [&](Axis a) { return session.held(a); });
      for (Axis a : p.axes) session.Release(a, op, "operator");
      const std::string what = p.axes.size() == 3 ? "all axes" : std::string(ToString(p.axes[0]));
      if (!any_held) return {true, (p.axes.size() == 3 ? "no axis is" : what + " is not") + std::string(" held: nothing to release")};
      return {true, "released " + what};
    }
    case Parsed::Verb::kCommand: {
      if (p.request.kind == CommandKind::kTorquer) {
        // A forced polarity takes the torquer out of the automatic logic.
        session.SetTorquerAuto(false, op, "operator");
      }
      p.request.check_predicted = true;  // an operator hears of a doomed command when typing it
      const SubmitResult r = session.Submit(p.request);
      return {r.ok, r.ok ? r.message : "rejected: " + r.message};
    }
    case Parsed::Verb::kTorquerMode:
      session.SetTorquerAuto(p.torquer_auto, op, "operator");
      return {true, p.torquer_auto ? "torquer automatic" : "torquer manual"};
    case Parsed::Verb::kCancel: {
      const SubmitResult r = session.Cancel(p.cancel_id, op, "operator");
      return {r.ok, r.message};
    }
    case Parsed::Verb::kSchedule:
      session.SetPivotAutoschedule(p.schedule_on, op, "operator");
      return {true, p.schedule_on ? "ground loop schedules pivot pairs" : "ground loop pivot schedule off"};
    case Parsed::Verb::kAck: {
      if (p.cancel_id > 0) {
        if (!session.AcknowledgeAlarm(p.cancel_id)) {
          return {false, fmt::format("no unacknowledged alarm {} (the board: Limits view or :limit)", p.cancel_id)};
        }
        return {true, fmt::format("alarm {} acknowledged", p.cancel_id)};
      }
      const int n = session.AcknowledgeAlarms();
      return {true, fmt::format("{} alarm(s) acknowledged", n)};
    }
    case Parsed::Verb::kProc:
      try {
        return {true, p.key.empty() ? procedures->ControlProcedure(p.text) : procedures->ControlNamedProcedure(p.text, p.key)};
      } catch (const std::invalid_argument& e) {
        session.Log(EventKind::kError, "operator", std::string("proc ") + p.text + ": " + e.what());
        return {false, e.what()};
      }
    case Parsed::Verb::kProcRun:  // issue 29
      try {
        return {true, procedures->RunProcedure(p.text, p.args)};
      } catch (const std::invalid_argument& e) {
        session.Log(EventKind::kError, "operator", "proc run " + p.text + ": " + e.what());
        return {false, e.what()};
      }
    case Parsed::Verb::kProcList:
      try {
        return {true, procedures->ListProcedures()};
      } catch (const std::invalid_argument& e) {
        return {false, e.what()};
      }
    case Parsed::Verb::kOrbitUpdate:  // issue 13
      try {
        return {true, UpdateOrbitKnowledgeFromOpmFile(session, p.text, "operator")};
      } catch (const std::invalid_argument& e) {
        session.Log(EventKind::kError, "operator", std::string("orbit update: ") + e.what());
        return {false, e.what()};
      }
    case Parsed::Verb::kLimitList:
      return {true, LimitTableText(LimitTable(session), p.text.empty() ? std::nullopt : std::optional(p.limit))};
    case Parsed::Verb::kLimit:
      try {
        session.SetLimit(p.limit, p.limit_level, p.limit_value, "operator");
        return {true, session.limits().Describe(p.limit)};
      } catch (const std::invalid_argument& e) {
        return {false, e.what()};
      }
    case Parsed::Verb::kMark:  // issue 11: the recorded input is the mark (scripting/branch_point.cpp reads it)
      return {true, "mark " + p.text + " at " + util::FormatClock(session.time()) + " (rewind " + p.text + " comes back here)"};
    case Parsed::Verb::kComment: return {true, "comment"};
    case Parsed::Verb::kNote:
      session.Log(EventKind::kOperator, "operator", "note: " + p.text);
      return {true, "noted"};
    case Parsed::Verb::kAnswer:
      try {
        return {true, procedures->AnswerPrompt(p.key, p.text)};
      } catch (const std::invalid_argument& e) {
        session.Log(EventKind::kError, "operator", "answer " + p.key + ": " + e.what());
        return {false, e.what()};
      }
  }
  return {false, "unhandled"};
}

std::string ConfirmationNeeded(const Session& session, const std::string& line, const ProcedureControl* procedures) {
  Parsed p;
  try {
    p = Parse(line, session.time());
  } catch (const std::invalid_argument&) {
    return {};
  }
  // A command the session would refuse at once is not worth a question: it is refused.
  if (p.verb == Parsed::Verb::kCommand && !session.ValidateRequest(p.request).empty()) return {};
  if (p.verb == Parsed::Verb::kCommand && p.request.kind == CommandKind::kPivotStep) {
    // In family: no bigger than the largest step the daily plan makes (≈ 0.3°).
    if (std::abs(p.request.value) > 0.5 * kDegToRad) {
      return fmt::format("pivot step {:+.2f} deg is out of family (plan steps are < 0.5 deg). Send it?",
                         p.request.value * kRadToDeg);
    }
  }
  if (p.verb == Parsed::Verb::kCommand && p.request.kind == CommandKind::kTorquer && session.torquer_auto() &&
      p.request.polarity != session.torquer_logic().polarity()) {
    return fmt::format("torquer {:+d} is against the automatic yaw logic (which wants {:+d}). Force it?",
                       p.request.polarity, session.torquer_logic().polarity());
  }
  if (p.verb == Parsed::Verb::kRelease && procedures != nullptr && procedures->procedure_paused()) {
    return "a procedure is paused: releasing lets automatic commands run without it. Release?";
  }
  return {};
}

std::optional<std::pair<std::string, std::string>> ParseAnswerLine(const std::string& line) {
  const Parsed p = Parse(line, 0.0);
  if (p.verb != Parsed::Verb::kAnswer) return std::nullopt;
  return std::make_pair(p.key, p.text);
}

std::string AnswerLine(const std::string& key, const std::string& value) {
  std::string line = "answer ";
  if (NeedsQuotes(key)) {
    line += '"';
    for (const char c : key) {
      if (c == '"' || c == '\\') line += '\\';
      line += c;
    }
    line += '"';
  } else {
    line += key;
  }
  const size_t b = value.find_first_not_of(kBlanks);
  if (b != std::string::npos) line += " " + value.substr(b, value.find_last_not_of(kBlanks) + 1 - b);
  return line;
}

bool StartsProcedure(const std::string& line) {
  try {
    return Parse(line, 0.0).verb == Parsed::Verb::kProcRun;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

std::string ProcedureControl::RunProcedure(const std::string& name, const std::vector<std::string>&) {
  throw std::invalid_argument("cannot start " + util::EchoValue(name) + ": live procedures are not available here");
}
std::string ProcedureControl::ListProcedures() { throw std::invalid_argument("no procedure is running"); }
std::string ProcedureControl::ControlNamedProcedure(const std::string& verb, const std::string&) {
  return ControlProcedure(verb);
}

// OperatorCommandWords and OperatorLanguageHelp: operator_words.cpp, from the word table.

namespace {

// The one grammar of a file of timed lines: "TIME [ROLE] LINE" per line, '#' comments and
// blank lines ignored, times never going backwards. `role_tagged`: an inputs.txt (ROLE is
// operator or instructor); else an operator file (every line the operator's).
std::vector<TimedOperatorLine> LoadTimedLines(const std::string& path, bool role_tagged) {
  const char* what = role_tagged ? "inputs" : "operator";
  std::istringstream in(util::ReadInputFile(path, util::input::kOperatorFile));  // issue 26
  std::vector<TimedOperatorLine> lines;
  std::string text;
  int n = 0;
  double last = 0.0;
  constexpr const char* kFileBlanks = " \t\r";
  while (std::getline(in, text)) {
    ++n;
    try {
      const size_t b = text.find_first_not_of(kFileBlanks);
      if (b == std::string::npos || text[b] == '#') continue;
      text = text.substr(b, text.find_last_not_of(kFileBlanks) + 1 - b);
      CheckLineText(text);
      size_t sp = text.find_first_of(kFileBlanks);
      if (sp == std::string::npos) {
        throw std::invalid_argument(role_tagged ? "expected 'TIME operator|instructor LINE'" : "expected 'TIME COMMAND'");
      }
      TimedOperatorLine l;
      l.line_no = n;
      const std::string tag = text.substr(0, sp);
      std::string rest = text.substr(text.find_first_not_of(kFileBlanks, sp));  // ends in a non-blank
      if (tag[0] == '+') throw std::invalid_argument("relative time tags are not allowed in a file");
      l.t_s = ParseTimeTag(tag, 0.0);
      if (role_tagged) {
        sp = rest.find_first_of(kFileBlanks);
        const std::string role = rest.substr(0, sp);
        if (role != kOperatorRole && role != kInstructorRole) {
          throw std::invalid_argument(fmt::format("the role after the time must be {} or {}, got {}", kOperatorRole,
                                                  kInstructorRole, util::EchoValue(role)));
        }
        if (sp == std::string::npos) throw std::invalid_argument(fmt::format("expected a line after the role {}", role));
        l.instructor = role == kInstructorRole;
        rest = rest.substr(rest.find_first_not_of(kFileBlanks, sp));
      }
      l.line = std::move(rest);
      if (l.instructor) {
        if (!IsInstructorLine(l.line)) throw std::invalid_argument("an instructor line is a `fault ...` line");
      } else {
        ValidateOperatorLine(l.line);
      }
      if (l.t_s < last) {
        throw std::invalid_argument(fmt::format("time tags must not go backwards ({} after {})", util::FormatClock(l.t_s),
                                                util::FormatClock(last)));
      }
      last = l.t_s;
      lines.push_back(l);
    } catch (const std::exception& e) {
      throw std::invalid_argument(fmt::format("{} {}:{}: {}", what, path, n, e.what()));
    }
  }
  return lines;
}

}  // namespace

std::vector<TimedOperatorLine> LoadOperatorFile(const std::string& path) { return LoadTimedLines(path, false); }

std::vector<TimedOperatorLine> LoadInputsFile(const std::string& path) { return LoadTimedLines(path, true); }

}  // namespace tiltops::control
