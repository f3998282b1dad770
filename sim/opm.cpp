// CCSDS OPM (KVN) reader; see sim/opm.hpp.
#include "sim/opm.hpp"

#include "sim/orbit_checks.hpp"
#include "util/number.hpp"
#include "util/time_grammar.hpp"

#include "sim/xml_lite.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "sim/earth.hpp"
#include "sim/earth_orientation.hpp"
#include "sim/units.hpp"
#include "util/input_file.hpp"

namespace tiltops::sim {
namespace {

struct Entry {
  std::string value;
  std::string unit;
  int line = 0;
};

// Keywords of the standard this reader knows, with the unit each must carry if bracketed.
const std::map<std::string, std::string>& Known() {
  static const std::map<std::string, std::string> k = {
      {"CCSDS_OPM_VERS", ""}, {"CREATION_DATE", ""}, {"ORIGINATOR", ""}, {"MESSAGE_ID", ""},
      {"OBJECT_NAME", ""}, {"OBJECT_ID", ""}, {"CENTER_NAME", ""}, {"REF_FRAME", ""},
      {"REF_FRAME_EPOCH", ""}, {"TIME_SYSTEM", ""}, {"EPOCH", ""},
      {"X", "km"}, {"Y", "km"}, {"Z", "km"}, {"X_DOT", "km/s"}, {"Y_DOT", "km/s"},
      {"Z_DOT", "km/s"}, {"SEMI_MAJOR_AXIS", "km"}, {"ECCENTRICITY", ""},
      {"INCLINATION", "deg"}, {"RA_OF_ASC_NODE", "deg"}, {"ARG_OF_PERICENTER", "deg"},
      {"TRUE_ANOMALY", "deg"}, {"MEAN_ANOMALY", "deg"}, {"GM", "km**3/s**2"},
      // Recognised, not used:
      {"MASS", "kg"}, {"SOLAR_RAD_AREA", "m**2"}, {"SOLAR_RAD_COEFF", ""}, {"DRAG_AREA", "m**2"},
      {"DRAG_COEFF", ""}, {"COV_REF_FRAME", ""}};
  return k;
}

// Covariance terms (CX_X ... CZ_DOT_Z_DOT): read as numbers (garbage is refused), not used.
bool IsCovariance(const std::string& key) {
  return key.size() >= 3 && key[0] == 'C' && (key[1] == 'X' || key[1] == 'Y' || key[1] == 'Z') && key[2] == '_';
}
// User-defined parameters: the message's own, not used.
bool IgnoredFamily(const std::string& key) { return key.rfind("USER_DEFINED_", 0) == 0; }

std::string Trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return std::string(s.substr(b, e - b));
}

// The range of each number of the message (the standard's units): generous bounds of an
// Earth orbit, so that only nonsense is refused here; the orbit's own checks follow
// (sim/orbit_checks.hpp).
util::Field RangeOf(const std::string& key) {
  static const std::map<std::string, util::Field> kRanges = {
      {"X", {"X", "km", -1e6, 1e6}}, {"Y", {"Y", "km", -1e6, 1e6}}, {"Z", {"Z", "km", -1e6, 1e6}},
      {"X_DOT", {"X_DOT", "km/s", -100.0, 100.0}}, {"Y_DOT", {"Y_DOT", "km/s", -100.0, 100.0}},
      {"Z_DOT", {"Z_DOT", "km/s", -100.0, 100.0}}, {"SEMI_MAJOR_AXIS", {"SEMI_MAJOR_AXIS", "km", -1e6, 1e6}},
      {"ECCENTRICITY", {"ECCENTRICITY", "", -1e3, 1e3}}, {"INCLINATION", {"INCLINATION", "deg", -360.0, 360.0}},
      {"RA_OF_ASC_NODE", {"RA_OF_ASC_NODE", "deg", -360.0, 360.0}},
      {"ARG_OF_PERICENTER", {"ARG_OF_PERICENTER", "deg", -360.0, 360.0}},
      {"TRUE_ANOMALY", {"TRUE_ANOMALY", "deg", -360.0, 360.0}}, {"MEAN_ANOMALY", {"MEAN_ANOMALY", "deg", -360.0, 360.0}},
      {"GM", {"GM", "km**3/s**2", -1e7, 1e7}}};
  const auto it = kRanges.find(key);
  return it != kRanges.end() ? it->second : util::Field{key, ""};
}

class Reader {
 public:
  Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(int line, const std::string& key, const std::string& what) const {
    std::ostringstream os;
    os << source_ << ":" << line << ": " << key << " " << what;
    throw std::invalid_argument(os.str());
  }

  void Parse(std::string_view text) {
    int line_no = 0;
    std::size_t pos = 0;
    while (pos <= text.size()) {
      const std::size_t nl = text.find('\n', pos);
      const std::string_view raw =
          text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
      pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
      ++line_no;
      const std::string line = Trim(raw);
      if (line.empty()) continue;
      if (line.rfind("COMMENT", 0) == 0 && (line.size() == 7 || line[7] == ' ' || line[7] == '\t')) {
        continue;
      }
      const std::size_t eq = line.find('=');
      if (eq == std::string::npos) Fail(line_no, Trim(line.substr(0, line.find(' '))), "has no '=' (KVN lines are KEYWORD = value)");
      const std::string key = Trim(std::string_view(line).substr(0, eq));
      std::string value = Trim(std::string_view(line).substr(eq + 1));
      if (key.empty()) Fail(line_no, "(none)", "line starts with '=': the keyword is missing");
      if (entries_.empty() && key != "CCSDS_OPM_VERS") {
        Fail(line_no, key, "before CCSDS_OPM_VERS: an OPM starts with its version line");
      }
      std::string unit;
      if (!value.empty() && value.back() == ']') {
        const std::size_t lb = value.rfind('[');
        if (lb == std::string::npos) Fail(line_no, key, "has a ']' without '[' in its value");
        unit = Trim(std::string_view(value).substr(lb + 1, value.size() - lb - 2));
        value = Trim(std::string_view(value).substr(0, lb));
      }
      Add(line_no, key, value, unit);
    }
    if (entries_.empty()) Fail(line_no, "CCSDS_OPM_VERS", "missing: the message is empty");
  }

  // One KEYWORD = value [unit] of the message (a KVN line or an XML element) on `line`.
  void Add(int line, const std::string& key, const std::string& value, const std::string& unit) {
    if (entries_.empty() && key != "CCSDS_OPM_VERS") {
      Fail(line, key, "before CCSDS_OPM_VERS: an OPM starts with its version line");
    }
    if (value.empty()) Fail(line, key, "has an empty value");
    // A maneuver changes the orbit after its ignition: taking the state without it would fly
    // the wrong orbit, so a message with one is refused rather than half read.
    if (key.rfind("MAN_", 0) == 0) {
      Fail(line, key, "is a maneuver; maneuvers are not supported (give the OPM of the orbit after the burn)");
    }
    if (IsCovariance(key)) {
      std::string why;
      if (!util::TryParseDecimal(value, why)) Fail(line, key, "(covariance) must be a number, got " + util::QuoteForMessage(value) + ": " + why);
      ++covariance_terms_;
      return;
    }
    const auto known = Known().find(key);
    if (known == Known().end()) {
      if (IgnoredFamily(key)) return;
      Fail(line, key, "is not an OPM keyword this reader supports");
    }
    if (!unit.empty()) {
      std::string a = unit, b = known->second;
      for (auto& c : a) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      for (auto& c : b) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      if (a != b) {
        Fail(line, key, "unit [" + unit + "] is not the standard's" +
                               (known->second.empty() ? std::string(" (none)") : " [" + known->second + "]"));
      }
    }
    if (entries_.count(key) != 0) {
      Fail(line, key, "appears twice (first on line " + std::to_string(entries_[key].line) + ")");
    }
    entries_[key] = Entry{value, unit, line};
    last_line_ = line;
  }
  // The end of the message: it must have had something in it.
  void Finish(int line) const {
    if (entries_.empty()) Fail(line, "CCSDS_OPM_VERS", "missing: the message is empty");
  }

  bool Has(const std::string& key) const { return entries_.count(key) != 0; }
  const Entry& Get(const std::string& key, const std::string& why = "is required") const {
    const auto it = entries_.find(key);
    if (it == entries_.end()) Fail(last_line_, key, "missing: " + why);
    return it->second;
  }
  // The one decimal grammar (util/number.hpp): no hex floats, inf, nan or trailing text.
  // And the keyword's range (kKeywordRanges): a state of 1e300 km is a typo, not an orbit.
  double Number(const std::string& key, const std::string& why = "is required") const {
    const Entry& e = Get(key, why);
    std::string not_a_number;
    const auto v = util::TryParseDecimal(e.value, not_a_number);
    if (!v) Fail(e.line, key, "must be a number, got " + util::QuoteForMessage(e.value) + ": " + not_a_number);
    const util::Field field = RangeOf(key);
    const auto checked = util::TryCheckNumber(*v, field, not_a_number);
    if (!checked) {
      Fail(e.line, key, "must be a number in " + util::FormatRange(field) + ", got " + util::QuoteForMessage(e.value) +
                            ": " + not_a_number);
    }
    return *checked;
  }
  int covariance_terms() const { return covariance_terms_; }
  int Line(const std::string& key) const { return Has(key) ? entries_.at(key).line : last_line_; }

 private:
  std::string source_;
  std::map<std::string, Entry> entries_;
  int last_line_ = 0;
  int covariance_terms_ = 0;
};

// The XML form (CCSDS 502.0-B-2 annex, 505.0-B): <opm id="CCSDS_OPM_VERS" version="2.0">
// <header>…</header><body><segment><metadata>…</metadata><data><stateVector>…</stateVector>
// [<keplerianElements>…</keplerianElements>] …</data></segment></body></opm>. Each leaf element
// is the KVN keyword of its name, its text the value and its units attribute the unit; the
// keyword checks are the KVN reader's, with the element's line.
void ReadXml(Reader& r, const XmlElement& root, const std::string& source) {
  const auto fail = [&](int line, const std::string& what, const std::string& why) {
    throw std::invalid_argument(source + ":" + std::to_string(line) + ": " + what + " " + why);
  };
  if (root.name != "opm") fail(root.line, "<" + root.name + ">", "is not an OPM: the root element must be <opm>");
  const std::string* version = root.Attribute("version");
  if (version == nullptr) fail(root.line, "<opm>", "needs its version attribute (version=\"2.0\")");
  r.Add(root.line, "CCSDS_OPM_VERS", *version, "");
  // Which containers may hold which: the rest of the tree is keyword leaves.
  static const std::map<std::string, std::vector<std::string>> kContainers = {
      {"opm", {"header", "body"}},
      {"body", {"segment"}},
      {"segment", {"metadata", "data"}},
      {"data", {"stateVector", "keplerianElements", "spacecraftParameters", "covarianceMatrix",
                "maneuverParameters", "userDefinedParameters"}},
      {"header", {}}, {"metadata", {}}, {"stateVector", {}}, {"keplerianElements", {}},
      {"spacecraftParameters", {}}, {"covarianceMatrix", {}}, {"maneuverParameters", {}},
      {"userDefinedParameters", {}}};
  const auto walk = [&](const auto& self, const XmlElement& e) -> void {
    const auto& allowed = kContainers.at(e.name);
    const bool holds_keywords = allowed.empty();
    if (!e.text.empty()) fail(e.line, "<" + e.name + ">", "holds text \"" + e.text.substr(0, 40) + "\": only elements go there");
    for (const XmlElement& c : e.children) {
      if (c.name == "COMMENT") continue;
      if (kContainers.count(c.name) != 0) {
        if (std::find(allowed.begin(), allowed.end(), c.name) == allowed.end()) {
          fail(c.line, "<" + c.name + ">", "does not belong inside <" + e.name + ">");
        }
        self(self, c);
        continue;
      }
      if (!holds_keywords) {
        fail(c.line, "<" + c.name + ">", "does not belong inside <" + e.name + ">" +
                                            (Known().count(c.name) ? " (keywords go inside its sections)" : ""));
      }
      if (!c.children.empty()) fail(c.line, "<" + c.name + ">", "is a keyword: it holds a value, not elements");
      if (c.name == "USER_DEFINED") continue;
      const std::string* units = c.Attribute("units");
      r.Add(c.line, c.name, c.text, units ? *units : std::string());
    }
  };
  walk(walk, root);
}

double ParseEpoch(const Reader& r, const std::string& text, int line) {
  // YYYY-MM-DDThh:mm:ss[.d...][Z]
  std::string s = text;
  if (!s.empty() && s.back() == 'Z') s.pop_back();
  double frac = 0.0;
  if (const std::size_t dot = s.find('.'); dot != std::string::npos) {
    const std::string f = s.substr(dot);
    bool digits = f.size() > 1;
    for (std::size_t i = 1; i < f.size(); ++i) digits = digits && std::isdigit(static_cast<unsigned char>(f[i]));
    if (!digits) r.Fail(line, "EPOCH", "fraction of a second must be digits, got \"" + text + "\"");
    frac = std::strtod(f.c_str(), nullptr);
    s.resize(dot);
  }
  if (s.size() == 17 && s[4] == '-' && s[8] == 'T') {
    r.Fail(line, "EPOCH", "day-of-year form YYYY-DDDThh:mm:ss is not supported, got \"" + text + "\"");
  }
  try {
    return ParseIsoUtc(s + "Z") + frac;
  } catch (const std::invalid_argument& e) {
    r.Fail(line, "EPOCH", std::string("must be YYYY-MM-DDThh:mm:ss[.fff] UTC: ") + e.what());
  }
}

bool IsItrf(const std::string& f) { return f.rfind("ITRF", 0) == 0; }

void CheckElliptic(const Opm& opm, const OrbitElements* el, const CartesianState* s, double mu) {
  if (el != nullptr && !(el->e < 1.0)) {
    throw std::invalid_argument(opm.source + ": ECCENTRICITY " + std::to_string(el->e) +
                                ": the orbit is hyperbolic or parabolic (e >= 1); tiltops "
                                "operates a satellite in a closed Earth orbit");
  }
  if (s != nullptr) {
    const double energy = 0.5 * s->v_m_s.squaredNorm() - mu / s->r_m.norm();
    if (!(energy < 0.0)) {
      throw std::invalid_argument(opm.source + ": state vector: specific energy " +
                                  std::to_string(energy) +
                                  " J/kg >= 0: the orbit is hyperbolic or parabolic, not a "
                                  "closed Earth orbit");
    }
  }
}

// The Keplerian block is optional and redundant: it must describe the state vector's orbit.
// A block that contradicts the state (another orbit, a stale copy) is refused, not silently
// ignored. Compared in position and velocity, with the message's GM: the tolerance (1 km,
// 0.1 m/s) is far above the rounding of printed elements and far below any real difference.
void CheckKeplerianAgrees(const Reader& r, const Opm& o) {
  const CartesianState k = ElementsToState(o.keplerian, o.gm_m3_s2);
  const double dr_km = (k.r_m - o.state.r_m).norm() / 1000.0;
  const double dv_m_s = (k.v_m_s - o.state.v_m_s).norm();
  if (dr_km > 1.0 || dv_m_s > 0.1) {
    r.Fail(r.Line("SEMI_MAJOR_AXIS"), "SEMI_MAJOR_AXIS",
           fmt::format("...: the Keplerian elements contradict the state vector (they put the satellite {:.3f} km and "
                       "{:.4f} m/s away from it; at most 1 km and 0.1 m/s): give one orbit, or leave the elements out",
                       dr_km, dv_m_s));
  }
}

}  // namespace

Opm ParseOpm(std::string_view text, const std::string& source) {
  Reader r(source);
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && text[first] == '<') {  // the XML form
    ReadXml(r, ParseXml(text, source), source);
    r.Finish(1);
  } else {
    r.Parse(text);
  }
  Opm o;
  o.source = source;
  o.version = r.Get("CCSDS_OPM_VERS").value;
  if (o.version != "1.0" && o.version != "2.0" && o.version != "3.0") {
    r.Fail(r.Line("CCSDS_OPM_VERS"), "CCSDS_OPM_VERS", "must be 1.0, 2.0 or 3.0, got " + o.version);
  }
  o.creation_date = r.Get("CREATION_DATE", "the header needs it").value;
  o.originator = r.Get("ORIGINATOR", "the header needs it").value;
  o.object_name = r.Get("OBJECT_NAME", "the metadata needs it").value;
  o.object_id = r.Get("OBJECT_ID", "the metadata needs it").value;
  o.center_name = r.Get("CENTER_NAME", "the metadata needs it").value;
  if (o.center_name != "EARTH") {
    r.Fail(r.Line("CENTER_NAME"), "CENTER_NAME",
           "must be EARTH, got " + o.center_name + ": tiltops flies Earth orbits only");
  }
  o.ref_frame = r.Get("REF_FRAME", "the metadata needs it").value;
  static const std::set<std::string> kFrames = {"EME2000", "GCRF", "ICRF", "ITRF", "ITRF-93",
                                                "ITRF-97", "ITRF2000", "ITRF2008", "ITRF2014", "ITRF2020"};
  if (kFrames.count(o.ref_frame) == 0) {
    r.Fail(r.Line("REF_FRAME"), "REF_FRAME",
           "must be EME2000, GCRF, ICRF or an ITRF realisation, got " + o.ref_frame);
  }
  if (r.Has("REF_FRAME_EPOCH")) {
    r.Fail(r.Line("REF_FRAME_EPOCH"), "REF_FRAME_EPOCH", "is not supported (only frames without an epoch)");
  }
  o.time_system = r.Get("TIME_SYSTEM", "the metadata needs it").value;
  if (o.time_system != "UTC") {
    r.Fail(r.Line("TIME_SYSTEM"), "TIME_SYSTEM", "must be UTC, got " + o.time_system);
  }
  o.epoch_text = r.Get("EPOCH", "the state vector needs it").value;
  o.epoch_unix_s = ParseEpoch(r, o.epoch_text, r.Line("EPOCH"));
  const char* kState[] = {"X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT"};
  double sv[6];
  for (int k = 0; k < 6; ++k) sv[k] = r.Number(kState[k], "the state vector needs it") * 1000.0;
  o.state.r_m = Eigen::Vector3d(sv[0], sv[1], sv[2]);
  o.state.v_m_s = Eigen::Vector3d(sv[3], sv[4], sv[5]);
  if (!(o.state.r_m.norm() > kEarthRadius_m)) {
    r.Fail(r.Line("X"), "X", "position |r| = " + std::to_string(o.state.r_m.norm() / 1000.0) +
                                 " km is inside the Earth");
  }

  const char* kKep[] = {"SEMI_MAJOR_AXIS", "ECCENTRICITY", "INCLINATION", "RA_OF_ASC_NODE",
                        "ARG_OF_PERICENTER"};
  bool any = r.Has("TRUE_ANOMALY") || r.Has("MEAN_ANOMALY") || r.Has("GM");
  for (const char* k : kKep) any = any || r.Has(k);
  if (any) {
    if (IsItrf(o.ref_frame)) {
      r.Fail(r.Line("SEMI_MAJOR_AXIS"), "SEMI_MAJOR_AXIS",
             "Keplerian elements in a rotating frame (" + o.ref_frame + ") are not meaningful");
    }
    const std::string why = "the Keplerian elements are given only in full";
    OrbitElements& el = o.keplerian;
    el.a_m = r.Number("SEMI_MAJOR_AXIS", why) * 1000.0;
    el.e = r.Number("ECCENTRICITY", why);
    if (!(el.e >= 0.0)) r.Fail(r.Line("ECCENTRICITY"), "ECCENTRICITY", "must be >= 0, got " + r.Get("ECCENTRICITY").value);
    if (el.e >= 1.0 || !(el.a_m > 0.0)) {
      r.Fail(r.Line("ECCENTRICITY"), "ECCENTRICITY",
             "= " + r.Get("ECCENTRICITY").value + " with SEMI_MAJOR_AXIS " + r.Get("SEMI_MAJOR_AXIS").value +
                 " km: a hyperbolic or parabolic orbit is refused (a closed Earth orbit needs 0 <= e < 1, a > 0)");
    }
    const double i = r.Number("INCLINATION", why);
    if (!(i >= 0.0 && i <= 180.0)) r.Fail(r.Line("INCLINATION"), "INCLINATION", "must be in [0, 180] deg, got " + r.Get("INCLINATION").value);
    el.i_rad = rad(i);
    el.raan_rad = rad(r.Number("RA_OF_ASC_NODE", why));
    el.argp_rad = rad(r.Number("ARG_OF_PERICENTER", why));
    if (r.Has("TRUE_ANOMALY") == r.Has("MEAN_ANOMALY")) {
      r.Fail(r.Line(r.Has("TRUE_ANOMALY") ? "MEAN_ANOMALY" : "ARG_OF_PERICENTER"), "TRUE_ANOMALY",
             "or MEAN_ANOMALY: exactly one of them must be given");
    }
    el.nu_rad = r.Has("TRUE_ANOMALY") ? rad(r.Number("TRUE_ANOMALY"))
                                      : MeanToTrueAnomaly(rad(r.Number("MEAN_ANOMALY")), el.e);
    const double gm = r.Number("GM", why) * 1e9;
    if (!(gm > 0.0)) r.Fail(r.Line("GM"), "GM", "must be > 0 km**3/s**2, got " + r.Get("GM").value);
    o.gm_m3_s2 = gm;
    o.has_keplerian = true;
    CheckKeplerianAgrees(r, o);
  }
  o.covariance_terms = r.covariance_terms();
  if (o.covariance_terms > 0 && o.covariance_terms != 21) {
    r.Fail(r.Line("COV_REF_FRAME"), "CX_X", "... covariance: " + std::to_string(o.covariance_terms) +
                                                " terms, the lower triangle of a 6x6 matrix has 21");
  }
  return o;
}

Opm LoadOpmFile(const std::string& path) {
  return ParseOpm(util::ReadInputFile(path, util::input::kOpm), path);  // issue 26
}

CartesianState OpmStateEme2000(const Opm& opm, const EarthOrientationParams& eop) {
  if (IsItrf(opm.ref_frame)) {
    const CartesianState gcrs = GcrsStateFromItrs(opm.state, opm.epoch_unix_s, eop);
    return {Eme2000FromGcrs() * gcrs.r_m, Eme2000FromGcrs() * gcrs.v_m_s};
  }
  if (opm.ref_frame == "GCRF" || opm.ref_frame == "ICRF") {
    return {Eme2000FromGcrs() * opm.state.r_m, Eme2000FromGcrs() * opm.state.v_m_s};
  }
  return opm.state;
}

OrbitElements OpmElementsFromState(const Opm& opm) {
  const CartesianState s = OpmStateEme2000(opm, {});
  CheckElliptic(opm, nullptr, &s, kMuEarth_m3_s2);
  return StateToElements(s, kMuEarth_m3_s2);
}

OrbitElements OpmElementsFromKeplerian(const Opm& opm) {
  if (!opm.has_keplerian) throw std::invalid_argument(opm.source + ": SEMI_MAJOR_AXIS missing: the message has no Keplerian elements");
  CheckElliptic(opm, &opm.keplerian, nullptr, opm.gm_m3_s2);
  // Through the state with the message's GM, back with the project's μ: the same orbit in
  // space and velocity (a differs by the μ ratio when they differ).
  return StateToElements(ElementsToState(opm.keplerian, opm.gm_m3_s2), kMuEarth_m3_s2);
}

OrbitParams OpmToOrbitParams(const Opm& opm, const EarthOrientationParams& eop) {
  OrbitParams p;
  p.epoch_unix_s = opm.epoch_unix_s;
  p.epoch_utc = FormatIsoUtc(std::floor(opm.epoch_unix_s));
  p.given_frame = InertialFrame::kEme2000;
  p.eop = eop;
  // EME2000 (every OPM frame goes through it) to the simulator's frame, the mean of the epoch.
  const CartesianState eme = OpmStateEme2000(opm, eop);
  CheckElliptic(opm, nullptr, &eme, kMuEarth_m3_s2);
  const Eigen::Matrix3d P = MeanOfDateFromEme2000(TtSecondsSinceJ2000(opm.epoch_unix_s));
  p.elements = StateToElements({P * eme.r_m, P * eme.v_m_s}, kMuEarth_m3_s2);
  // A fractional epoch second: move the elements to the whole second the epoch string names.
  const double frac = opm.epoch_unix_s - std::floor(opm.epoch_unix_s);
  if (frac != 0.0) {
    p.elements = PropagateElements(p.elements, -frac);
    p.epoch_unix_s = std::floor(opm.epoch_unix_s);
  }
  ValidateOrbit(p, opm.source);  // the checks of a scenario's orbit block, on every route
  return p;
}

}  // namespace tiltops::sim
