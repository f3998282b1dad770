// Scenario step 2: inheritance through `extends` (see scenario_extends.hpp).
#include "scripting/scenario_extends.hpp"

#include <algorithm>
#include <stdexcept>
#include <system_error>

#include "util/install_paths.hpp"
#include "util/names.hpp"

namespace tiltops::scripting::scenario {

namespace fs = std::filesystem;

constexpr std::size_t kMaxExtendsDepth = 16;

// Child wins per key; two tables of named fields merge recursively; a list (or a table
// replacing a non-table, or the reverse) replaces the base's value whole.
void MergeInto(Table& base, Table&& child) {
  for (auto& [key, value] : child.fields) {
    auto it = base.fields.find(key);
    const bool both_records = it != base.fields.end() &&
                              it->second.kind == Value::Kind::kTable &&
                              value.kind == Value::Kind::kTable && it->second.table->items.empty() &&
                              value.table->items.empty();
    if (both_records) {
      MergeInto(*it->second.table, std::move(*value.table));
    } else {
      base.fields.insert_or_assign(key, std::move(value));
    }
  }
  if (!child.items.empty()) base.items = std::move(child.items);
}

bool IsRegularFile(const fs::path& p) {
  std::error_code ec;
  // issue 26: a FIFO or a device there is found, and the reader refuses it by name
  return fs::exists(p, ec) && !fs::is_directory(p, ec);
}

fs::path ShippedScenariosDir() { return fs::path(util::ProceduresDir()) / "scenarios"; }

namespace {
bool EndsWithLua(std::string_view s) { return s.size() >= 4 && s.substr(s.size() - 4) == ".lua"; }
}  // namespace

std::vector<fs::path> Candidates(const std::string& name, const fs::path& dir) {
  const fs::path p = fs::path(name).is_absolute() ? fs::path(name) : dir / name;
  std::vector<fs::path> out{p};
  if (!EndsWithLua(name)) out.push_back(fs::path(p.string() + ".lua"));
  return out;
}

std::string JoinCandidates(const std::vector<fs::path>& candidates) {
  std::string out;
  for (const fs::path& c : candidates) out += (out.empty() ? "" : ", ") + c.string();
  return out;
}

namespace {

std::string CanonicalOrSame(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal().string() : c.string();
}

// Evaluates `source` and, through `extends`, its bases; returns the merged table.
// chain: canonical paths of the files being loaded, to report a cycle.
Value LoadWithBases(std::string_view source, const std::string& file, const fs::path& dir,
                    Sources& sources, std::vector<std::string>& chain) {
  const int origin = static_cast<int>(sources.files.size());
  sources.files.push_back(file);
  Value v = EvaluateChunk(source, file, origin);
  auto ext = v.table->fields.find("extends");
  if (ext == v.table->fields.end()) return v;
  const Value extends = std::move(ext->second);
  v.table->fields.erase(ext);

  const std::string prefix = "scenario " + file + ": ";
  if (extends.kind != Value::Kind::kString || extends.string.empty()) {
    throw std::invalid_argument(prefix +
                                "extends must be the name of a scenario (next to this file or in "
                                "procedures/scenarios/: \"koreasat_i2\") or a path, got " + Describe(extends));
  }
  util::CheckPathText(extends.string, prefix + "extends");  // issue 26: a NUL would name another file
  std::vector<fs::path> candidates = Candidates(extends.string, dir);
  // A bare name not found next to the file is one of the scenarios that come with tiltops
  // (procedures/scenarios/, as `--scenario NAME` finds them): an operator's own scenario
  // elsewhere can extend "koreasat_i2".
  if (extends.string.find('/') == std::string::npos) {
    const fs::path shipped = ShippedScenariosDir();
    if (CanonicalOrSame(shipped) != CanonicalOrSame(dir)) {
      for (fs::path& c : Candidates(extends.string, shipped)) candidates.push_back(std::move(c));
    }
  }
  const auto found = std::find_if(candidates.begin(), candidates.end(), IsRegularFile);
  if (found == candidates.end()) {
    throw std::invalid_argument(prefix + "extends = " + Quote(extends.string) +
                                ": no such scenario (looked for " + JoinCandidates(candidates) +
                                ")");
  }
  const std::string base_file = found->lexically_normal().string();
  const std::string canonical = CanonicalOrSame(*found);
  if (std::find(chain.begin(), chain.end(), canonical) != chain.end() ||
      chain.size() >= kMaxExtendsDepth) {
    std::string cycle;
    for (const std::string& c : chain) cycle += c + " -> ";
    throw std::invalid_argument(prefix + "extends cycle: " + cycle + canonical);
  }
  chain.push_back(canonical);
  Value base = LoadWithBases(ReadFile(base_file), base_file, found->parent_path(), sources, chain);
  chain.pop_back();
  base.table->fields.erase("name");  // a name belongs to its own file, never inherited
  MergeInto(*base.table, std::move(*v.table));
  return base;
}

}  // namespace

Value LoadMerged(std::string_view source, const std::string& file, const fs::path& dir, Sources& sources) {
  std::vector<std::string> chain{CanonicalOrSame(file)};
  return LoadWithBases(source, file, dir, sources, chain);
}

}  // namespace tiltops::scripting::scenario
