// Scenario files (procedures/scenarios/*.lua) -> sim::Scenario, in three steps, so that no
// Lua error can longjmp over a C++ destructor:
//   1. Evaluate (scenario_value.cpp): each file runs in its own sandboxed lua_State inside
//      one protected call; its result is copied into a plain C++ tree (Value).
//   2. Inherit (scenario_extends.cpp): `extends = "koreasat_i2"` loads the base first and
//      deep-merges the child over it.
//   3. Validate and convert (scenario_schema.cpp, with scenario_reader.hpp): every field
//      read, type- and range-checked, unknown fields reported (with a spelling suggestion),
//      units converted to SI and radians; all problems reported together.
// This file holds the public entry points and the time grammar the schema uses.
#include "scripting/scenario_loader.hpp"

#include "util/install_paths.hpp"
#include "util/time_grammar.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "scripting/scenario_extends.hpp"
#include "scripting/scenario_schema.hpp"
#include "scripting/scenario_value.hpp"


namespace tiltops::scripting {

namespace scenario {

std::optional<double> TryParseDuration(std::string_view text, std::string& why) {
  return util::TryParseDuration(text, why);  // the one grammar and range rule (util/time_grammar.hpp)
}

std::optional<double> TryParseUtc(std::string_view s, std::string& why) {
  return util::TryParseUtc(s, why);  // the one UTC reader (util/time_grammar.hpp)
}

}  // namespace scenario

namespace {

namespace fs = std::filesystem;
using namespace scenario;

sim::Scenario Load(std::string_view source, const std::string& file, const fs::path& dir) {
  Sources sources;
  const Value merged = LoadMerged(source, file, dir, sources);
  return BuildScenario(*merged.table, file, sources);
}

}  // namespace

sim::Scenario LoadScenarioFile(const std::string& path) {
  const std::string source = ReadFile(path);
  return Load(source, path, fs::path(path).parent_path());
}

sim::Scenario LoadScenarioString(std::string_view source, const std::string& name) {
  // `extends` is resolved next to `name` when it has a directory, else in scenarios/.
  const fs::path parent = fs::path(name).parent_path();
  return Load(source, name, parent.empty() ? ShippedScenariosDir() : parent);
}

std::string ProceduresDir() { return util::ProceduresDir(); }  // relative to the executable

std::string DefaultScenarioPath() {
  return (ShippedScenariosDir() / "koreasat_i2.lua").string();
}

std::string ResolveScenarioPath(const std::string& name_or_path) {
  if (name_or_path.empty()) {
    throw std::invalid_argument("scenario: empty name (give a path or a name such as koreasat_i2)");
  }
  if (IsRegularFile(name_or_path)) return name_or_path;
  std::vector<fs::path> looked{fs::path(name_or_path)};
  if (!fs::path(name_or_path).is_absolute()) {
    for (const fs::path& c : Candidates(name_or_path, ShippedScenariosDir())) {
      if (IsRegularFile(c)) return c.string();
      looked.push_back(c);
    }
  }
  throw std::invalid_argument("scenario " + name_or_path + ": no such file (looked in " +
                              JoinCandidates(looked) + ")");
}

double ParseDuration(std::string_view text) {
  std::string why;
  if (const auto seconds = TryParseDuration(text, why)) return *seconds;
  throw std::invalid_argument("duration " + Quote(text) + ": " + why +
                              " (expected e.g. \"90\", \"90s\", \"15m\", \"6h\", \"1.5d\")");
}

}  // namespace tiltops::scripting
