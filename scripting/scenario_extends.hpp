// Internal to the scenario loader: step 2, inheritance. `extends = "koreasat_i2"` loads
// the base first and deep-merges the child over it (child wins per key, tables of named
// fields merged recursively, lists replaced whole; a base's `name` is never inherited).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scripting/scenario_value.hpp"

namespace tiltops::scripting::scenario {

// Evaluates `source` (the file `file`, whose `extends` is looked up in dir) and its bases;
// returns the merged table. sources receives every file read, the loaded one first.
Value LoadMerged(std::string_view source, const std::string& file, const std::filesystem::path& dir,
                 Sources& sources);

// Child over base, as described above.
void MergeInto(Table& base, Table&& child);

bool IsRegularFile(const std::filesystem::path& p);
// procedures/scenarios/: the scenarios that come with tiltops (where a bare name is found).
std::filesystem::path ShippedScenariosDir();
// name or path, in dir; then with ".lua" appended.
std::vector<std::filesystem::path> Candidates(const std::string& name, const std::filesystem::path& dir);
std::string JoinCandidates(const std::vector<std::filesystem::path>& candidates);

}  // namespace tiltops::scripting::scenario
