// Time scales and Earth orientation: the ONE place that turns a UTC time into TT and UT1 and
// an inertial vector into the Earth-fixed frame (ITRS). Built on ERFA (the IAU SOFA routines
// in C, Debian liberfa-dev), not hand-written. docs/design.md "Frames and time" says which frame and
// time scale every input and output is in.
//
// Time scales (ERFA eraDat's table of leap seconds):
//   TAI = UTC + ΔAT (ΔAT = 37 s since 2017-01-01);  TT = TAI + 32.184 s;
//   UT1 = UTC + DUT1 (a scenario field, |DUT1| < 0.9 s).
//   A "Unix time" is POSIX: 86,400 numbers a UTC day, a leap second 23:59:60 not
//   representable (it reads as the next day's 00:00:00). ΔAT is taken on the UTC date of the
//   time, so TT of a Unix time is right on both sides of a leap second. Within a run, time is
//   SI seconds t after the epoch: TT = TT(epoch) + t exactly, UTC from TT through the table
//   (a run across a leap second labels it right), UT1 = TT − (TT − UT1 at the epoch): the
//   Earth turns continuously through a leap second.
//
// Rotations (IAU 2006/2000A, CIO based, IERS Conventions 2010 Ch. 5):
//   r_ITRS = W(xp, yp, s′) · R3(ERA(UT1)) · C(X, Y, s)(TT) · r_GCRS           (= eraC2t06a)
//   r_EME2000 = B · r_GCRS            (B: the frame bias, eraBp06's rb, ≈ 23 mas)
//   r_MOD(t) = P(t) · r_EME2000       (P: IAU 2006 precession from J2000, eraBp06's rp)
//   The simulator's inertial frame is the mean equator and equinox of the orbit's epoch t0
//   (InertialFrame::kMeanOfDate): r_ITRS = W R3(ERA) C · (P(t0) B)ᵀ · r.
// Cost: C(X, Y, s) (1,300 luni-solar and planetary nutation terms) changes slowly: an
// EarthOrientation evaluates it at nodes every kCipNodeStep_s of TT, on demand, and
// interpolates linearly between them (error < 0.01 mas, tests/sim/earth_orientation_test.cpp
// measures it); ERA and the polar motion are evaluated every call.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Dense>

#include "sim/earth_orientation_params.hpp"
#include "sim/orbit.hpp"

namespace tiltops::sim {

inline constexpr double kJ2000Unix_s = 946728000.0;  // 2000-01-01T12:00:00 UTC as a Unix time
inline constexpr double kTtMinusTai_s = 32.184;
inline constexpr double kCipNodeStep_s = 3600.0;
// dERA/dt: 2π · 1.00273781191135448 per UT1 day (the Earth's rotation rate, rad/s).
inline constexpr double kEraRate_rad_s = 7.292115146706979e-5;

// "mean_of_date" | "EME2000" | "GCRF" (as a scenario writes them); nullopt otherwise.
std::optional<InertialFrame> ParseInertialFrame(std::string_view name);
const char* InertialFrameName(InertialFrame frame);

// --- time scales --------------------------------------------------------------------------
// TAI − UTC (ΔAT, s) on the UTC date of a Unix time (eraDat; 1960 onwards); NaN for a time
// that is no date (NaN, infinite, beyond 10^12 days).
double TaiMinusUtc_s(double unix_utc_s);
// TT seconds since J2000.0 (2000-01-01T12:00:00 TT) of a Unix UTC time.
double TtSecondsSinceJ2000(double unix_utc_s);
// The Unix UTC time of a TT (seconds since J2000); inside a leap second, the next day's 00:00:00.
double UnixUtcFromTt(double tt_s);
// Whether the UTC day ends in a leap second (23:59:60 exists).
bool EndsWithLeapSecond(int year, int month, int day);
// TT seconds since J2000 of a UTC calendar instant; sec may be in [60, 61) at 23:59 of a day
// that ends in a leap second. Throws std::invalid_argument otherwise.
double TtSecondsSinceJ2000(int year, int month, int day, int hour, int minute, double sec);
// The same for an ISO 8601 "YYYY-MM-DDTHH:MM:SS[.fff]Z" (23:59:60 allowed on a leap-second day).
double TtSecondsSinceJ2000(std::string_view iso_utc);

// --- rotations ----------------------------------------------------------------------------
// GCRS → ITRS, IAU 2006/2000A, full evaluation (eraXys06a + eraC2ixys + eraEra00 + eraPom00).
// tt_s: TT since J2000; ut1_s: UT1 seconds since 2000-01-01T12:00:00 UT1.
Eigen::Matrix3d ItrsFromGcrs(double tt_s, double ut1_s, const EarthOrientationParams& eop);
// The same at a Unix UTC time (UT1 = UTC + eop.dut1_s).
Eigen::Matrix3d ItrsFromGcrsAtUtc(double unix_utc_s, const EarthOrientationParams& eop);
// The frame bias: r_EME2000 = B r_GCRS (constant).
const Eigen::Matrix3d& Eme2000FromGcrs();
// IAU 2006 precession: r_mean_of_date = P(t) r_EME2000 (tt_s: TT since J2000).
Eigen::Matrix3d MeanOfDateFromEme2000(double tt_s);
// r_frame = R r_GCRS for a frame (kMeanOfDate: of the date tt_s).
Eigen::Matrix3d FrameFromGcrs(InertialFrame frame, double tt_s);

// A state between the GCRS and the ITRS (v_ITRS = M v − ω⊕ × r_ITRS, ω⊕ = kEraRate_rad_s about the CIP).
CartesianState ItrsStateFromGcrs(const CartesianState& gcrs, double unix_utc_s, const EarthOrientationParams& eop);
CartesianState GcrsStateFromItrs(const CartesianState& itrs, double unix_utc_s, const EarthOrientationParams& eop);
// A state from one inertial frame to another (kMeanOfDate: of the date tt_s).
CartesianState ConvertInertialState(const CartesianState& s, InertialFrame from, InertialFrame to, double tt_s);

// --- one orbit's Earth ----------------------------------------------------------------------
// The Earth as a run sees it: epoch, EOPs and the simulator's inertial frame (the mean of the
// epoch). Cheap to construct; the CIP nodes are computed on demand and shared between copies
// (thread-safe).
class EarthOrientation {
 public:
  // epoch_utc: the epoch's ISO text (may be a leap second 23:59:60); empty: epoch_unix_s.
  EarthOrientation(const std::string& epoch_utc, double epoch_unix_s, const EarthOrientationParams& eop = {});

  // t_s: SI seconds after the epoch.
  double tt_s(double t_s) const { return tt0_ + t_s; }
  double ut1_s(double t_s) const { return tt0_ - tt_minus_ut1_ + t_s; }
  double unix_utc_at(double t_s) const { return UnixUtcFromTt(tt_s(t_s)); }
  // r_ITRS = ItrsFromInertial(t) · r (r in the mean equator and equinox of the epoch).
  Eigen::Matrix3d ItrsFromInertial(double t_s) const;
  // The same without the CIP interpolation (for the tests).
  Eigen::Matrix3d ItrsFromInertialExact(double t_s) const;
  // r_inertial = InertialFromEme2000() · r_EME2000, and from the GCRS.
  const Eigen::Matrix3d& InertialFromEme2000() const { return inertial_from_eme2000_; }
  const Eigen::Matrix3d& InertialFromGcrs() const { return inertial_from_gcrs_; }
  const EarthOrientationParams& eop() const { return eop_; }

 private:
  struct Cache;
  Eigen::Matrix3d CipNode(long k) const;  // C(X, Y, s) · (P(t0) B)ᵀ at tt0 + k·step

  double tt0_ = 0.0, tt_minus_ut1_ = 0.0;
  EarthOrientationParams eop_;
  Eigen::Matrix3d inertial_from_eme2000_, inertial_from_gcrs_, polar_motion_;
  std::shared_ptr<Cache> cache_;
};

}  // namespace tiltops::sim
