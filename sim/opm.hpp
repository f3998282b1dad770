// CCSDS Orbit Parameter Message (CCSDS 502.0-B-2, KVN form): the orbit as flight dynamics
// delivers it. Read: the header (CCSDS_OPM_VERS, CREATION_DATE, ORIGINATOR), the metadata
// (OBJECT_NAME, OBJECT_ID, CENTER_NAME = EARTH, REF_FRAME, TIME_SYSTEM = UTC), the state
// vector (EPOCH, X..Z_DOT in km and km/s) and the optional Keplerian elements
// (SEMI_MAJOR_AXIS, ECCENTRICITY, INCLINATION, RA_OF_ASC_NODE, ARG_OF_PERICENTER,
// TRUE_ANOMALY or MEAN_ANOMALY, GM). Spacecraft parameters, covariance (all 21 terms, each a
// number) and USER_DEFINED_* lines are recognised and not used; a maneuver (MAN_*) is refused
// by name (the orbit after the burn would be another); a Keplerian block that contradicts
// the state vector (1 km, 0.1 m/s) is refused. Units in brackets, where given, must be
// the standard's.
//
// Frames (sim/earth_orientation, IAU 2006/2000A on ERFA; docs/design.md "Frames and time"):
//   * EME2000: as given.
//   * GCRF / ICRF: to EME2000 by the frame bias B (≈ 23 mas, ≈ 4 m at GEO).
//   * ITRF (ITRF, ITRF-93, ITRF-97, ITRF2000, ITRF2008, ITRF2014, ITRF2020): to the GCRS by
//     the transpose of W R3(ERA) C (UT1 = UTC + the scenario's DUT1, its polar motion),
//     v_GCRS = Mᵀ (v_ITRF + ω⊕ × r_ITRF); then to EME2000 by B. The ITRF realisations differ
//     by centimetres: taken as one.
//   The scenario's orbit (OpmToOrbitParams) is the EME2000 state precessed to the mean
//   equator and equinox of the epoch (IAU 2006), the simulator's inertial frame.
//   Keplerian elements are accepted only in an inertial frame (they mean nothing in ITRF).
// The XML form (<opm version="2.0"><header>…<body><segment><metadata>…<data><stateVector>…)
// is read too (sim/xml_lite.hpp): each keyword is the element of its name, its unit the
// units attribute; a message starting with '<' is taken as XML.
// Refused, with the line number and keyword: anything malformed or unsupported, another
// centre than the Earth, another time system than UTC, a hyperbolic or parabolic orbit.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "sim/orbit.hpp"
#include "sim/scenario.hpp"

namespace tiltops::sim {

struct Opm {
  std::string source;  // file name, for messages
  std::string version, creation_date, originator;
  std::string object_name, object_id, center_name, ref_frame, time_system;
  std::string epoch_text;
  double epoch_unix_s = 0.0;
  CartesianState state;  // m, m/s, in ref_frame
  bool has_keplerian = false;
  OrbitElements keplerian;  // radians, m; ν (from MEAN_ANOMALY if that was given)
  double gm_m3_s2 = kMuEarth_m3_s2;  // the message's GM if given (Keplerian block)
  int covariance_terms = 0;  // 0 or 21: read as numbers, not used (the console has no use for it)
};

// Throws std::invalid_argument "SOURCE:LINE: KEYWORD ...".
Opm ParseOpm(std::string_view text, const std::string& source);
Opm LoadOpmFile(const std::string& path);

// The state vector in EME2000 (see the banner for the frame transformations).
CartesianState OpmStateEme2000(const Opm& opm, const EarthOrientationParams& eop = {});
// Elements in EME2000 (the project's μ) from the state vector, or from the Keplerian block. Both refuse a non-elliptic orbit naming the message.
OrbitElements OpmElementsFromState(const Opm& opm);
OrbitElements OpmElementsFromKeplerian(const Opm& opm);
// The scenario's orbit: epoch and elements (mean equator and equinox of the epoch) from the
// state vector (the mandatory part), with the scenario's Earth orientation parameters.
OrbitParams OpmToOrbitParams(const Opm& opm, const EarthOrientationParams& eop = {});

}  // namespace tiltops::sim
