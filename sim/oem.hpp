// CCSDS Orbit Ephemeris Message (CCSDS 502.0-B-2, KVN form): writer and reader for one
// segment of EME2000 states (km, km/s) about the Earth in UTC. The writer's output reads
// back through ParseOem to the same states (17 significant digits). The reader accepts what
// the writer writes plus COMMENT lines, and refuses anything else with line and keyword.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sim/orbit.hpp"

namespace tiltops::sim {

struct OemState {
  double t_unix_s = 0.0;
  CartesianState state;  // m, m/s, EME2000
};

struct OemMetadata {
  std::string object_name = "SATELLITE";
  std::string object_id = "UNKNOWN";
  std::string originator = "TILTOPS";
  std::string creation_date;  // "YYYY-MM-DDThh:mm:ss"; empty: the first state's time
};

// Throws std::invalid_argument when states is empty or not increasing in time.
std::string WriteOem(const OemMetadata& meta, const std::vector<OemState>& states);

struct Oem {
  OemMetadata meta;
  std::vector<OemState> states;
};
Oem ParseOem(std::string_view text, const std::string& source);
// Reads and parses a file (refused: unreadable, larger than 16 MiB, or what ParseOem refuses).
Oem LoadOemFile(const std::string& path);

// The orbit an OEM holds, as the truth of another run: epoch and elements from its FIRST
// state vector, through the same conversion as an OPM's state vector (OpmToOrbitParams:
// EME2000 to the mean of the epoch, the project's μ, a fractional epoch second
// moved to the whole second). Refuses a non-elliptic first state naming the source.
OrbitParams OemToOrbitParams(const Oem& oem, const std::string& source);

// Two-body ephemeris of the orbit params every step_s over [start_s, start_s + duration_s]
// (seconds after the orbit's epoch), in EME2000
// (the orbit's mean-of-epoch elements rotated back by the IAU 2006 precession).
std::vector<OemState> TwoBodyEphemeris(const OrbitParams& orbit, double duration_s, double step_s, double start_s = 0.0);

}  // namespace tiltops::sim
