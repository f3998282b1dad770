// CCSDS OEM (KVN) writer and reader; see sim/oem.hpp.
#include "sim/oem.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/earth.hpp"
#include "sim/earth_orientation.hpp"
#include "sim/opm.hpp"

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

Oem ParseOem(std::string_view text, const std::string& source) {
  Oem out;
  int n = 0;
  bool in_meta = false, seen_meta = false, version = false;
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
      if (seen_meta) throw std::invalid_argument(where + ": META_START: only one segment is supported");
      in_meta = seen_meta = true;
      continue;
    }
    if (line == "META_STOP") {
      in_meta = false;
      continue;
    }
    const auto eq = line.find('=');
    if (eq != std::string::npos) {
      const std::string key = Trim(std::string_view(line).substr(0, eq));
      const std::string val = Trim(std::string_view(line).substr(eq + 1));
      if (key == "CCSDS_OEM_VERS") { version = true; continue; }
      if (!version) throw std::invalid_argument(where + ": " + key + " before CCSDS_OEM_VERS");
      if (key == "CENTER_NAME" && val != "EARTH") throw std::invalid_argument(where + ": CENTER_NAME must be EARTH, got " + val);
      if (key == "REF_FRAME" && val != "EME2000" && val != "GCRF") throw std::invalid_argument(where + ": REF_FRAME must be EME2000 or GCRF, got " + val);
      if (key == "TIME_SYSTEM" && val != "UTC") throw std::invalid_argument(where + ": TIME_SYSTEM must be UTC, got " + val);
      if (key == "OBJECT_NAME") out.meta.object_name = val;
      if (key == "OBJECT_ID") out.meta.object_id = val;
      if (key == "ORIGINATOR") out.meta.originator = val;
      if (key == "CREATION_DATE") out.meta.creation_date = val;
      continue;
    }
    if (in_meta || !seen_meta) throw std::invalid_argument(where + ": ephemeris line outside a data section");
    std::istringstream is(line);
    std::string epoch;
    double v[6];
    is >> epoch;
    for (double& x : v) {
      if (!(is >> x)) throw std::invalid_argument(where + ": ephemeris line needs EPOCH X Y Z X_DOT Y_DOT Z_DOT");
    }
    std::string extra;
    if (is >> extra) throw std::invalid_argument(where + ": unexpected '" + extra + "' (accelerations are not supported)");
    OemState s;
    s.t_unix_s = ParseEpoch(epoch, where);
    if (!out.states.empty() && !(s.t_unix_s > out.states.back().t_unix_s)) {
      throw std::invalid_argument(where + ": EPOCH must be later than the line before");
    }
    s.state.r_m = Eigen::Vector3d(v[0], v[1], v[2]) * 1e3;
    s.state.v_m_s = Eigen::Vector3d(v[3], v[4], v[5]) * 1e3;
    out.states.push_back(s);
  }
  if (!version) throw std::invalid_argument(source + ":1: CCSDS_OEM_VERS missing");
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
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::invalid_argument(path + ": cannot open the OEM file");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (ss.str().size() > (16u << 20)) throw std::invalid_argument(path + ": larger than 16 MiB: not an OEM of one satellite");
  return ParseOem(ss.str(), path);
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
