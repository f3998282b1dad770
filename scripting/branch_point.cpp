#include "scripting/branch_point.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "persistence/journal.hpp"
#include "persistence/journal_reader.hpp"
#include "scripting/scenario_loader.hpp"
#include "util/echo_value.hpp"
#include "util/input_file.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::scripting {
namespace {

namespace fs = std::filesystem;

using Stmt = persistence::JournalReader::Stmt;

std::string Text(sqlite3_stmt* s, int i) {
  const unsigned char* t = sqlite3_column_text(s, i);
  return t ? reinterpret_cast<const char*>(t) : "";
}

// One query over the parent's journal, opened read-only (persistence/journal_reader.hpp); an
// SQLite failure is bad input (not a journal).
class Reader {
 public:
  Reader(const std::string& what, const std::string& dir, const std::string& path)
      : db_(path, fmt::format("{} {}: session.db is not a readable tiltops journal", what, dir)) {}
  persistence::JournalReader::Stmt Prepare(const char* sql) {
    persistence::JournalReader::Stmt s = db_.Prepare(sql);
    if (!s) db_.Fail("empty statement");
    return s;
  }
  // SQLITE_ROW or SQLITE_DONE; anything else is reported.
  bool Step(sqlite3_stmt* s) { return db_.Step(s); }
  int SchemaVersion() { return db_.SchemaVersion(); }
  [[noreturn]] void Fail(const std::string& why) const { db_.Fail(why); }

 private:
  persistence::JournalReader db_;
};

double ParseStoredNumber(const std::string& text, const std::string& what, const std::string& dir,
                         const std::string& key) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(fmt::format("{} {}: the journal's run.{} must be a number, got {}", what, dir, key,
                                          util::QuoteForMessage(text)));
}

// A seed as the journal writes it (std::to_string of a 64-bit unsigned): all its digits, not
// a double's 53 bits, and nothing out of range cast (a fuzzed journal's "1e300").
std::uint64_t ParseStoredSeed(const std::string& text, const std::string& what, const std::string& dir) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec == std::errc() && end == text.data() + text.size() && !text.empty()) return v;
  throw std::invalid_argument(fmt::format("{} {}: the journal's run.seed must be a whole number from 0 to {}, got {}",
                                          what, dir, std::numeric_limits<std::uint64_t>::max(),
                                          util::QuoteForMessage(text)));
}

// A file the parent ran from (scenario, procedure, operator file), as the one reader reads it.
std::string ReadFile(const std::string& path) {
  return util::ReadInputFile(path, "file the parent run read", util::input::kOperatorFile.max_bytes, false);
}

bool LooksLikeMarkName(const std::string& s) {
  return !s.empty() && std::isalpha(static_cast<unsigned char>(s[0])) != 0;
}

}  // namespace

std::string MarkName(const std::string& line) {
  std::istringstream in(line);
  std::string verb, name, more;
  in >> verb >> name >> more;
  if (verb != "mark" || name.empty() || !more.empty()) return {};
  return name;
}

ParentRun ReadParentRun(const std::string& dir, const std::string& what) {
  if (dir.empty()) throw std::invalid_argument(what + ": needs a run folder");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw std::invalid_argument(fmt::format("{} {}: no such run folder", what, util::QuoteForMessage(dir)));
  }
  util::CheckInputDirectory(dir, what + " run folder");  // issue 26: a NUL in the name, a FIFO
  ParentRun p;
  p.dir = dir;
  p.db_path = (fs::path(dir) / "session.db").string();
  if (!fs::exists(p.db_path, ec)) {  // issue 26: one that is no regular file: the Reader names it
    throw std::invalid_argument(fmt::format(
        "{} {}: not a run folder with a session journal (no session.db; runs since issue 11 keep one)", what, dir));
  }
  Reader r(what, dir, p.db_path);
  {
    const int version = r.SchemaVersion();
    if (version != persistence::kJournalSchemaVersion) {
      throw std::invalid_argument(fmt::format("{} {}: journal schema version {}, this tiltops replays version {}", what,
                                              dir, version, persistence::kJournalSchemaVersion));
    }
  }
  bool have_hash = false, have_end = false;
  {
    Stmt s = r.Prepare("SELECT key, value FROM run");
    while (r.Step(s.get())) {
      const std::string k = Text(s.get(), 0), v = Text(s.get(), 1);
      if (k == "scenario") p.scenario_name = v;
      else if (k == "scenario_path") p.scenario_path = v;
      else if (k == "scenario_hash") p.scenario_hash = v, have_hash = true;
      else if (k == "seed") p.seed = ParseStoredSeed(v, what, dir);
      else if (k == "procedure") p.procedure = v;
      else if (k == "mode") p.mode = v;
      else if (k == "flushed_t_s") p.end_t_s = ParseStoredNumber(v, what, dir, k), have_end = true;
      else if (k == "opm_path") p.opm_path = v;
      else if (k == "opm_hash") p.opm_hash = v;
      else if (k == "instructor") p.instructor = v == "1";
      else if (k == "answers") {
        const nlohmann::json a = nlohmann::json::parse(v, nullptr, false);
        if (!a.is_array()) r.Fail("the run table's answers are not a JSON array");
        for (const nlohmann::json& kv : a) {
          if (!kv.is_array() || kv.size() != 2 || !kv[0].is_string() || !kv[1].is_string()) {
            r.Fail("the run table's answers are not [KEY, VALUE] pairs");
          }
          p.answers.emplace_back(kv[0].get<std::string>(), kv[1].get<std::string>());
        }
      }
    }
  }
  if (!have_hash || !have_end) r.Fail("the run table has no scenario_hash or flushed_t_s");
  if (p.scenario_path.empty()) {
    throw std::invalid_argument(fmt::format(
        "{} {}: the run had no scenario file (an inline test scenario): nothing to replay it from", what, dir));
  }
  Stmt in = r.Prepare("SELECT seq, t_s, line FROM inputs ORDER BY seq");
  while (r.Step(in.get())) {
    p.inputs.push_back({static_cast<long>(sqlite3_column_int64(in.get(), 0)), sqlite3_column_double(in.get(), 1),
                        Text(in.get(), 2)});
  }
  Stmt ins = r.Prepare("SELECT after_input, t_s, line FROM instructor_inputs ORDER BY seq");
  while (r.Step(ins.get())) {
    p.instructor_inputs.push_back({static_cast<long>(sqlite3_column_int64(ins.get(), 0)),
                                   sqlite3_column_double(ins.get(), 1), Text(ins.get(), 2)});
  }
  return p;
}

std::vector<JournalMark> MarksOf(const ParentRun& parent) {
  std::vector<JournalMark> marks;
  for (const JournalInput& i : parent.inputs) {
    if (std::string name = MarkName(i.line); !name.empty()) marks.push_back({std::move(name), i.t_s, i.seq});
  }
  return marks;
}

namespace {

// A file the parent ran from must still be there with the text it ran: its hash is the
// journal's `KEY_hash`, and the journal keeps the text as `KEY_text`.
void CheckSameFile(const std::string& where, const char* gone_noun, const char* changed_noun, const std::string& file,
                   const char* suffix, const ParentRun& parent, const char* key, const std::string& journal_hash) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw std::invalid_argument(fmt::format(
        "{}: the {} {}{} is gone (the journal keeps its text: tiltops journal {} --sql \"SELECT value FROM run WHERE "
        "key = '{}_text'\")",
        where, gone_noun, file, suffix, parent.dir, key));
  }
  const std::string hash = persistence::HashText(ReadFile(file));
  if (hash != journal_hash) {
    throw std::invalid_argument(fmt::format(
        "{}: {} {}{} has changed since that run (journal {}_hash {}, the file now {}): a replay would not be the "
        "same session",
        where, changed_noun, file, suffix, key, journal_hash, hash));
  }
}

}  // namespace

BranchPoint PlanBranch(const ParentRun& parent, const std::string& at, const std::string& what) {
  BranchPoint b;
  b.parent = parent;
  const std::string where = fmt::format("{} {}", what, parent.dir);
  long last_seq = 0;  // the last input replayed (marks); 0: by time
  if (at.empty()) throw std::invalid_argument(where + ": needs a time (--at 12:00:00) or a mark name");
  if (LooksLikeMarkName(at)) {
    const std::vector<JournalMark> marks = MarksOf(parent);
    const auto it = std::find_if(marks.rbegin(), marks.rend(), [&](const JournalMark& m) { return m.name == at; });
    if (it == marks.rend()) {
      std::vector<std::string> names;
      for (const JournalMark& m : marks) {
        if (std::find(names.begin(), names.end(), m.name) == names.end()) names.push_back(m.name);
      }
      throw std::invalid_argument(fmt::format(
          "{}: at {}: not a time (e.g. 12:00:00, 1.5h, 1d02:00:00) nor a mark of that run ({})", where,
          util::QuoteForMessage(at), marks.empty() ? "it has no marks" : fmt::format("marks: {}", fmt::join(names, ", "))));
    }
    b.t_s = it->t_s;
    last_seq = it->seq;
    b.label = "mark " + at;
  } else {
    try {
      b.t_s = util::ParseTimeTag(at, parent.end_t_s);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("{}: at: {}", where, e.what()));
    }
    b.label = util::FormatClock(b.t_s);
  }
  // What the parent flushed is what can be replayed (a session killed mid-way included).
  if (b.t_s > parent.end_t_s + 1e-9) {
    throw std::invalid_argument(fmt::format("{}: at {} is beyond the end of that run ({}, {:.3f} s)", where,
                                            util::QuoteForMessage(at), util::FormatClock(parent.end_t_s),
                                            parent.end_t_s));
  }
  // The scenario: the recorded file, else the same name resolved today; its text must be the
  // text the parent ran, or the replay would not be the parent's history.
  std::vector<std::string> candidates{parent.scenario_path};
  try {
    candidates.push_back(ResolveScenarioPath(parent.scenario_name));
  } catch (const std::invalid_argument&) {
  }
  std::error_code ec;
  for (const std::string& c : candidates) {
    if (!c.empty() && fs::is_regular_file(c, ec)) {
      b.scenario_file = c;
      break;
    }
  }
  CheckSameFile(where, "scenario file", "scenario", b.scenario_file.empty() ? parent.scenario_path : b.scenario_file,
                "", parent, "scenario", parent.scenario_hash);
  // The parent's orbit from an OPM (--opm): the same file, with the same text.
  if (!parent.opm_path.empty()) {
    CheckSameFile(where, "orbit file", "orbit file", parent.opm_path, " (--opm)", parent, "opm", parent.opm_hash);
  }
  if (!parent.procedure.empty() && !fs::is_regular_file(parent.procedure, ec)) {
    throw std::invalid_argument(fmt::format("{}: the run's procedure {} is gone", where, parent.procedure));
  }
  // The operator's inputs and the instructor's lines in the order they were entered: an
  // instructor line goes after the operator inputs that came before it. Before a mark: what
  // was entered before the mark; before a time: what was entered before that time.
  size_t next_instructor = 0;
  int instructor_no = 0;
  const auto instructor_lines_up_to = [&](long after_input) {
    for (; next_instructor < parent.instructor_inputs.size() &&
           parent.instructor_inputs[next_instructor].seq <= after_input;
         ++next_instructor) {
      const JournalInput& i = parent.instructor_inputs[next_instructor];
      ++instructor_no;
      const bool replayed = last_seq > 0 ? i.seq < last_seq : i.t_s < b.t_s;
      if (replayed) b.replay.push_back({i.t_s, i.line, instructor_no, true});
    }
  };
  int line_no = 0;
  for (const JournalInput& i : parent.inputs) {
    instructor_lines_up_to(i.seq - 1);
    ++line_no;
    if (auto a = control::ParseAnswerLine(i.line)) b.parent_answers.emplace_back(i.t_s, a->first);
    // Issue 28: a mark typed at the branch instant itself is the branch's too (it changes
    // nothing; without it a later `rewind NAME` in the branch would not find it).
    const bool replayed = last_seq > 0 ? i.seq <= last_seq : i.t_s < b.t_s || (i.t_s == b.t_s && !MarkName(i.line).empty());
    if (replayed) b.replay.push_back({i.t_s, i.line, line_no});
  }
  instructor_lines_up_to(std::numeric_limits<long>::max());
  return b;
}

BranchPoint PlanBranch(const std::string& dir, const std::string& at, const std::string& what) {
  return PlanBranch(ReadParentRun(dir, what), at, what);
}

std::vector<control::TimedOperatorLine> BranchOperatorLines(const BranchPoint& branch, const std::string& file,
                                                            std::vector<control::TimedOperatorLine> own) {
  for (const control::TimedOperatorLine& l : own) {
    if (l.t_s < branch.t_s) {
      throw std::invalid_argument(fmt::format(
          "operator {}:{}: {} is before the branch point {}{}: up to it the parent's inputs are replayed", file,
          l.line_no, util::FormatClock(l.t_s), util::FormatClock(branch.t_s),
          branch.label == util::FormatClock(branch.t_s) ? std::string() : " (" + branch.label + ")"));
    }
  }
  std::vector<control::TimedOperatorLine> lines = branch.replay;
  lines.insert(lines.end(), std::make_move_iterator(own.begin()), std::make_move_iterator(own.end()));
  return lines;
}

std::string BranchProcedureLine(const std::string& path) {
  if (path.empty() || path.find_first_of(" \t\r\n") != std::string::npos) {
    throw std::invalid_argument("--procedure " + util::EchoPath(path) +
                                " with --from: the path is started by the operator line `proc run PATH`, which "
                                "cannot hold a blank; move or link the file to a path without one");
  }
  return "proc run " + path;
}

std::string NextBranchDir(const std::string& dir) {
  std::string base = dir;
  while (base.size() > 1 && (base.back() == '/' || base.back() == '\\')) base.pop_back();
  std::error_code ec;
  for (int n = 1;; ++n) {
    std::string candidate = fmt::format("{}-b{}", base, n);
    if (!fs::exists(candidate, ec)) return candidate;
  }
}

std::string CheckReplay(const BranchPoint& branch, const std::string& branch_db) {
  const char* kSql = "SELECT * FROM telemetry WHERE t_s < ? ORDER BY t_s";
  auto rows = [&](const std::string& path, std::vector<std::vector<double>>& out) -> std::string {
    try {
      persistence::JournalReader db(path, path);
      Stmt stmt = db.Prepare(kSql);
      sqlite3_stmt* s = stmt.get();
      sqlite3_bind_double(s, 1, branch.t_s);
      const int n = sqlite3_column_count(s);
      while (db.Step(s)) {
        std::vector<double> row;
        for (int i = 0; i < n; ++i) {
          row.push_back(sqlite3_column_type(s, i) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(s, i));
        }
        out.push_back(std::move(row));
      }
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return {};
  };
  std::vector<std::vector<double>> parent, own;
  if (std::string e = rows(branch.parent.db_path, parent); !e.empty()) return "the replay was not checked: " + e;
  if (std::string e = rows(branch_db, own); !e.empty()) return "the replay was not checked: " + e;
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
      if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
    }
    return true;
  };
  const size_t n = std::min(parent.size(), own.size());
  for (size_t i = 0; i < n; ++i) {
    if (!same(parent[i], own[i])) {
      return fmt::format(
          "the replay diverged from {} at {}: that run had inputs its journal does not hold (a journal from "
          "before --answer, --opm and --instructor were journaled, or another tiltops?); this branch is not its "
          "history",
          branch.parent.dir, util::FormatClock(own[i].empty() ? 0.0 : own[i][0]));
    }
  }
  if (parent.size() != own.size()) {
    return fmt::format("the replay has {} minute rows of telemetry before {}, {} has {}", own.size(),
                       util::FormatClock(branch.t_s), branch.parent.dir, parent.size());
  }
  return {};
}

std::string BranchEventText(const BranchPoint& branch) {
  // The operator's log: their inputs only (the instructor's lines are the instructor's record).
  const auto operator_inputs = std::count_if(branch.replay.begin(), branch.replay.end(),
                                             [](const control::TimedOperatorLine& l) { return !l.instructor; });
  return fmt::format("branch of {} at {} ({}): {} parent input(s) replayed; from here on this run's own",
                     branch.parent.dir, util::FormatClock(branch.t_s), branch.label, operator_inputs);
}

nlohmann::ordered_json BranchSummary(const BranchPoint& branch) {
  nlohmann::ordered_json j;
  j["parent"] = branch.parent.dir;
  j["parent_scenario_hash"] = branch.parent.scenario_hash;
  j["t_s"] = branch.t_s;
  j["at"] = branch.label;
  const auto instructor = std::count_if(branch.replay.begin(), branch.replay.end(),
                                        [](const control::TimedOperatorLine& l) { return l.instructor; });
  j["inputs_replayed"] = static_cast<std::ptrdiff_t>(branch.replay.size()) - instructor;
  j["instructor_lines_replayed"] = instructor;
  return j;
}

}  // namespace tiltops::scripting
