// The scenario's orbit data from flight dynamics (issue 13): orbit = { opm = "file.opm" },
// orbit = { oem = "file.oem" } (the first state of an ephemeris, e.g. another run's)
// and truth_orbit = { i_deg, raan_deg, a_km, u_deg } (how far the truth is from what the
// ground believes).
#include "scripting/scenario_schema.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "sim/oem.hpp"
#include "sim/opm.hpp"
#include "sim/units.hpp"

namespace tiltops::scripting::scenario {

namespace fs = std::filesystem;

// --- issue 13: orbit = { opm = "file.opm" } and truth_orbit = { i_deg, raan_deg, a_km, u_deg }
// An OPM path is relative to the scenario file; its state vector gives the epoch and elements.
void ReadOrbitOpm(Reader& r, const Value& v, const std::string& file, sim::OrbitParams& orbit) {
  if (v.kind != Value::Kind::kString) {
    r.WrongType("opm", v, "a string (path of a CCSDS OPM file)");
    return;
  }
  fs::path path(v.string);
  if (path.is_relative()) path = fs::path(r.checker()->FileOf(v.origin, file)).parent_path() / path;
  try {
    orbit = sim::OpmToOrbitParams(sim::LoadOpmFile(path.string()));
  } catch (const std::invalid_argument& e) {
    r.Invalid("opm", v, "a readable CCSDS OPM (KVN) of a closed Earth orbit", e.what());
  }
}

// An OEM path is relative to the scenario file; its first state vector gives the epoch and
// elements, converted as an OPM's state vector is (sim::OemToOrbitParams).
void ReadOrbitOem(Reader& r, const Value& v, const std::string& file, sim::OrbitParams& orbit) {
  if (v.kind != Value::Kind::kString) {
    r.WrongType("oem", v, "a string (path of a CCSDS OEM file)");
    return;
  }
  fs::path path(v.string);
  if (path.is_relative()) path = fs::path(r.checker()->FileOf(v.origin, file)).parent_path() / path;
  try {
    orbit = sim::OemToOrbitParams(sim::LoadOemFile(path.string()), path.string());
  } catch (const std::invalid_argument& e) {
    r.Invalid("oem", v, "a readable CCSDS OEM (KVN) of a closed Earth orbit", e.what());
  }
}

void ReadOrbitModel(Reader& r, sim::OrbitParams& orbit) {
  if (r.Get("model") == nullptr) return;
  if (const auto m = r.Choice("model", {"two_body", "secular"})) {
    orbit.model = *m == "secular" ? sim::OrbitModel::kSecular : sim::OrbitModel::kTwoBody;
  }
}

void ReadTruthOrbit(Reader& top, sim::OrbitOffset& offset) {
  Reader r = top.Sub("truth_orbit", false);
  if (!r.present()) return;
  offset.i_rad = rad(*r.NumberOr("i_deg", 0.0).In(-10.0, 10.0, true, true));
  offset.raan_rad = rad(*r.NumberOr("raan_deg", 0.0).In(-180.0, 180.0, true, true));
  offset.a_m = *r.NumberOr("a_km", 0.0).In(-1000.0, 1000.0, true, true) * 1000.0;
  offset.u_rad = rad(*r.NumberOr("u_deg", 0.0).In(-180.0, 180.0, true, true));
  r.Finish();
}


}  // namespace tiltops::scripting::scenario
