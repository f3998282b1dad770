// `tiltops check`: static checks of a procedure without running it: syntax, command names
// and arguments, channels, axes, libraries and sandbox names. What it knows of the API comes
// from the binding files' own tables (procedure_api.hpp: ApiTables, CommandSpecs).
#include <lua.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/operator_language.hpp"
#include "control/session.hpp"
#include "scripting/procedure_api.hpp"
#include "scripting/procedure_engine.hpp"
#include "scripting/source_file.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/units.hpp"
#include "util/echo_value.hpp"

namespace tiltops::scripting {
namespace {

namespace fs = std::filesystem;

// --------------------------------------------------------------------------- a Lua tokenizer

struct Token {
  enum Kind { kName, kString, kNumber, kSymbol, kEnd } kind = kEnd;
  std::string text;  // names, symbols, number text; the decoded value of strings
  int line = 0;
};

// Enough of Lua's lexer for static checks: names, strings (short and long), numbers,
// symbols; comments skipped. The source has already passed luaL_loadbuffer.
std::vector<Token> Tokenize(const std::string& s) {
  std::vector<Token> out;
  size_t i = 0;
  int line = 1;
  auto long_bracket = [&](size_t at) -> int {  // level of "[==[" at `at`, or -1
    if (at >= s.size() || s[at] != '[') return -1;
    size_t j = at + 1;
    int level = 0;
    while (j < s.size() && s[j] == '=') ++level, ++j;
    return j < s.size() && s[j] == '[' ? level : -1;
  };
  auto skip_long = [&](size_t at, int level, std::string* text) {
    size_t j = at + static_cast<size_t>(level) + 2;
    const std::string close = "]" + std::string(static_cast<size_t>(level), '=') + "]";
    const size_t end = s.find(close, j);
    const size_t stop = end == std::string::npos ? s.size() : end;
    if (j < s.size() && s[j] == '\n') ++j, ++line;  // a first newline is skipped
    for (size_t k = j; k < stop; ++k) {
      if (s[k] == '\n') ++line;
    }
    if (text != nullptr) *text = s.substr(j, stop - j);
    return end == std::string::npos ? s.size() : end + close.size();
  };
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '-' && i + 1 < s.size() && s[i + 1] == '-') {
      const int level = long_bracket(i + 2);
      if (level >= 0) {
        i = skip_long(i + 2, level, nullptr);
      } else {
        while (i < s.size() && s[i] != '\n') ++i;
      }
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      size_t j = i;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
      out.push_back({Token::kName, s.substr(i, j - i), line});
      i = j;
    } else if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])))) {
      size_t j = i;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '.' ||
                              ((s[j] == '+' || s[j] == '-') && (s[j - 1] == 'e' || s[j - 1] == 'E' || s[j - 1] == 'p' || s[j - 1] == 'P')))) {
        ++j;
      }
      out.push_back({Token::kNumber, s.substr(i, j - i), line});
      i = j;
    } else if (c == '"' || c == '\'') {
      std::string text;
      size_t j = i + 1;
      const int start = line;
      while (j < s.size() && s[j] != c) {
        if (s[j] == '\\' && j + 1 < s.size()) {
          const char e = s[j + 1];
          switch (e) {
            case 'n': text += '\n'; break;
            case 't': text += '\t'; break;
            case '\n': text += '\n'; ++line; break;
            default: text += e; break;
          }
          j += 2;
        } else {
          if (s[j] == '\n') ++line;
          text += s[j++];
        }
      }
      out.push_back({Token::kString, text, start});
      i = j + 1;
    } else if (c == '[' && long_bracket(i) >= 0) {
      std::string text;
      const int start = line;
      i = skip_long(i, long_bracket(i), &text);
      out.push_back({Token::kString, text, start});
    } else {
      static const char* const kMulti[] = {"...", "..", "==", "~=", "<=", ">=", "::", "//", "<<", ">>"};
      std::string sym(1, c);
      for (const char* m : kMulti) {
        if (s.compare(i, std::strlen(m), m) == 0) {
          sym = m;
          break;
        }
      }
      out.push_back({Token::kSymbol, sym, line});
      i += sym.size();
    }
  }
  out.push_back({Token::kEnd, "", line});
  return out;
}

bool IsSym(const Token& t, const char* s) { return t.kind == Token::kSymbol && t.text == s; }
bool IsName(const Token& t, const char* s) { return t.kind == Token::kName && t.text == s; }

// --------------------------------------------------------------------------- check

// A literal argument value of a table constructor: number, string or boolean.
struct Literal {
  enum Kind { kNone, kNumber, kString, kBool } kind = kNone;
  double number = 0.0;
  std::string text;
  bool boolean = false;
};

// The validation the session itself does, on a scratch session of the default scenario.
class ScratchValidator {
 public:
  ScratchValidator() {
    try {
      session_ = std::make_unique<control::Session>(LoadScenarioFile(DefaultScenarioPath()));
    } catch (const std::exception&) {
      session_.reset();
    }
  }
  // The reason the session would reject the request, empty if it accepts it.
  std::string Validate(const control::CommandRequest& r) {
    if (!session_) return {};
    const control::SubmitResult res = session_->Submit(r);
    if (res.ok) session_->Cancel(res.id, control::CommandSource::kProcedure, "check");
    return res.ok ? std::string() : res.message;
  }

 private:
  std::unique_ptr<control::Session> session_;
};

class Checker {
 public:
  Checker(std::string path, std::vector<std::string>& problems, std::set<std::string>& seen)
      : path_(std::move(path)), problems_(problems), seen_(seen) {}

  void Run() {
    std::string source;
    try {
      source = ReadSourceFile(path_);
    } catch (const std::exception& e) {
      Problem(0, e.what());
      return;
    }
    {
      LuaStatePtr L = NewLuaState(64u << 20);
      if (LoadText(L.get(), source, "@" + path_) != LUA_OK) {
        problems_.push_back(ToMessage(L.get(), -1));
        return;
      }
    }
    toks_ = Tokenize(source);
    CollectLocals();
    for (size_t i = 0; i + 1 < toks_.size(); ++i) CheckAt(i);
  }

 private:
  void Problem(int line, const std::string& text) {
    problems_.push_back(line > 0 ? path_ + ":" + std::to_string(line) + ": " + text : path_ + ": " + text);
  }

  const Token& T(size_t i) const { return toks_[std::min(i, toks_.size() - 1)]; }

  // Names declared anywhere as locals, parameters or loop variables: a file that shadows an
  // API name is not checked for that name (no scopes: fewer false alarms, never more).
  void CollectLocals() {
    auto names_from = [&](size_t j) {
      for (; T(j).kind == Token::kName; j += 2) {
        locals_.insert(T(j).text);
        if (!IsSym(T(j + 1), ",")) break;
      }
    };
    for (size_t i = 0; i + 1 < toks_.size(); ++i) {
      if (IsName(T(i), "local")) names_from(IsName(T(i + 1), "function") ? i + 2 : i + 1);
      if (IsName(T(i), "for")) names_from(i + 1);
      if (IsName(T(i), "function")) {
        size_t j = i + 1;
        while (T(j).kind == Token::kName || IsSym(T(j), ".") || IsSym(T(j), ":")) ++j;
        if (IsSym(T(j), "(")) names_from(j + 1);
      }
    }
  }

  // A name used as a global: not a field (a.b, a:b), not a declaration or a key.
  bool GlobalUse(size_t i) const {
    if (T(i).kind != Token::kName) return false;
    if (i > 0 && (IsSym(T(i - 1), ".") || IsSym(T(i - 1), ":") || IsName(T(i - 1), "local") ||
                  IsName(T(i - 1), "function") || IsSym(T(i - 1), "::") || IsName(T(i - 1), "goto"))) {
      return false;
    }
    if (IsSym(T(i + 1), "=") && i > 0 && (IsSym(T(i - 1), "{") || IsSym(T(i - 1), ",") || IsSym(T(i - 1), ";"))) {
      return false;  // a key in a table constructor (or an assignment after ','; rare)
    }
    return true;
  }

  void CheckAt(size_t i) {
    if (!GlobalUse(i)) return;
    const std::string& name = T(i).text;
    if (locals_.count(name) > 0) return;
    const auto& forbidden = ForbiddenGlobals();
    if (std::find(forbidden.begin(), forbidden.end(), name) != forbidden.end() && !IsSym(T(i + 1), "=")) {
      Problem(T(i).line, "" + util::EchoValue(name) + " is not available in a procedure (sandbox): " + ForbiddenHint(name));
      return;
    }
    for (const ApiTable& table : ApiTables()) {
      if (name != table.name || !IsSym(T(i + 1), ".") || T(i + 2).kind != Token::kName) continue;
      const std::string& member = T(i + 2).text;
      if (std::find(table.members.begin(), table.members.end(), member) == table.members.end()) {
        std::string list;
        for (const std::string& m : table.members) list += (list.empty() ? "" : ", ") + m;
        Problem(T(i + 2).line, "unknown " + name + "." + member + " (" + name + " has " + list + ")");
        return;
      }
      if (name == "cmd") CheckCmd(member, i + 3);
      if (name == "tlm") CheckChannelArg(i + 3, "tlm." + member);
      if (name == "schedule" && member == "at") CheckScheduleAt(i + 3);
      if (name == "status" && member == "held") CheckAxisArg(i + 3, "status.held");
      return;
    }
    if (name == "tlm" || name == "truth") CheckChannelArg(i + 1, name);
    if (name == "hold" || name == "release" || name == "held") CheckAxisArg(i + 1, name);
    if (name == "require") CheckRequire(i + 1);
  }

  // f("string" ...) or f "string": the string token after the call's opening.
  const Token* FirstStringArg(size_t i) const {
    if (T(i).kind == Token::kString) return &T(i);
    if (IsSym(T(i), "(") && T(i + 1).kind == Token::kString && (IsSym(T(i + 2), ",") || IsSym(T(i + 2), ")"))) {
      return &T(i + 1);
    }
    return nullptr;
  }

  void CheckChannelArg(size_t i, const std::string& what) {
    const Token* s = FirstStringArg(i);
    if (s != nullptr && !control::ParseChannel(s->text)) {
      Problem(s->line, what + ": unknown telemetry channel '" + s->text + "'");
    }
  }

  void CheckAxisArg(size_t i, const std::string& what) {
    const Token* s = FirstStringArg(i);
    if (s != nullptr && s->text != "all" && !control::ParseAxis(s->text)) {
      Problem(s->line, what + ": unknown axis '" + s->text + "' (pivot, pitch, torquer or all)");
    }
  }

  void CheckRequire(size_t i) {
    const Token* s = FirstStringArg(i);
    if (s == nullptr) return;
    std::string rel = s->text;
    std::replace(rel.begin(), rel.end(), '.', '/');
    const std::string file = ProceduresDir() + "/lib/" + rel + ".lua";
    if (!fs::is_regular_file(file)) {
      Problem(s->line, "require: no library '" + s->text + "' (looked for " + file + ")");
      return;
    }
    if (seen_.insert(fs::weakly_canonical(file).string()).second) Checker(file, problems_, seen_).Run();
  }

  // A table constructor at i: its literal key = value pairs. ok = false if it is not one
  // that can be read statically (positional or computed entries are ignored).
  std::map<std::string, std::pair<Literal, int>> ReadTable(size_t i, size_t* end, bool* ok) {
    std::map<std::string, std::pair<Literal, int>> out;
    *ok = IsSym(T(i), "{");
    if (!*ok) return out;
    size_t j = i + 1;
    while (j < toks_.size() && !IsSym(T(j), "}")) {
      if (T(j).kind == Token::kName && IsSym(T(j + 1), "=")) {
        const std::string key = T(j).text;
        const int line = T(j).line;
        size_t v = j + 2;
        Literal lit;
        bool neg = false;
        if (IsSym(T(v), "-") && T(v + 1).kind == Token::kNumber) {
          neg = true;
          ++v;
        }
        const size_t after = v + 1;
        const bool single = IsSym(T(after), ",") || IsSym(T(after), ";") || IsSym(T(after), "}");
        if (single && T(v).kind == Token::kNumber) {
          lit.kind = Literal::kNumber;
          lit.number = std::strtod(T(v).text.c_str(), nullptr) * (neg ? -1.0 : 1.0);
        } else if (single && T(v).kind == Token::kString && !neg) {
          lit.kind = Literal::kString;
          lit.text = T(v).text;
        } else if (single && (IsName(T(v), "true") || IsName(T(v), "false")) && !neg) {
          lit.kind = Literal::kBool;
          lit.boolean = IsName(T(v), "true");
        }
        out[key] = {lit, line};
        j = v;
      }
      // Skip to the next entry at this depth.
      int depth = 0;
      for (; j < toks_.size() && T(j).kind != Token::kEnd; ++j) {
        if (IsSym(T(j), "{") || IsSym(T(j), "(") || IsSym(T(j), "[")) ++depth;
        if (IsSym(T(j), "}") || IsSym(T(j), ")") || IsSym(T(j), "]")) {
          if (depth == 0) break;
          --depth;
        }
        if (depth == 0 && (IsSym(T(j), ",") || IsSym(T(j), ";"))) {
          ++j;
          break;
        }
      }
    }
    *end = j;
    return out;
  }

  void CheckArgs(const CommandSpec& spec, size_t table_at, const std::string& what, int line, bool has_time) {
    bool ok = false;
    size_t end = 0;
    const auto args = ReadTable(table_at, &end, &ok);
    if (!ok) return;  // not a literal table: checked at run time
    for (const auto& [key, value] : args) {
      bool known = false;
      for (const ArgSpec& a : spec.args) known = known || (a.name != nullptr && key == a.name);
      if (!known) Problem(value.second, what + ": unknown argument " + util::EchoValue(key) + " (expected " + ArgNames(spec) + ")");
      if (has_time && key == "at") Problem(value.second, what + ": the time is the first argument; 'at' is not allowed here");
    }
    control::CommandRequest r;
    r.kind = spec.kind;
    r.source = control::CommandSource::kProcedure;
    r.origin = "check";
    bool literal = true;
    for (const ArgSpec& a : spec.args) {
      if (a.name == nullptr) break;
      const auto it = args.find(a.name);
      if (it == args.end()) {
        if (a.required) Problem(line, what + ": argument '" + std::string(a.name) + "' is required");
        continue;
      }
      const Literal& v = it->second.first;
      const int want = a.lua_type;
      if (v.kind == Literal::kNone) {
        literal = literal && (std::strcmp(a.name, "why") == 0 || std::strcmp(a.name, "at") == 0);
        continue;
      }
      const bool type_ok = (want == LUA_TNUMBER && v.kind == Literal::kNumber) ||
                           (want == LUA_TSTRING && v.kind == Literal::kString) ||
                           (want == LUA_TBOOLEAN && v.kind == Literal::kBool) ||
                           (want == -1 && (v.kind == Literal::kNumber || v.kind == Literal::kString));
      if (!type_ok) {
        Problem(it->second.second, what + ": argument '" + std::string(a.name) + "' must be a " +
                                       (want == -1 ? "time" : lua_typename(nullptr, want)));
        return;
      }
      const std::string n = a.name;
      if (n == "deg") r.value = rad(v.number);
      if (n == "rate_deg_s") r.rate = rad(v.number);
      if (n == "tau_s") r.tau = v.number;
      if (n == "polarity") {
        if (v.number != std::floor(v.number)) {
          Problem(it->second.second, what + ": polarity must be -1, 0 or +1");
          return;
        }
        r.polarity = static_cast<int>(v.number);
      }
    }
    if (spec.kind == control::CommandKind::kPivotPair) r.closed_loop = args.count("rate_deg_s") == 0;
    if (!literal) return;
    const std::string reason = validator_.Validate(r);
    if (!reason.empty()) Problem(line, what + " would be rejected: " + reason);
  }

  void CheckCmd(const std::string& member, size_t i) {
    if (const CommandSpec* spec = FindCommandSpec(member)) {
      const size_t table_at = IsSym(T(i), "(") ? i + 1 : i;
      CheckArgs(*spec, table_at, "cmd." + member, T(i).line, false);
    } else if (member == "torquer_mode") {
      const Token* s = FirstStringArg(i);
      if (s != nullptr && s->text != "auto" && s->text != "manual") {
        Problem(s->line, "cmd.torquer_mode: expected \"auto\" or \"manual\", got \"" + s->text + "\"");
      }
    } else if (member == "pivot_schedule") {
      const Token* s = FirstStringArg(i);
      if (s != nullptr && s->text != "auto" && s->text != "off") {
        Problem(s->line, "cmd.pivot_schedule: expected \"auto\" or \"off\", got \"" + s->text + "\"");
      }
    } else if (member == "hold" || member == "release") {
      CheckAxisArg(i, "cmd." + member);
    }
  }

  // schedule.at(TIME, "kind", {...}): skip the time expression to the first ',' at depth 0.
  void CheckScheduleAt(size_t i) {
    if (!IsSym(T(i), "(")) return;
    int depth = 0;
    size_t j = i + 1;
    for (; T(j).kind != Token::kEnd; ++j) {
      if (IsSym(T(j), "(") || IsSym(T(j), "{") || IsSym(T(j), "[")) ++depth;
      if (IsSym(T(j), ")") || IsSym(T(j), "}") || IsSym(T(j), "]")) {
        if (depth == 0) return;
        --depth;
      }
      if (depth == 0 && IsSym(T(j), ",")) break;
    }
    const Token& kind = T(j + 1);
    if (kind.kind != Token::kString) return;
    const CommandSpec* spec = FindCommandSpec(kind.text);
    if (spec == nullptr) {
      Problem(kind.line, "schedule.at: unknown command '" + kind.text + "' (pivot_pair, pivot_step, torquer, pitch_bias)");
      return;
    }
    if (IsSym(T(j + 2), ",")) CheckArgs(*spec, j + 3, "schedule.at " + kind.text, kind.line, true);
  }

  std::string path_;
  std::vector<std::string>& problems_;
  std::set<std::string>& seen_;
  std::vector<Token> toks_;
  std::set<std::string> locals_;
  ScratchValidator validator_;
};

}  // namespace

std::vector<std::string> CheckProcedureFile(const std::string& path) {
  std::vector<std::string> problems;
  std::set<std::string> seen;
  Checker(path, problems, seen).Run();
  return problems;
}

}  // namespace tiltops::scripting
