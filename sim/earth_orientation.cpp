// Time scales and Earth orientation on ERFA (see sim/earth_orientation.hpp).
//   TT = UTC + ΔAT + 32.184 s (eraDat);  UT1 = UTC + DUT1
//   GCRS → ITRS = W(xp, yp, s′) R3(ERA) C(X, Y, s)   (eraXys06a, eraC2ixys, eraEra00, eraSp00, eraPom00, eraC2tcio)
//   EME2000 = B · GCRS,  mean of date = P(t) · EME2000   (eraBp06)
#include "sim/earth_orientation.hpp"

#include <erfa.h>

#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <unordered_map>

#include <fmt/format.h>

#include "util/time_grammar.hpp"

namespace tiltops::sim {
namespace {

constexpr double kDay_s = 86400.0;
constexpr double kJ2000Jd = 2451545.0;

Eigen::Matrix3d FromErfa(const double m[3][3]) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out(i, j) = m[i][j];
  }
  return out;
}

void ToErfa(const Eigen::Matrix3d& m, double out[3][3]) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[i][j] = m(i, j);
  }
}

// ΔAT on a UTC calendar date (fd: fraction of the day, used by eraDat before 1972 only).
// Before 1960 (no UTC) ERFA has no value: 0 (nothing here is dated before 1960 to ms).
double DeltaAt(long long y, long long m, long long d, double fd) {
  double dat = 0.0;
  const int j = eraDat(static_cast<int>(y), static_cast<int>(m), static_cast<int>(d), fd, &dat);
  return j < 0 ? 0.0 : dat;
}

struct Tt2 {
  double jd1, jd2;
};
double TtSeconds(double jd1, double jd2) { return ((jd1 - kJ2000Jd) + jd2) * kDay_s; }

Eigen::Matrix3d R3(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  return m;
}

Eigen::Matrix3d Cip(double tt_s) {
  double x = 0.0, y = 0.0, s = 0.0, rc2i[3][3];
  eraXys06a(kJ2000Jd, tt_s / kDay_s, &x, &y, &s);
  eraC2ixys(x, y, s, rc2i);
  return FromErfa(rc2i);
}

Eigen::Matrix3d PolarMotion(const EarthOrientationParams& eop, double tt_s) {
  double rpom[3][3];
  eraPom00(eop.xp_rad, eop.yp_rad, eraSp00(kJ2000Jd, tt_s / kDay_s), rpom);
  return FromErfa(rpom);
}

// Parses "YYYY-MM-DDTHH:MM:SS[.fff]Z" into its fields (the form util/time_grammar accepts).
bool IsoFields(std::string_view iso, int& y, int& mo, int& d, int& h, int& mi, double& sec) {
  const std::string s(iso);
  char z = '\0';
  int n = 0;
  if (std::sscanf(s.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%c%n", &y, &mo, &d, &h, &mi, &sec, &z, &n) != 7) return false;
  return z == 'Z' && static_cast<std::size_t>(n) == s.size();
}

}  // namespace

std::optional<InertialFrame> ParseInertialFrame(std::string_view name) {
  if (name == "mean_of_date") return InertialFrame::kMeanOfDate;
  if (name == "EME2000") return InertialFrame::kEme2000;
  if (name == "GCRF") return InertialFrame::kGcrf;
  return std::nullopt;
}

const char* InertialFrameName(InertialFrame frame) {
  switch (frame) {
    case InertialFrame::kMeanOfDate: return "mean_of_date";
    case InertialFrame::kEme2000: return "EME2000";
    case InertialFrame::kGcrf: return "GCRF";
  }
  return "?";
}

double TaiMinusUtc_s(double unix_utc_s) {
  const double days = std::floor(unix_utc_s / kDay_s);
  // A time that is no day of any calendar (NaN, ±inf, past ±10^12 days): NaN, for the caller
  // to refuse, never a day number cast from it (undefined behaviour; clang's UBSan caught it).
  if (!(std::abs(days) < 1e12)) return std::nan("");
  const util::CivilDate c = util::CivilFromDays(static_cast<long long>(days));
  return DeltaAt(c.year, c.month, c.day, unix_utc_s / kDay_s - days);
}

double TtSecondsSinceJ2000(double unix_utc_s) {
  return (unix_utc_s - kJ2000Unix_s) + TaiMinusUtc_s(unix_utc_s) + kTtMinusTai_s;
}

double UnixUtcFromTt(double tt_s) {
  const double tai = tt_s - kTtMinusTai_s + kJ2000Unix_s;  // TAI on the Unix numbering
  double u = tai - TaiMinusUtc_s(tai - 37.0);
  for (int it = 0; it < 3; ++it) {
    const double next = tai - TaiMinusUtc_s(u);
    if (next == u) return u;
    u = next;
  }
  // No consistent ΔAT: the instant is inside a leap second; POSIX reads it as the next day's start.
  return std::max(u, tai - TaiMinusUtc_s(u));
}

bool EndsWithLeapSecond(int year, int month, int day) {
  const long long days = util::DaysFromCivil(year, month, day);
  const util::CivilDate next = util::CivilFromDays(days + 1);
  return DeltaAt(next.year, next.month, next.day, 0.0) - DeltaAt(year, month, day, 0.0) == 1.0;
}

double TtSecondsSinceJ2000(int year, int month, int day, int hour, int minute, double sec) {
  if (sec >= 60.0 && !(hour == 23 && minute == 59 && sec < 61.0 && EndsWithLeapSecond(year, month, day))) {
    throw std::invalid_argument(fmt::format(
        "UTC {:04}-{:02}-{:02}T{:02}:{:02}:{:06.3f}: second 60 exists only at 23:59 of a day that ends in a leap "
        "second (IERS Bulletin C; e.g. 2016-12-31T23:59:60Z)", year, month, day, hour, minute, sec));
  }
  double u1 = 0.0, u2 = 0.0, a1 = 0.0, a2 = 0.0, t1 = 0.0, t2 = 0.0;
  const int j = eraDtf2d("UTC", year, month, day, hour, minute, sec, &u1, &u2);
  if (j < 0) {
    throw std::invalid_argument(fmt::format("UTC {:04}-{:02}-{:02}T{:02}:{:02}:{}: not a calendar time (ERFA eraDtf2d {})",
                                            year, month, day, hour, minute, sec, j));
  }
  eraUtctai(u1, u2, &a1, &a2);
  eraTaitt(a1, a2, &t1, &t2);
  return TtSeconds(t1, t2);
}

double TtSecondsSinceJ2000(std::string_view iso_utc) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double sec = 0.0;
  if (!IsoFields(iso_utc, y, mo, d, h, mi, sec)) {
    throw std::invalid_argument("UTC time " + util::QuoteForMessage(iso_utc) + ": not of the form YYYY-MM-DDTHH:MM:SSZ");
  }
  return TtSecondsSinceJ2000(y, mo, d, h, mi, sec);
}

Eigen::Matrix3d ItrsFromGcrs(double tt_s, double ut1_s, const EarthOrientationParams& eop) {
  double rc2i[3][3], rpom[3][3], rc2t[3][3];
  ToErfa(Cip(tt_s), rc2i);
  ToErfa(PolarMotion(eop, tt_s), rpom);
  eraC2tcio(rc2i, eraEra00(kJ2000Jd, ut1_s / kDay_s), rpom, rc2t);
  return FromErfa(rc2t);
}

Eigen::Matrix3d ItrsFromGcrsAtUtc(double unix_utc_s, const EarthOrientationParams& eop) {
  return ItrsFromGcrs(TtSecondsSinceJ2000(unix_utc_s), unix_utc_s - kJ2000Unix_s + eop.dut1_s, eop);
}

const Eigen::Matrix3d& Eme2000FromGcrs() {
  static const Eigen::Matrix3d b = [] {
    double rb[3][3], rp[3][3], rbp[3][3];
    eraBp06(kJ2000Jd, 0.0, rb, rp, rbp);
    return FromErfa(rb);
  }();
  return b;
}

Eigen::Matrix3d MeanOfDateFromEme2000(double tt_s) {
  double rb[3][3], rp[3][3], rbp[3][3];
  eraBp06(kJ2000Jd, tt_s / kDay_s, rb, rp, rbp);
  return FromErfa(rp);
}

Eigen::Matrix3d FrameFromGcrs(InertialFrame frame, double tt_s) {
  switch (frame) {
    case InertialFrame::kGcrf: return Eigen::Matrix3d::Identity();
    case InertialFrame::kEme2000: return Eme2000FromGcrs();
    case InertialFrame::kMeanOfDate: return MeanOfDateFromEme2000(tt_s) * Eme2000FromGcrs();
  }
  return Eigen::Matrix3d::Identity();
}

CartesianState ItrsStateFromGcrs(const CartesianState& gcrs, double unix_utc_s, const EarthOrientationParams& eop) {
  const Eigen::Matrix3d m = ItrsFromGcrsAtUtc(unix_utc_s, eop);
  const Eigen::Vector3d omega(0.0, 0.0, kEraRate_rad_s);
  CartesianState out;
  out.r_m = m * gcrs.r_m;
  out.v_m_s = m * gcrs.v_m_s - omega.cross(out.r_m);
  return out;
}

CartesianState GcrsStateFromItrs(const CartesianState& itrs, double unix_utc_s, const EarthOrientationParams& eop) {
  const Eigen::Matrix3d mt = ItrsFromGcrsAtUtc(unix_utc_s, eop).transpose();
  const Eigen::Vector3d omega(0.0, 0.0, kEraRate_rad_s);
  CartesianState out;
  out.r_m = mt * itrs.r_m;
  out.v_m_s = mt * (itrs.v_m_s + omega.cross(itrs.r_m));
  return out;
}

CartesianState ConvertInertialState(const CartesianState& s, InertialFrame from, InertialFrame to, double tt_s) {
  if (from == to) return s;
  const Eigen::Matrix3d r = FrameFromGcrs(to, tt_s) * FrameFromGcrs(from, tt_s).transpose();
  return {r * s.r_m, r * s.v_m_s};
}

// --- EarthOrientation -------------------------------------------------------------------------

struct EarthOrientation::Cache {
  std::mutex mutex;
  std::unordered_map<long, Eigen::Matrix3d> nodes;
};

EarthOrientation::EarthOrientation(const std::string& epoch_utc, double epoch_unix_s, const EarthOrientationParams& eop)
    : eop_(eop), cache_(std::make_shared<Cache>()) {
  tt0_ = TtSecondsSinceJ2000(epoch_unix_s);
  double ut1 = epoch_unix_s - kJ2000Unix_s + eop.dut1_s;
  // The ISO text decides only inside a leap second (23:59:60 has no Unix number of its own).
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double sec = 0.0;
  if (!epoch_utc.empty() && IsoFields(epoch_utc, y, mo, d, h, mi, sec) && sec >= 60.0) {
    const double posix = static_cast<double>(util::DaysFromCivil(y, mo, d) + 1) * kDay_s + (sec - 60.0);
    if (std::abs(posix - epoch_unix_s) < 1e-6) {
      tt0_ = TtSecondsSinceJ2000(y, mo, d, h, mi, sec);
      double u1 = 0.0, u2 = 0.0, b1 = 0.0, b2 = 0.0;
      eraDtf2d("UTC", y, mo, d, h, mi, sec, &u1, &u2);
      eraUtcut1(u1, u2, eop.dut1_s, &b1, &b2);
      ut1 = TtSeconds(b1, b2);
    }
  }
  tt_minus_ut1_ = tt0_ - ut1;
  double rb[3][3], rp[3][3], rbp[3][3];
  eraBp06(kJ2000Jd, tt0_ / kDay_s, rb, rp, rbp);
  inertial_from_eme2000_ = FromErfa(rp);
  inertial_from_gcrs_ = FromErfa(rbp);
  polar_motion_ = PolarMotion(eop, tt0_);  // s′ moves 47 µas a century: held
}

Eigen::Matrix3d EarthOrientation::CipNode(long k) const {
  return Cip(tt0_ + static_cast<double>(k) * kCipNodeStep_s) * inertial_from_gcrs_.transpose();
}

Eigen::Matrix3d EarthOrientation::ItrsFromInertial(double t_s) const {
  const double x = t_s / kCipNodeStep_s;
  const double kf = std::floor(x);
  if (!std::isfinite(kf) || std::abs(kf) > 1e8) {
    throw std::invalid_argument(fmt::format("Earth orientation: time {} s after the epoch is out of range", t_s));
  }
  const long k = static_cast<long>(kf);
  const double s = x - kf;
  Eigen::Matrix3d q;
  {
    std::lock_guard<std::mutex> lock(cache_->mutex);
    auto& nodes = cache_->nodes;
    auto a = nodes.find(k);
    if (a == nodes.end()) a = nodes.emplace(k, CipNode(k)).first;
    if (s == 0.0) {
      q = a->second;
    } else {
      auto b = nodes.find(k + 1);
      if (b == nodes.end()) b = nodes.emplace(k + 1, CipNode(k + 1)).first;
      q = (1.0 - s) * a->second + s * b->second;
    }
  }
  return polar_motion_ * R3(eraEra00(kJ2000Jd, ut1_s(t_s) / kDay_s)) * q;
}

Eigen::Matrix3d EarthOrientation::ItrsFromInertialExact(double t_s) const {
  return PolarMotion(eop_, tt_s(t_s)) * R3(eraEra00(kJ2000Jd, ut1_s(t_s) / kDay_s)) * Cip(tt_s(t_s)) *
         inertial_from_gcrs_.transpose();
}

}  // namespace tiltops::sim
