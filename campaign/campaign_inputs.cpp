// The files a campaign reads, by hash (see campaign_inputs.hpp).
#include "campaign/campaign_inputs.hpp"

#include <filesystem>
#include <functional>
#include <set>
#include <stdexcept>

#include "persistence/journal.hpp"
#include "scripting/scenario_extends.hpp"
#include "scripting/scenario_loader.hpp"
#include "scripting/scenario_value.hpp"

namespace tiltops::campaign {

using namespace scripting;  // the Lua sandbox and the headless run this room drives
namespace {

namespace fs = std::filesystem;

std::string Absolute(const fs::path& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return (ec ? p : a).lexically_normal().string();
}

// The names in require "a.b" / require('a.b') / require("a.b") of a procedure's text.
std::set<std::string> RequiredNames(const std::string& text) {
  std::set<std::string> out;
  for (std::size_t at = text.find("require"); at != std::string::npos; at = text.find("require", at + 7)) {
    std::size_t p = at + 7;
    while (p < text.size() && (text[p] == ' ' || text[p] == '\t' || text[p] == '(')) ++p;
    if (p >= text.size() || (text[p] != '"' && text[p] != '\'')) continue;
    const char quote = text[p];
    const std::size_t end = text.find(quote, p + 1);
    if (end == std::string::npos) continue;
    const std::string name = text.substr(p + 1, end - p - 1);
    bool ok = !name.empty() && name.size() < 200;
    for (char ch : name) ok = ok && ((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '.');
    if (ok && name.find("..") == std::string::npos && name.front() != '.' && name.back() != '.') out.insert(name);
  }
  return out;
}

}  // namespace

std::map<std::string, std::string> CampaignInputs(const Campaign& c) {
  std::map<std::string, std::string> out;
  const auto add = [&out](const std::string& path, const std::string& text) {
    out[Absolute(path)] = persistence::HashText(text);
  };
  // The scenario chain, as the loader reads it.
  {
    const std::string text = scenario::ReadFile(c.scenario);
    scenario::Sources sources;
    const scenario::Value merged = scenario::LoadMerged(text, c.scenario, fs::path(c.scenario).parent_path(), sources);
    for (std::size_t i = 0; i < sources.files.size(); ++i) {
      add(sources.files[i], i == 0 ? text : scenario::ReadFile(sources.files[i]));
    }
    // The orbit files it names, relative to the file that set them.
    if (merged.table) {
      const auto orbit = merged.table->fields.find("orbit");
      if (orbit != merged.table->fields.end() && orbit->second.table) {
        for (const char* key : {"opm", "oem"}) {
          const auto f = orbit->second.table->fields.find(key);
          if (f == orbit->second.table->fields.end() || f->second.kind != scenario::Value::Kind::kString) continue;
          fs::path p(f->second.string);
          const auto origin = static_cast<std::size_t>(f->second.origin);
          const std::string& setter = origin < sources.files.size() ? sources.files[origin] : c.scenario;
          if (p.is_relative()) p = fs::path(setter).parent_path() / p;
          add(p.string(), scenario::ReadFile(p.string()));
        }
      }
    }
  }
  // The procedure and the libraries it requires (procedures/lib/a/b.lua for "a.b").
  if (!c.procedure.empty()) {
    const std::string lib_dir = ProceduresDir() + "/lib";
    std::set<std::string> seen;
    const std::function<void(const std::string&)> visit = [&](const std::string& path) {
      if (!seen.insert(Absolute(path)).second) return;
      const std::string text = scenario::ReadFile(path);
      add(path, text);
      for (std::string name : RequiredNames(text)) {
        for (char& ch : name) ch = ch == '.' ? '/' : ch;
        const std::string lib = lib_dir + "/" + name + ".lua";
        std::error_code ec;
        if (fs::is_regular_file(lib, ec)) visit(lib);  // an unknown name fails in the run, named there
      }
    };
    visit(c.procedure);
  }
  return out;
}

std::string ChangedInput(const nlohmann::json& recorded) {
  if (!recorded.is_object()) return {};
  for (auto it = recorded.begin(); it != recorded.end(); ++it) {
    const std::string want = it.value().is_string() ? it.value().get<std::string>() : std::string("?");
    std::string now;
    try {
      now = persistence::HashText(scenario::ReadFile(it.key()));
    } catch (const std::exception& e) {
      return it.key() + " is gone or unreadable since the campaign was prepared (" + e.what() + ")";
    }
    if (now != want) {
      return it.key() + " changed since the campaign was prepared (hash " + want + ", now " + now + ")";
    }
  }
  return {};
}

}  // namespace tiltops::campaign
