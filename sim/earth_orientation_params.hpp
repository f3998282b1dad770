// What a scenario says about the Earth's orientation and the frame of its orbit elements
// (sim/earth_orientation.hpp does the rotations). Kept apart so sim/scenario.hpp can hold it.
#pragma once

namespace tiltops::sim {

// The inertial frame orbit elements or a state are given in.
//   kMeanOfDate: the mean equator and equinox of the orbit's epoch (IAU 2006 precession of
//     EME2000 to the epoch): the frame the simulator propagates in, the paper's "equator".
//   kEme2000:    the mean equator and equinox of J2000.0 (the dynamical J2000 frame).
//   kGcrf:       the Geocentric Celestial Reference Frame (ICRS axes); EME2000 differs from
//                it by the frame bias, a fixed rotation of ≈ 23 mas (IAU 2006: 17.3 mas in
//                ξ0, 6.8 mas in η0, 14.6 mas in the equinox: ≈ 4 m at GEO).
enum class InertialFrame { kMeanOfDate, kEme2000, kGcrf };

// Earth orientation parameters of a run (IERS Bulletin A gives them): UT1 − UTC and the
// polar motion of the CIP in the ITRS. Held constant over a run.
struct EarthOrientationParams {
  double dut1_s = 0.0;  // UT1 − UTC, |DUT1| < 0.9 s (kept so by the leap seconds)
  double xp_rad = 0.0;  // polar motion, radians (Bulletin A gives arcseconds, ≤ 0.5″)
  double yp_rad = 0.0;
};

inline constexpr double kMaxAbsDut1_s = 0.9;

}  // namespace tiltops::sim
