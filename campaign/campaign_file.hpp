// Campaign files (procedures/campaigns/*.lua): a Lua table naming a base scenario, a
// procedure, a duration and either a grid sweep or a Monte-Carlo draw of scenario fields,
// plus the summary.json metrics to collect. Evaluated in the scenario sandbox (base, math,
// string, table, utf8, coroutine; strict globals; memory and instruction caps) with three
// extra constructors: normal(mu, sigma), uniform(a, b), choice{v1, v2, ...}.
//
//   return {
//     name = "inclination_limit", scenario = "koreasat_i2", procedure = "daily_plan.lua",
//     duration = "1d", metrics = { "tracking.roll.max_deg", "result" },
//     sweep = { ["orbit.i_deg"] = { 0.5, 1, 2, 3, 4 } },                 -- a grid, or
//     cases = { { ["control.pivot.mode"] = "continuous" }, { ... } },    -- a list, or
//     monte_carlo = { runs = 100, seed0 = 1,
//                     vary = { ["initial.roll_deg"] = normal(0, 0.3) } },
//   }
//
// Every run is expanded up front (ExpandRuns, deterministic from the file alone) and every
// derived scenario is loaded by the strict scenario loader before anything runs
// (ValidateCampaign), so a bad path, a negative σ or an empty sweep is refused naming the
// entry: "campaign f.lua: sweep[\"orbit.i_dg\"]: scenario ...: unknown field orbit.i_dg".
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace tiltops::campaign {

// A value a scenario field takes: a number, a string or a boolean.
using ParamValue = std::variant<double, std::string, bool>;

// A Lua literal that reads back as exactly this value ("0.1", "\"paper\"", "true"): strings
// by string.format("%q") rules (any byte, "]]", quotes, newlines, NUL), numbers in shortest
// round-trip form. Throws std::invalid_argument for inf or nan.
std::string ToLuaLiteral(const ParamValue& v);
// A table key: the name itself when it is a Lua name, else ["..."].
std::string ToLuaKey(const std::string& key);
// As shown in tables and CSV cells (numbers in shortest round-trip form, strings bare).
std::string ToText(const ParamValue& v);

struct Distribution {
  enum class Kind { kNormal, kUniform, kChoice };
  Kind kind = Kind::kNormal;
  double a = 0.0, b = 0.0;          // normal: mu, sigma; uniform: low, high
  std::vector<ParamValue> choices;  // choice
};

struct SlurmOptions {
  std::string partition, time, mem;
  std::vector<std::string> extra;  // further sbatch options, e.g. "--qos=short"
};

// A pair of metrics (an error and the filter's own 1-σ for it) whose ratio the report
// tests for consistency: |error|/σ should be below 1 in about 68 % of the runs.
struct Consistency {
  std::string error, sigma;
};

struct Campaign {
  std::string file;         // as given
  std::string name, description;
  std::string scenario;     // resolved path of the base scenario (absolute)
  std::string procedure;    // resolved path (absolute), empty: the ground loop alone
  std::string duration;     // as written (passed to the derived scenario), empty: the scenario's
  double timeout_s = 0.0;   // per run, 0: none
  // Each run's telemetry.csv keeps one row per this period (`tiltops run --telemetry-every`):
  // a Monte Carlo of 100 runs x 3 days at full rate is 4 GB. The summary, hence every metric,
  // still sees every frame. "" or a period <= the frame period: every frame.
  std::string telemetry_every = "1m";
  bool journal = false;     // each run keeps session.db (off by default: ~10 % of a run's CPU)
  std::vector<std::pair<std::string, std::string>> answers;  // --answer KEY=VALUE
  std::vector<std::string> metrics;                           // summary.json paths
  std::vector<Consistency> consistency;
  std::vector<std::string> bands;  // telemetry.csv columns for percentile bands over time
  SlurmOptions slurm;

  bool monte_carlo = false;
  // sweep: the grid's axes, sorted by path; the first varies slowest.
  std::vector<std::pair<std::string, std::vector<ParamValue>>> sweep;
  // cases: an explicit list of runs, each its own set of path = value (sorted by path).
  std::vector<std::vector<std::pair<std::string, ParamValue>>> cases;
  bool has_seed = false;    // sweep: every run's seed (else the scenario's own)
  std::uint64_t seed = 0;
  // monte_carlo: run k has seed seed0 + k and draws `vary` (sorted by path) from it.
  int runs = 0;
  std::uint64_t seed0 = 1;
  std::vector<std::pair<std::string, Distribution>> vary;
};

struct RunSpec {
  int index = 0;
  std::string id;                 // "0007"
  bool has_seed = false;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, ParamValue>> params;  // path -> value, sorted by path
};

// Throws std::invalid_argument "campaign FILE: ..." naming the entry.
Campaign LoadCampaignFile(const std::string& path);
Campaign LoadCampaignString(const std::string& source, const std::string& name);

std::vector<RunSpec> ExpandRuns(const Campaign& c);

// The run's own scenario file: `extends` the base, with the run's seed, the campaign's
// duration and each parameter at its path.
std::string DerivedScenarioSource(const Campaign& c, const RunSpec& run);

// Loads one derived scenario per parameter path (naming the path when it fails), then
// every run's (naming the run and its values). Throws std::invalid_argument.
void ValidateCampaign(const Campaign& c, const std::vector<RunSpec>& runs);

// The campaign's parameter paths in column order.
std::vector<std::string> ParameterPaths(const Campaign& c);

}  // namespace tiltops::campaign
