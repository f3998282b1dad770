// The one accessor for a campaign's JSON files (see campaign_json.hpp).
#include "campaign/campaign_json.hpp"

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "util/input_file.hpp"

namespace tiltops::campaign {
namespace {

using Json = nlohmann::json;

// What a message shows of a value: its type and at most ~100 characters of it.
std::string Got(const Json* v) {
  if (v == nullptr) return "nothing (the field is missing)";
  std::string text = v->dump(-1, ' ', false, Json::error_handler_t::replace);
  if (text.size() > 100) text = text.substr(0, 100) + "... (" + std::to_string(text.size()) + " characters)";
  return std::string(v->type_name()) + " " + text;
}

}  // namespace

Json ReadJsonObject(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::invalid_argument(path + ": unreadable: cannot open: no such file");
  std::string text;
  try {
    text = util::ReadInputFile(path, util::input::kRunRecord);  // issue 26: the one reader of input files
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("unreadable: ") + e.what());
  }
  if (text.empty()) throw std::invalid_argument(path + ": unreadable: empty file");
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw std::invalid_argument(path + ": unreadable: not complete JSON (" + std::to_string(text.size()) +
                                " bytes; parse error at byte " + std::to_string(e.byte) + ": half-written?)");
  }
  if (!j.is_object()) throw std::invalid_argument(path + ": unreadable: expected a JSON object, got " + j.type_name());
  return j;
}

JsonFields::JsonFields(const Json& object, std::string file, std::string where)
    : j_(object), file_(std::move(file)), where_(std::move(where)) {
  if (!j_.is_object()) {
    throw std::invalid_argument(file_ + ": field " + (where_.empty() ? "(top level)" : where_) +
                                ": expected an object, got " + Got(&j_));
  }
}

void JsonFields::Fail(const std::string& key, const std::string& expected, const Json* got) const {
  throw std::invalid_argument(file_ + ": field " + Field(key) + ": expected " + expected + ", got " + Got(got));
}

bool JsonFields::Has(const std::string& key) const { return j_.contains(key); }

const Json& JsonFields::Any(const std::string& key) const {
  const auto it = j_.find(key);
  if (it == j_.end()) Fail(key, "a value", nullptr);
  return *it;
}

std::string JsonFields::String(const std::string& key) const {
  const auto it = j_.find(key);
  if (it == j_.end() || !it->is_string()) Fail(key, "a string", it == j_.end() ? nullptr : &*it);
  return it->get<std::string>();
}

std::string JsonFields::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

double JsonFields::Number(const std::string& key) const {
  const auto it = j_.find(key);
  if (it == j_.end() || !it->is_number() || !std::isfinite(it->get<double>())) {
    Fail(key, "a finite number", it == j_.end() ? nullptr : &*it);
  }
  return it->get<double>();
}

double JsonFields::Number(const std::string& key, double fallback) const {
  return Has(key) && !j_.at(key).is_null() ? Number(key) : fallback;
}

std::int64_t JsonFields::Integer(const std::string& key, std::int64_t lo, std::int64_t hi) const {
  const auto it = j_.find(key);
  const std::string expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (it == j_.end() || !it->is_number_integer()) Fail(key, expected, it == j_.end() ? nullptr : &*it);
  const bool in_range = it->is_number_unsigned()
                            ? it->get<std::uint64_t>() <= static_cast<std::uint64_t>(hi) &&
                                  static_cast<std::int64_t>(it->get<std::uint64_t>()) >= lo
                            : it->get<std::int64_t>() >= lo && it->get<std::int64_t>() <= hi;
  if (!in_range) Fail(key, expected, &*it);
  return it->get<std::int64_t>();
}

bool JsonFields::Boolean(const std::string& key) const {
  const auto it = j_.find(key);
  if (it == j_.end() || !it->is_boolean()) Fail(key, "true or false", it == j_.end() ? nullptr : &*it);
  return it->get<bool>();
}

const Json& JsonFields::Array(const std::string& key) const {
  const auto it = j_.find(key);
  if (it == j_.end() || !it->is_array()) Fail(key, "a list", it == j_.end() ? nullptr : &*it);
  return *it;
}

JsonFields JsonFields::Object(const std::string& key) const {
  const auto it = j_.find(key);
  if (it == j_.end() || !it->is_object()) Fail(key, "an object", it == j_.end() ? nullptr : &*it);
  return JsonFields(*it, file_, Field(key));
}

void CheckManifest(const Json& m, const std::string& path, const std::string& format) {
  const JsonFields top(m, path);
  if (top.String("format") != format) top.Fail("format", "\"" + format + "\"", &m.at("format"));
  for (const char* k : {"name", "description", "file", "scenario", "procedure", "duration", "telemetry_every"}) {
    (void)top.String(k);
  }
  const std::string kind = top.String("kind");
  if (kind != "sweep" && kind != "monte_carlo") top.Fail("kind", "\"sweep\" or \"monte_carlo\"", &m.at("kind"));
  if (top.Number("timeout_s") < 0) top.Fail("timeout_s", "a number >= 0", &m.at("timeout_s"));
  (void)top.Boolean("journal");
  const auto strings = [&top](const char* key) {
    const Json& list = top.Array(key);
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_string()) top.Fail(std::string(key) + "[" + std::to_string(i) + "]", "a string", &list[i]);
    }
    return list.size();
  };
  strings("metrics");
  const std::size_t n_params = strings("parameters");
  strings("bands");
  const Json& answers = top.Array("answers");
  for (std::size_t i = 0; i < answers.size(); ++i) {
    const Json& a = answers[i];
    if (!a.is_array() || a.size() != 2 || !a[0].is_string() || !a[1].is_string()) {
      top.Fail("answers[" + std::to_string(i) + "]", "a pair [\"KEY\", \"VALUE\"]", &a);
    }
  }
  const Json& consistency = top.Array("consistency");
  for (std::size_t i = 0; i < consistency.size(); ++i) {
    const JsonFields k(consistency[i], path, "consistency[" + std::to_string(i) + "]");
    (void)k.String("error");
    (void)k.String("sigma");
  }
  const JsonFields slurm = top.Object("slurm");
  for (const char* k : {"partition", "time", "mem"}) (void)slurm.String(k);
  const Json& options = slurm.Array("options");
  for (std::size_t i = 0; i < options.size(); ++i) {
    if (!options[i].is_string()) slurm.Fail("options[" + std::to_string(i) + "]", "a string", &options[i]);
  }
  if (top.Has("inputs")) {
    const JsonFields inputs = top.Object("inputs");
    for (auto it = m.at("inputs").begin(); it != m.at("inputs").end(); ++it) (void)inputs.String(it.key());
  }
  const Json& runs = top.Array("runs");
  if (runs.empty()) top.Fail("runs", "a non-empty list of runs (a campaign has at least one)", &runs);
  std::set<std::string> ids;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const JsonFields r(runs[i], path, "runs[" + std::to_string(i) + "]");
    const std::string id = r.String("id");
    if (id.empty()) r.Fail("id", "a run id such as \"0007\"", &runs[i].at("id"));
    if (!ids.insert(id).second) r.Fail("id", "an id no other run has", &runs[i].at("id"));
    if (r.Integer("index", 0, 1'000'000'000) != static_cast<std::int64_t>(i)) {
      r.Fail("index", "its position in the list, " + std::to_string(i), &runs[i].at("index"));
    }
    const Json& seed = r.Any("seed");
    if (!seed.is_null() && !seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<std::int64_t>() >= 0)) {
      r.Fail("seed", "null or an integer >= 0", &seed);
    }
    const JsonFields params = r.Object("params");
    for (auto it = runs[i].at("params").begin(); it != runs[i].at("params").end(); ++it) {
      const Json& v = it.value();
      if (!(v.is_string() || v.is_boolean() || (v.is_number() && std::isfinite(v.get<double>())))) {
        params.Fail(it.key(), "a finite number, a string or a boolean", &v);
      }
    }
    if (runs[i].at("params").size() > n_params) {
      r.Fail("params", "at most the " + std::to_string(n_params) + " parameters the manifest lists", &runs[i].at("params"));
    }
  }
}

}  // namespace tiltops::campaign
