// CCSDS OEM (KVN) writer and reader; see sim/oem.hpp.
#include "sim/oem.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "sim/earth.hpp"
#include "sim/earth_orientation.hpp"
#include "sim/opm.hpp"
#include "sim/units.hpp"
#include "util/echo_value.hpp"
#include "util/input_file.hpp"
#include "util/number.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::sim {
namespace {

std::string EpochText(double unix_s) {
  const double whole = std::floor(unix_s);
  const std::string base = FormatIsoUtc(whole);  // YYYY-MM-DDThh:mm:ssZ
  char frac[16];
  std::snprintf(frac, sizeof frac, "%.6f", unix_s - whole);
  return base.substr(0, base.size() - 1) + std::string(frac).substr(1);
}

double ParseEpoch(const std::string& text, const std::string& where) {
  std::string s = text;
  double frac = 0.0;
  if (const auto dot = s.find('.'); dot != std::string::npos) {
    char* end = nullptr;
    frac = std::strtod(s.c_str() + dot, &end);
    if (*end != '\0') throw std::invalid_argument(where + ": epoch fraction must be digits, got \"" + text + "\"");
    s.resize(dot);
  }
  try {
    return ParseIsoUtc(s + "Z") + frac;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
}

std::string Trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return std::string(s.substr(b, e - b));
}

}  // namespace

std::string WriteOem(const OemMetadata& meta, const std::vector<OemState>& states) {
  if (states.empty()) throw std::invalid_argument("WriteOem: no states to write");
  for (std::size_t k = 1; k < states.size(); ++k) {
    if (!(states[k].t_unix_s > states[k - 1].t_unix_s)) {
      throw std::invalid_argument("WriteOem: state times must increase (state " + std::to_string(k + 1) + ")");
    }
  }
  std::ostringstream os;
  const std::string created =
      meta.creation_date.empty() ? EpochText(states.front().t_unix_s).substr(0, 19) : meta.creation_date;
  os << "CCSDS_OEM_VERS = 2.0\nCREATION_DATE = " << created << "\nORIGINATOR = " << meta.originator
     << "\n\nMETA_START\nOBJECT_NAME = " << meta.object_name << "\nOBJECT_ID = " << meta.object_id
     << "\nCENTER_NAME = EARTH\nREF_FRAME = EME2000\nTIME_SYSTEM = UTC\nSTART_TIME = "
     << EpochText(states.front().t_unix_s) << "\nSTOP_TIME = " << EpochText(states.back().t_unix_s)
     << "\nMETA_STOP\n\n";
  char line[256];
  for (const OemState& s : states) {
    std::snprintf(line, sizeof line, "%s %.17g %.17g %.17g %.17g %.17g %.17g\n",
                  EpochText(s.t_unix_s).c_str(), s.state.r_m.x() / 1e3, s.state.r_m.y() / 1e3,
                  s.state.r_m.z() / 1e3, s.state.v_m_s.x() / 1e3, s.state.v_m_s.y() / 1e3,
                  s.state.v_m_s.z() / 1e3);
    os << line;
  }
  return os.str();
}

namespace {

// The keywords of an OEM (502.0-B-2 §5.2) this reader takes: the header's, and the
// metadata's (required ones first: a segment without them is not an OEM of this orbit).
const std::vector<std::string> kHeaderKeys = {"CREATION_DATE", "ORIGINATOR", "MESSAGE_ID"};
// CENTER_NAME, REF_FRAME and TIME_SYSTEM say what the numbers mean: a segment without them
// is refused. The standard's other mandatory keys (OBJECT_NAME, OBJECT_ID, START_TIME,
// STOP_TIME) are taken when given: the files of earlier tiltops rounds lack some of them.
const std::vector<std::string> kRequiredMeta = {"CENTER_NAME", "REF_FRAME", "TIME_SYSTEM"};
const std::vector<std::string> kOptionalMeta = {"OBJECT_NAME", "OBJECT_ID", "START_TIME", "STOP_TIME",
                                                "USEABLE_START_TIME", "USEABLE_STOP_TIME", "INTERPOLATION",
                                                "INTERPOLATION_DEGREE", "COMMENT"};

bool In(const std::vector<std::string>& keys, const std::string& k) {
  return std::find(keys.begin(), keys.end(), k) != keys.end();
}

}  // namespace

Oem ParseOem(std::string_view text, const std::string& source) {
  Oem out;
  int n = 0;
  bool in_meta = false, seen_meta = false, version = false, meta_closed = false;
  std::set<std::string> meta_keys;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string line =
        Trim(text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++n;
    const std::string where = source + ":" + std::to_string(n);
    if (line.empty() || line.rfind("COMMENT", 0) == 0) continue;
    if (line == "META_START") {
      if (!version) throw std::invalid_argument(where + ": META_START before CCSDS_OEM_VERS");
      if (seen_meta) throw std::invalid_argument(where + ": META_START: only one segment is supported");
      in_meta = seen_meta = true;
      continue;
    }
    if (line == "META_STOP") {
      if (!in_meta) throw std::invalid_argument(where + ": META_STOP without META_START");
      for (const std::string& k : kRequiredMeta) {
        if (meta_keys.count(k) == 0) throw std::invalid_argument(where + ": META_STOP: the metadata lacks " + k + " (the metadata says what the numbers mean: CENTER_NAME, REF_FRAME and TIME_SYSTEM)");
      }
      in_meta = false;
      meta_closed = true;
      continue;
    }
    if (line.rfind("COVARIANCE_START", 0) == 0) {
      throw std::invalid_argument(where + ": COVARIANCE_START: covariance blocks are not supported (give the OEM without them)");
    }
    const auto eq = line.find('=');
    if (eq != std::string::npos) {
      const std::string key = Trim(std::string_view(line).substr(0, eq));
      const std::string val = Trim(std::string_view(line).substr(eq + 1));
      if (key == "CCSDS_OEM_VERS") {
        if (version) throw std::invalid_argument(where + ": CCSDS_OEM_VERS appears twice");
        if (val != "1.0" && val != "2.0" && val != "3.0") throw std::invalid_argument(where + ": CCSDS_OEM_VERS must be 1.0, 2.0 or 3.0, got " + util::QuoteForMessage(val));
        version = true;
        continue;
      }
      if (!version) throw std::invalid_argument(where + ": " + key + " before CCSDS_OEM_VERS");
      if (in_meta) {
        if (!In(kRequiredMeta, key) && !In(kOptionalMeta, key)) throw std::invalid_argument(where + ": " + key + " is not an OEM metadata keyword this reader supports");
        if (!meta_keys.insert(key).second) throw std::invalid_argument(where + ": " + key + " appears twice");
      } else if (seen_meta || !In(kHeaderKeys, key)) {
        throw std::invalid_argument(where + ": " + key + (seen_meta ? " is outside the metadata (META_START ... META_STOP)" : " is not an OEM header keyword this reader supports"));
      }
      if (key == "CENTER_NAME" && val != "EARTH") throw std::invalid_argument(where + ": CENTER_NAME must be EARTH, got " + val);
      if (key == "REF_FRAME" && val != "EME2000" && val != "GCRF") throw std::invalid_argument(where + ": REF_FRAME must be EME2000 or GCRF, got " + val);
      if (key == "TIME_SYSTEM" && val != "UTC") throw std::invalid_argument(where + ": TIME_SYSTEM must be UTC, got " + val);
      if (key == "OBJECT_NAME") out.meta.object_name = val;
      if (key == "OBJECT_ID") out.meta.object_id = val;
      if (key == "ORIGINATOR") out.meta.originator = val;
      if (key == "CREATION_DATE") out.meta.creation_date = val;
      continue;
    }
    if (in_meta || !meta_closed) throw std::invalid_argument(where + ": ephemeris line outside a data section (after META_STOP)");
    std::istringstream is(line);
    std::string epoch;
    double v[6];
    is >> epoch;
    static const char* kNames[6] = {"X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT"};
    for (int k = 0; k < 6; ++k) {
      std::string word, why;
      if (!(is >> word)) throw std::invalid_argument(where + ": ephemeris line needs EPOCH X Y Z X_DOT Y_DOT Z_DOT");
      const auto x = util::TryParseDecimal(word, why);  // the one decimal grammar (util/number.hpp)
      if (!x) throw std::invalid_argument(where + ": " + kNames[k] + " must be a number, got " + util::QuoteForMessage(word) + ": " + why);
      v[k] = *x;
    }
    std::string extra;
    if (is >> extra) throw std::invalid_argument(where + ": unexpected " + util::QuoteForMessage(extra) + " (accelerations are not supported)");
    OemState s;
    s.t_unix_s = ParseEpoch(epoch, where);
    if (!out.states.empty() && !(s.t_unix_s > out.states.back().t_unix_s)) {
      throw std::invalid_argument(where + ": EPOCH must be later than the line before");
    }
    // A state of an Earth orbit: outside the Earth, within the Moon's distance, slower than
    // escape from the surface (each line, not only the first that becomes the orbit).
    const double r_km = std::hypot(v[0], v[1], v[2]), v_km_s = std::hypot(v[3], v[4], v[5]);
    if (!(r_km > kEarthRadius_m / 1e3 && r_km < 400000.0) || !(v_km_s < 11.2)) {
      throw std::invalid_argument(where + ": the state |r| = " + std::to_string(r_km) + " km, |v| = " + std::to_string(v_km_s) +
                                  " km/s is not of an Earth orbit (|r| in (6378, 400000) km, |v| < 11.2 km/s)");
    }
    s.state.r_m = Eigen::Vector3d(v[0], v[1], v[2]) * 1e3;
    s.state.v_m_s = Eigen::Vector3d(v[3], v[4], v[5]) * 1e3;
    out.states.push_back(s);
  }
  if (!version) throw std::invalid_argument(source + ":1: CCSDS_OEM_VERS missing");
  if (!seen_meta) throw std::invalid_argument(source + ":" + std::to_string(n) + ": META_START missing: an OEM needs its metadata");
  if (in_meta) throw std::invalid_argument(source + ":" + std::to_string(n) + ": META_STOP missing");
  if (out.states.empty()) throw std::invalid_argument(source + ":" + std::to_string(n) + ": no ephemeris lines");
  return out;
}

std::vector<OemState> TwoBodyEphemeris(const OrbitParams& orbit, double duration_s, double step_s, double start_s) {
  if (!(step_s > 0.0) || !(duration_s >= 0.0)) {
    throw std::invalid_argument("TwoBodyEphemeris: step must be > 0 and duration >= 0");
  }
  std::vector<OemState> out;
  const long n = static_cast<long>(std::floor(duration_s / step_s + 1e-9));
  // The orbit is in the mean equator and equinox of its epoch: back to EME2000 for the message.
  const EarthOrientation earth(orbit.epoch_utc, orbit.epoch_unix_s, orbit.eop);
  const Eigen::Matrix3d to_eme2000 = earth.InertialFromEme2000().transpose();
  for (long k = 0; k <= n; ++k) {
    const double t = start_s + static_cast<double>(k) * step_s;
    const CartesianState s = ElementsToState(PropagateElements(orbit.elements, t));
    out.push_back({earth.unix_utc_at(t), {to_eme2000 * s.r_m, to_eme2000 * s.v_m_s}});
  }
  return out;
}

Oem LoadOemFile(const std::string& path) {
  return ParseOem(util::ReadInputFile(path, util::input::kOem), path);  // issue 26
}

OrbitParams OemToOrbitParams(const Oem& oem, const std::string& source) {
  if (oem.states.empty()) throw std::invalid_argument(source + ": no ephemeris lines");
  Opm opm;
  opm.source = source + " (first state vector)";
  opm.ref_frame = "EME2000";  // ParseOem accepts EME2000 and GCRF only; both are the project's frame
  opm.time_system = "UTC";
  opm.center_name = "EARTH";
  opm.object_name = oem.meta.object_name;
  opm.object_id = oem.meta.object_id;
  opm.epoch_unix_s = oem.states.front().t_unix_s;
  opm.state = oem.states.front().state;
  return OpmToOrbitParams(opm);
}

}  // namespace tiltops::sim
