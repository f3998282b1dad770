// Internal to the scenario loader: step 3, the schema. Each section of a scenario file is
// read by one function `void ReadX(Reader& top, sim::XParams&)` that reads its fields,
// checks them, converts them to SI units and radians, and calls Finish(); BuildScenario
// calls them in order. A new section is a new Read function (in scenario_schema.cpp or a
// file of its own, declared here) and one line in BuildScenario.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scripting/scenario_reader.hpp"
#include "sim/scenario.hpp"

namespace tiltops::scripting::scenario {

inline constexpr std::string_view kDeg = "deg";  // the unit of angles in messages

// The merged table of a scenario -> sim::Scenario. Throws std::invalid_argument with every
// problem found, one "scenario FILE: ..." line each.
sim::Scenario BuildScenario(const Table& root, const std::string& file, const Sources& sources);
// BuildScenario's reading: every section into s, every problem into checker (which it does
// not throw); the ranges of the model are not checked. A recording checker
// (Checker::Record) records every field read: the docs (scenario_schema_docs.cpp).
void ReadScenarioFields(Checker& checker, const Table& root, const std::string& file, sim::Scenario& s);

// Sections in files of their own.
//   scenario_schema_service.cpp (issue 14)
void ReadSlot(Reader& r, sim::OrbitParams& orbit);
void ReadServiceTolerances(Reader& r, sim::Tolerances& tol);
void ReadService(Reader& top, const sim::OrbitParams& orbit, sim::ServiceParams& sv);
//   scenario_schema_orbit.cpp (issue 13)
void ReadOrbitOpm(Reader& r, const Value& v, const std::string& file, sim::OrbitParams& orbit);
void ReadOrbitOem(Reader& r, const Value& v, const std::string& file, sim::OrbitParams& orbit);
void ReadTruthOrbit(Reader& top, sim::OrbitOffset& offset);
// orbit.frame = "mean_of_date" (default) | "EME2000" | "GCRF", orbit.dut1_s, xp_arcsec, yp_arcsec
// (issue 27); ConvertOrbitFrame turns the elements into the mean of the epoch.
void ReadOrbitFrame(Reader& orbit_reader, sim::OrbitParams& orbit, bool from_message);
void ConvertOrbitFrame(sim::OrbitParams& orbit);
// orbit.model = "two_body" (default) | "secular" (issue 13).
void ReadOrbitModel(Reader& orbit_reader, sim::OrbitParams& orbit);
//   scenario_schema_pivot.cpp (issue 12): control.pivot.mode and update_s
void ReadPivotMode(Reader& p, sim::ControlParams& control);
//   scenario_schema_limits.cpp (issue 9)
void ReadLimits(Reader& top, std::vector<sim::LimitSetting>& limits);
void CheckLimits(Checker& checker, const sim::Scenario& s);
//   scenario_schema_faults.cpp (issue 11)
void ReadFaults(Reader& top, std::vector<sim::FaultSpec>& faults);

// The time grammar the schema uses (defined in scenario_loader.cpp). why says what is wrong.
// "90", "90s", "15m", "6h", "3d", "1.5d" -> seconds.
std::optional<double> TryParseDuration(std::string_view text, std::string& why);
// "YYYY-MM-DDTHH:MM:SSZ" -> seconds since the Unix epoch.
std::optional<double> TryParseUtc(std::string_view s, std::string& why);

}  // namespace tiltops::scripting::scenario
