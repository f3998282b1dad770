// `tiltops help scenario` and docs/scenarios.md: the scenario schema's reference, printed
// from what the schema code reads and checks (scenario_reader.hpp's recording Checker:
// type, unit, default, range) and the meaning of each field (scenario_schema_docs.cpp).
#pragma once

#include <string>
#include <vector>

namespace tiltops::scripting {

// markdown: docs/scenarios.md; else plain text for an 80-column terminal.
std::string ScenarioSchemaReference(bool markdown);

// One field as the docs give it (the walk of the schema, scenario_schema_docs.cpp).
struct ScenarioFieldDoc {
  std::string path;     // "spacecraft.inertia_kgm2.Ix", "stations[].name"
  std::string type, unit, fallback, range, meaning;
  bool required = false;
  bool numeric_range = false;  // lo, hi: the interval the loader enforces
  double lo = 0.0, hi = 0.0;
  bool lo_closed = false, hi_closed = false;
};
// Every field the schema reads, walked over the shipped scenarios (and every fault kind,
// every station tracking), in the order read; limits.* are the limit table's.
std::vector<ScenarioFieldDoc> ScenarioFieldDocs();
// Paths that have a meaning written but that the schema never read (stale), and paths read
// that have none (undocumented): both empty when the docs match the code.
std::vector<std::string> StaleScenarioMeanings();
std::vector<std::string> UndocumentedScenarioFields();

}  // namespace tiltops::scripting
