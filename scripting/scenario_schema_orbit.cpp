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

#include "sim/earth_orientation.hpp"
#include "sim/oem.hpp"
#include "sim/opm.hpp"
#include "sim/units.hpp"

namespace tiltops::scripting::scenario {

namespace fs = std::filesystem;

// --- issue 13: orbit = { opm = "file.opm" } and truth_orbit = { i_deg, raan_deg, a_km, u_deg }
// An OPM path is relative to the scenario file; its state vector gives the epoch and elements.
void ReadOrbitOpm(Reader& r, const Value& v, const std::string& file, sim::OrbitParams& orbit) {
  const sim::EarthOrientationParams eop = orbit.eop;  // ReadOrbitFrame's, for an ITRF message
  if (v.kind != Value::Kind::kString) {
    r.WrongType("opm", v, "a string (path of a CCSDS OPM file)");
    return;
  }
  fs::path path(v.string);
  if (path.is_relative()) path = fs::path(r.checker()->FileOf(v.origin, file)).parent_path() / path;
  try {
    orbit = sim::OpmToOrbitParams(sim::LoadOpmFile(path.string()), eop);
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
    const sim::EarthOrientationParams eop = orbit.eop;
    orbit = sim::OemToOrbitParams(sim::LoadOemFile(path.string()), path.string());
    orbit.eop = eop;
  } catch (const std::invalid_argument& e) {
    r.Invalid("oem", v, "a readable CCSDS OEM (KVN) of a closed Earth orbit", e.what());
  }
}

// --- issue 27: orbit.frame and the Earth orientation parameters (sim/earth_orientation.hpp)
void ReadOrbitFrame(Reader& r, sim::OrbitParams& orbit, bool from_message) {
  if (from_message) {
    r.Known("frame");  // the message's REF_FRAME says it (a base scenario's frame is superseded)
  } else if (const auto f = r.Choice("frame", {"mean_of_date", "EME2000", "GCRF"}, std::string("mean_of_date"))) {
    orbit.given_frame = *sim::ParseInertialFrame(*f);
  }
  constexpr double kArcsec = kPi / (180.0 * 3600.0);
  orbit.eop.dut1_s = *r.NumberOr("dut1_s", 0.0, "s").In(-sim::kMaxAbsDut1_s, sim::kMaxAbsDut1_s, false, false);
  orbit.eop.xp_rad = *r.NumberOr("xp_arcsec", 0.0, "arcsec").In(-1.0, 1.0, true, true) * kArcsec;
  orbit.eop.yp_rad = *r.NumberOr("yp_arcsec", 0.0, "arcsec").In(-1.0, 1.0, true, true) * kArcsec;
}

void ConvertOrbitFrame(sim::OrbitParams& orbit) {
  if (orbit.given_frame == sim::InertialFrame::kMeanOfDate || !std::isfinite(orbit.epoch_unix_s)) return;
  const sim::OrbitElements& el = orbit.elements;
  if (!(el.a_m > kEarthRadius_m) || !(el.e >= 0.0 && el.e < 1.0)) return;  // reported by the reader
  const sim::CartesianState s =
      sim::ConvertInertialState(sim::ElementsToState(el), orbit.given_frame, sim::InertialFrame::kMeanOfDate,
                                sim::TtSecondsSinceJ2000(orbit.epoch_unix_s));
  const double a = el.a_m, e = el.e;
  orbit.elements = sim::StateToElements(s);
  orbit.elements.a_m = a;  // a rotation: the same a and e to the last bit
  orbit.elements.e = e;
}

void ReadOrbitModel(Reader& r, sim::OrbitParams& orbit) {
  r.DescribeField("model", "one of \"two_body\", \"secular\"", "", false, "\"two_body\"");
  if (r.Get("model") == nullptr) return;
  if (const auto m = r.Choice("model", {"two_body", "secular"})) {
    orbit.model = *m == "secular" ? sim::OrbitModel::kSecular : sim::OrbitModel::kTwoBody;
  }
}

void ReadTruthOrbit(Reader& top, sim::OrbitOffset& offset) {
  Reader r = top.Sub("truth_orbit", false);
  if (!r.present()) return;
  offset.i_rad = rad(*r.NumberOr("i_deg", 0.0, kDeg).In(-10.0, 10.0, true, true));
  offset.raan_rad = rad(*r.NumberOr("raan_deg", 0.0, kDeg).In(-180.0, 180.0, true, true));
  offset.a_m = *r.NumberOr("a_km", 0.0, "km").In(-1000.0, 1000.0, true, true) * 1000.0;
  offset.u_rad = rad(*r.NumberOr("u_deg", 0.0, kDeg).In(-180.0, 180.0, true, true));
  r.Finish();
}


}  // namespace tiltops::scripting::scenario
