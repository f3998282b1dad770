// Internal to the scenario loader: step 3's toolkit, with which every schema section
// (scenario_schema.cpp, and any section in a file of its own) reads its fields: Reader marks
// the names it knows so that Finish() reports the rest (with a spelling suggestion), Num
// carries a number's checks, Checker collects every problem and throws them together, one
// "scenario FILE: ..." line each.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "scripting/scenario_value.hpp"

namespace tiltops::scripting::scenario {

inline constexpr std::size_t kMaxReportedErrors = 12;

// What the schema reads, recorded as it reads (with a recording Checker): `tiltops help
// scenario` and docs/scenarios.md print it (scenario_schema_docs.cpp), so the type, unit,
// default and range a page shows are the ones the code checks. Paths of list items are
// "stations[].name".
struct FieldRecord {
  std::string path;
  std::string type;        // "number", "boolean", "string", "one of ...", "table", ... ("" : read by hand)
  std::string unit;        // a number's unit, a string's expected form
  std::string fallback;    // the default when absent ("" : none)
  bool required = false;   // absent is an error
  std::string range;       // "> 0", ">= 0", "[0, 1)", or the bounds' names ("" : any finite)
  bool numeric_range = false;  // lo, hi below are the range's (a fixed interval)
  double lo = 0.0, hi = 0.0;
  bool lo_closed = false, hi_closed = false;
};
struct SchemaRecord {
  std::vector<FieldRecord> fields;  // in the order first read
  FieldRecord& At(const std::string& path);
};

// Optimal string alignment distance (Levenshtein plus adjacent transpositions).
std::size_t EditDistance(std::string_view a, std::string_view b);
// The known word within 2 edits of `word` (and fewer than half its length), if any. Words
// whose lengths differ by more than 2 are never compared (so a 10 MiB name costs nothing).
std::optional<std::string> Suggest(std::string_view word, const std::vector<std::string>& known);

// Collects every problem; throws them together at the end.
class Checker {
 public:
  Checker(std::string file, const Sources& sources) : file_(std::move(file)), sources_(sources) {}

  // origin: the file that set the offending value, named when it is a base scenario.
  void Error(std::string msg, int origin = 0) {
    if (origin > 0 && static_cast<std::size_t>(origin) < sources_.files.size()) {
      msg += " (set in " + sources_.files[static_cast<std::size_t>(origin)] + ")";
    }
    errors_.push_back(std::move(msg));
  }
  // Unknown fields come first: a misspelt name is usually also the cause of a "missing".
  void Unknown(std::string msg) { unknown_.push_back(std::move(msg)); }

  std::size_t count() const { return errors_.size() + unknown_.size(); }

  // Records every field read into `record` (nullptr: none, the normal case).
  void Record(SchemaRecord* record) { record_ = record; }
  // The record of path ("a.b[2].c" is "a.b[].c"), or nullptr when not recording.
  FieldRecord* RecordOf(const std::string& path) {
    if (record_ == nullptr) return nullptr;
    std::string normal;
    for (std::size_t i = 0; i < path.size(); ++i) {
      normal += path[i];
      if (path[i] == '[') {
        while (i + 1 < path.size() && path[i + 1] != ']') ++i;
      }
    }
    return &record_->At(normal);
  }

  // The path of the file that set a value (origin 0 is the file loaded: `loaded`). A relative
  // path in a base scenario (an OPM, an OEM) is relative to the base scenario's own file.
  std::string FileOf(int origin, const std::string& loaded) const {
    if (origin > 0 && static_cast<std::size_t>(origin) < sources_.files.size()) {
      return sources_.files[static_cast<std::size_t>(origin)];
    }
    return loaded;
  }

  void ThrowIfAny() const {
    if (count() == 0) return;
    std::vector<std::string> all = unknown_;
    all.insert(all.end(), errors_.begin(), errors_.end());
    std::string msg;
    for (std::size_t i = 0; i < all.size() && i < kMaxReportedErrors; ++i) {
      msg += (i == 0 ? "" : "\n") + ("scenario " + file_ + ": ") + all[i];
    }
    if (all.size() > kMaxReportedErrors) {
      msg += "\nscenario " + file_ + ": ... and " +
             std::to_string(all.size() - kMaxReportedErrors) + " more";
    }
    throw std::invalid_argument(msg);
  }

 private:
  std::string file_;
  const Sources& sources_;
  std::vector<std::string> errors_;
  std::vector<std::string> unknown_;
  SchemaRecord* record_ = nullptr;
};

// A number read from the scenario, with its checks. ok is false once anything is wrong
// with it (missing, wrong type, out of range): later checks on it stay silent.
struct Num {
  Checker* checker = nullptr;
  std::string path;
  int origin = 0;
  double value = 0.0;
  bool ok = false;

  // "PATH <requirement>, got VALUE" unless cond holds.
  Num& Require(bool cond, std::string_view requirement) {
    if (ok && !cond) {
      checker->Error(path + " " + std::string(requirement) + ", got " + FormatNumber(value), origin);
      ok = false;
    }
    return *this;
  }
  Num& Positive() {
    RecordRange("> 0", 0.0, std::numeric_limits<double>::infinity(), false, false);
    return Require(value > 0.0, "must be > 0");
  }
  Num& NonNegative() {
    RecordRange(">= 0", 0.0, std::numeric_limits<double>::infinity(), true, false);
    return Require(value >= 0.0, "must be >= 0");
  }
  // Interval with "[" / "(" ends as in the message. bounds: what the bounds are when they
  // come from other fields ("[spacecraft.wheel.h_min_Nms, h_max_Nms]"), for the docs.
  Num& In(double lo, double hi, bool lo_closed, bool hi_closed, const char* bounds = nullptr) {
    const std::string interval = std::string(lo_closed ? "[" : "(") + FormatNumber(lo) + ", " + FormatNumber(hi) +
                                 (hi_closed ? "]" : ")");
    if (bounds != nullptr) {
      if (FieldRecord* f = checker->RecordOf(path)) f->range = bounds;
    } else {
      RecordRange(interval, lo, hi, lo_closed, hi_closed);
    }
    const bool above = lo_closed ? value >= lo : value > lo;
    const bool below = hi_closed ? value <= hi : value < hi;
    return Require(above && below, "must be in " + std::string(lo_closed ? "[" : "(") +
                                       FormatNumber(lo) + ", " + FormatNumber(hi) +
                                       (hi_closed ? "]" : ")"));
  }
  double operator*() const { return value; }

 private:
  void RecordRange(const std::string& text, double lo, double hi, bool lo_closed, bool hi_closed) {
    FieldRecord* f = checker->RecordOf(path);
    if (f == nullptr) return;
    if (!f->range.empty() && f->range != text) {  // a range that depends on another field (a fault's kind)
      if (f->range.find(text) == std::string::npos) f->range += " or " + text;
      f->numeric_range = false;
      return;
    }
    f->range = text;
    f->numeric_range = true;
    f->lo = lo;
    f->hi = hi;
    f->lo_closed = lo_closed;
    f->hi_closed = hi_closed;
  }
};

inline bool AllOk(std::initializer_list<const Num*> nums) {
  return std::all_of(nums.begin(), nums.end(), [](const Num* n) { return n->ok; });
}

// Reads the fields of one table, remembering which names the schema knows so that Finish()
// can report the rest. A reader of an absent or ill-typed table reads nothing and reports
// nothing (the table's own problem was reported once).
class Reader {
 public:
  Reader(Checker& checker, const Table* table, std::string path, int origin = 0)
      : checker_(&checker), table_(table), path_(std::move(path)), origin_(origin) {}

  bool present() const { return table_ != nullptr; }
  Checker* checker() const { return checker_; }
  std::string PathOf(std::string_view key) const { return JoinPath(path_, key); }

  // nullptr when absent; marks the key as known either way.
  const Value* Get(std::string_view key) {
    known_.emplace_back(key);
    (void)checker_->RecordOf(PathOf(key));  // every field the schema knows is recorded
    if (table_ == nullptr) return nullptr;
    auto it = table_->fields.find(key);
    return it == table_->fields.end() ? nullptr : &it->second;
  }
  void Known(std::string_view key) {
    known_.emplace_back(key);
    (void)checker_->RecordOf(PathOf(key));
  }
  // What a field read by hand (Get) is, for the docs: its type, unit or form, whether it is
  // required and its default.
  void DescribeField(std::string_view key, std::string_view type, std::string_view unit, bool required,
                const std::string& fallback = "") {
    Note(key, type, unit, required, fallback);
  }

  void Missing(std::string_view key, std::string_view expected) {
    if (table_ != nullptr) checker_->Error(PathOf(key) + " is missing (expected " + std::string(expected) + ")");
  }
  void WrongType(std::string_view key, const Value& v, std::string_view expected) {
    checker_->Error(PathOf(key) + " must be " + std::string(expected) + ", got " + Describe(v),
                    v.origin);
  }
  // Right type, unusable content: "PATH must be EXPECTED, got VALUE: WHY".
  void Invalid(std::string_view key, const Value& v, std::string_view expected, std::string_view why) {
    checker_->Error(PathOf(key) + " must be " + std::string(expected) + ", got " + Describe(v) +
                        ": " + std::string(why),
                    v.origin);
  }

  // A required number; unit goes into the "missing" message.
  Num Number(std::string_view key, std::string_view unit) {
    Note(key, "number", unit, true, "");
    Num n = Make(key);
    const Value* v = Get(key);
    if (v == nullptr) {
      Missing(key, "a number, " + std::string(unit));
    } else {
      Take(*v, n);
    }
    return n;
  }
  // An optional number: fallback (ok) when absent.
  // unit: for the docs, as Number's; fallback_text: what the docs say the default is when it
  // comes from another field ("spacecraft.wheel.h_nominal_Nms").
  Num NumberOr(std::string_view key, double fallback, std::string_view unit = "",
               const char* fallback_text = nullptr) {
    Note(key, "number", unit, false, fallback_text != nullptr ? std::string(fallback_text) : FormatNumber(fallback));
    Num n = Make(key);
    const Value* v = Get(key);
    if (v == nullptr) {
      n.value = fallback;
      n.ok = true;
    } else {
      Take(*v, n);
    }
    return n;
  }

  std::optional<bool> Bool(std::string_view key) {
    Note(key, "boolean", "", true, "");
    const Value* v = Get(key);
    if (v == nullptr) {
      Missing(key, "true or false");
      return std::nullopt;
    }
    if (v->kind != Value::Kind::kBoolean) {
      WrongType(key, *v, "a boolean (true or false)");
      return std::nullopt;
    }
    return v->boolean;
  }

  // A required (or, with fallback, optional) string.
  std::optional<std::string> String(std::string_view key, std::string_view expected,
                                    std::optional<std::string> fallback = std::nullopt) {
    Note(key, "string", expected, !fallback, fallback ? (fallback->empty() ? "\"\"" : Quote(*fallback)) : "");
    const Value* v = Get(key);
    if (v == nullptr) {
      if (!fallback) Missing(key, expected);
      return fallback;
    }
    if (v->kind != Value::Kind::kString) {
      WrongType(key, *v, "a string");
      return std::nullopt;
    }
    return v->string;
  }

  // One of a fixed set of strings.
  std::optional<std::string> Choice(std::string_view key, const std::vector<std::string>& choices,
                                    std::optional<std::string> fallback = std::nullopt) {
    std::string list;
    for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + Quote(c);
    const std::optional<std::string> s = String(key, "one of " + list, fallback);
    if (FieldRecord* f = checker_->RecordOf(PathOf(key))) {
      f->type = "one of " + list;
      f->unit.clear();
    }
    if (!s) return s;
    if (std::find(choices.begin(), choices.end(), *s) != choices.end()) return s;
    std::string msg = PathOf(key) + " must be one of " + list + ", got " + Quote(*s);
    if (const auto guess = Suggest(*s, choices)) msg += "; did you mean " + Quote(*guess) + "?";
    checker_->Error(std::move(msg), Get(key)->origin);
    return std::nullopt;
  }

  // A required sub-table of named fields; optional ones give an absent reader silently.
  Reader Sub(std::string_view key, bool required = true) {
    Note(key, "table", "", required, "");
    const Value* v = Get(key);
    if (v == nullptr) {
      if (required) Missing(key, "a table");
      return Reader(*checker_, nullptr, PathOf(key));
    }
    if (v->kind != Value::Kind::kTable) {
      WrongType(key, *v, "a table");
      return Reader(*checker_, nullptr, PathOf(key));
    }
    return Reader(*checker_, v->table.get(), PathOf(key), v->origin);
  }

  // A list of exactly 3 numbers.
  std::array<Num, 3> Vector3(std::string_view key, std::string_view unit) {
    std::array<Num, 3> out{Make(key), Make(key), Make(key)};
    for (std::size_t i = 0; i < 3; ++i) out[i].path = PathOf(key) + "[" + std::to_string(i + 1) + "]";
    const std::string expected = "a list of 3 numbers, " + std::string(unit);
    Note(key, "{x, y, z}", unit, true, "");
    const Value* v = Get(key);
    if (v == nullptr) {
      Missing(key, expected);
      return out;
    }
    if (v->kind != Value::Kind::kTable || v->table->items.size() != 3 || !v->table->fields.empty()) {
      WrongType(key, *v, expected + " ({x, y, z})");
      return out;
    }
    for (std::size_t i = 0; i < 3; ++i) Take(v->table->items[i], out[i]);
    return out;
  }

  // Reports the fields the schema does not know, and list entries where names belong.
  void Finish() {
    if (table_ == nullptr) return;
    if (!table_->items.empty()) {
      checker_->Error((path_.empty() ? std::string("the returned table") : path_) +
                          " has list entries; expected named fields (" + KnownList() + ")",
                      origin_);
    }
    for (const auto& [key, value] : table_->fields) {
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      std::string msg = "unknown field " + PathOf(key);
      if (const auto guess = Suggest(key, known_)) {
        msg += "; did you mean " + *guess + "?";
      } else {
        msg += " (known fields here: " + KnownList() + ")";
      }
      if (value.origin > 0) msg += " (set in a base scenario)";
      checker_->Unknown(std::move(msg));
    }
  }

 private:
  // Records what kind of field key is (when recording). A field read as required in one
  // configuration and with a default in another shows the default.
  void Note(std::string_view key, std::string_view type, std::string_view unit, bool required,
            const std::string& fallback) {
    FieldRecord* f = checker_->RecordOf(PathOf(key));
    if (f == nullptr) return;
    if (f->type.empty()) f->type = type;
    if (f->unit.empty()) f->unit = unit;
    if (!fallback.empty()) f->fallback = fallback;
    f->required = f->fallback.empty() && (required || f->required);
  }
  Num Make(std::string_view key) const {
    Num n;
    n.checker = checker_;
    n.path = PathOf(key);
    return n;
  }
  // Type and finiteness of a present value.
  void Take(const Value& v, Num& n) {
    n.origin = v.origin;
    if (v.kind != Value::Kind::kNumber) {
      checker_->Error(n.path + " must be a number, got " + Describe(v), v.origin);
      return;
    }
    n.value = v.number == 0.0 ? 0.0 : v.number;  // -0 is 0 (it never reaches a CSV as "-0")
    if (!std::isfinite(v.number)) {
      checker_->Error(n.path + " must be a finite number, got " + FormatNumber(v.number), v.origin);
      return;
    }
    n.ok = true;
  }
  std::string KnownList() const {
    std::vector<std::string> sorted = known_;
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    std::string out;
    for (const std::string& k : sorted) out += (out.empty() ? "" : ", ") + k;
    return out;
  }

  Checker* checker_;
  const Table* table_;
  std::string path_;
  int origin_;
  std::vector<std::string> known_;
};

}  // namespace tiltops::scripting::scenario
