// The rotating Earth (see sim/earth.hpp for the model and what it neglects).
//   GMST IAU 1982:  θ = 67310.54841 s + (876600 h + 8640184.812866 s) T + 0.093104 s T² − 6.2e-6 s T³
//   ERA IAU 2000:   θ = 2π (0.7790572732640 + 1.00273781191135448 Du)
//   WGS-84:         N = a/√(1 − e² sin² φ),  r = ((N + h) cos φ cos λ, (N + h) cos φ sin λ, (N(1 − e²) + h) sin φ)
//   Look angles:    ENU of (r_sat − r_stn) at the station; az = atan2(E, N), el = asin(U/ρ).
#include "sim/earth.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "sim/units.hpp"

namespace tiltops::sim {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kUnixJd0 = 2440587.5;      // JD of 1970-01-01T00:00:00Z
constexpr double kJ2000Unix_s = 946728000;  // 2000-01-01T12:00:00Z = JD 2451545.0
constexpr double kDay_s = 86400.0;
constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);

double WrapTwoPi(double x) {
  double y = std::fmod(x, kTwoPi);
  if (y < 0.0) y += kTwoPi;
  if (y >= kTwoPi) y = 0.0;
  return y;
}

// Days since 1970-01-01 of a proleptic Gregorian date and back (H. Hinnant's algorithms).
long long DaysFromCivil(long long y, long long m, long long d) {
  y -= m <= 2 ? 1 : 0;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const long long yoe = y - era * 400;
  const long long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}
void CivilFromDays(long long z, long long& y, long long& m, long long& d) {
  z += 719468;
  const long long era = (z >= 0 ? z : z - 146096) / 146097;
  const long long doe = z - era * 146097;
  const long long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long long mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y = yoe + era * 400 + (m <= 2 ? 1 : 0);
}

}  // namespace

double JulianDateFromUnix(double unix_s) { return kUnixJd0 + unix_s / kDay_s; }

double GmstIau82Rad(double unix_s) {
  // Days from J2000 computed from the Unix time directly (not from a JD near 2.46e6) keeps
  // ~1e-10 day of resolution. 876600 h · T = 86400 s · Du: whole turns drop out of the fmod.
  const double du = (unix_s - kJ2000Unix_s) / kDay_s;
  const double T = du / 36525.0;
  const double frac_day = du - std::floor(du);
  const double theta_s = 67310.54841 + kDay_s * frac_day + 8640184.812866 * T + 0.093104 * T * T -
                         6.2e-6 * T * T * T;
  return WrapTwoPi(theta_s * (kTwoPi / kDay_s));
}

double EarthRotationAngleRad(double unix_s) {
  const double du = (unix_s - kJ2000Unix_s) / kDay_s;
  // 1.00273781191135448 Du = Du + 0.00273781191135448 Du; the whole days are whole turns.
  const double frac = (du - std::floor(du)) + 0.7790572732640 + 0.00273781191135448 * du;
  return WrapTwoPi(kTwoPi * frac);
}

Eigen::Matrix3d EciToEcef(double unix_s) {
  const double g = GmstIau82Rad(unix_s);
  const double c = std::cos(g), s = std::sin(g);
  Eigen::Matrix3d m;
  m << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  return m;
}

Eigen::Vector3d GeodeticToEcef(double lat_rad, double lon_rad, double alt_m) {
  const double sl = std::sin(lat_rad), cl = std::cos(lat_rad);
  const double N = kWgs84A_m / std::sqrt(1.0 - kWgs84E2 * sl * sl);
  return {(N + alt_m) * cl * std::cos(lon_rad), (N + alt_m) * cl * std::sin(lon_rad),
          (N * (1.0 - kWgs84E2) + alt_m) * sl};
}

void EcefToGeodetic(const Eigen::Vector3d& r, double& lat_rad, double& lon_rad, double& alt_m) {
  const double p = std::hypot(r.x(), r.y());
  lon_rad = std::atan2(r.y(), r.x());
  double lat = std::atan2(r.z(), p * (1.0 - kWgs84E2));
  for (int it = 0; it < 20; ++it) {
    const double sl = std::sin(lat), cl = std::cos(lat);
    const double N = kWgs84A_m / std::sqrt(1.0 - kWgs84E2 * sl * sl);
    const double h = p * cl + r.z() * sl - kWgs84A_m * std::sqrt(1.0 - kWgs84E2 * sl * sl);
    const double next = std::atan2(r.z(), p * (1.0 - kWgs84E2 * N / (N + h)));
    const bool done = std::abs(next - lat) < 1e-14;
    lat = next;
    if (done) break;
  }
  const double sl = std::sin(lat);
  lat_rad = lat;
  alt_m = p * std::cos(lat) + r.z() * sl - kWgs84A_m * std::sqrt(1.0 - kWgs84E2 * sl * sl);
}

TopocentricFrame MakeTopocentricFrame(double lat_rad, double lon_rad, double alt_m) {
  const double sl = std::sin(lat_rad), cl = std::cos(lat_rad);
  const double so = std::sin(lon_rad), co = std::cos(lon_rad);
  TopocentricFrame f;
  f.origin_ecef = GeodeticToEcef(lat_rad, lon_rad, alt_m);
  f.east = Eigen::Vector3d(-so, co, 0.0);
  f.north = Eigen::Vector3d(-sl * co, -sl * so, cl);
  f.up = Eigen::Vector3d(cl * co, cl * so, sl);
  return f;
}

AzElRange LookAngles(const TopocentricFrame& station, const Eigen::Vector3d& sat_ecef) {
  const Eigen::Vector3d rho = sat_ecef - station.origin_ecef;
  const double e = rho.dot(station.east), n = rho.dot(station.north), u = rho.dot(station.up);
  AzElRange out;
  out.range_m = rho.norm();
  out.az_rad = WrapTwoPi(std::atan2(e, n));
  out.el_rad = std::atan2(u, std::hypot(e, n));
  return out;
}

AzElRange LookAngles(double lat_rad, double lon_rad, double alt_m, const Eigen::Vector3d& sat_ecef) {
  return LookAngles(MakeTopocentricFrame(lat_rad, lon_rad, alt_m), sat_ecef);
}

double ParseIsoUtc(const std::string& s) {
  constexpr std::string_view kPattern = "dddd-dd-ddTdd:dd:ddZ";
  bool shape = s.size() == kPattern.size();
  for (std::size_t i = 0; shape && i < s.size(); ++i) {
    const char c = s[i];
    shape = kPattern[i] == 'd' ? (c >= '0' && c <= '9') : c == kPattern[i];
  }
  if (!shape) {
    throw std::invalid_argument("UTC time \"" + s + "\" is not of the form YYYY-MM-DDTHH:MM:SSZ");
  }
  const auto field = [&s](std::size_t pos, std::size_t len) {
    long long v = 0;
    for (std::size_t i = pos; i < pos + len; ++i) v = v * 10 + (s[i] - '0');
    return v;
  };
  const long long year = field(0, 4), month = field(5, 2), day = field(8, 2);
  const long long hour = field(11, 2), minute = field(14, 2), second = field(17, 2);
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  constexpr std::array<long long, 12> kDays{31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month < 1 || month > 12) {
    throw std::invalid_argument("UTC time \"" + s + "\": month " + std::to_string(month) +
                                " does not exist");
  }
  if (day < 1 || day > kDays[static_cast<std::size_t>(month - 1)] + (month == 2 && leap ? 1 : 0)) {
    throw std::invalid_argument("UTC time \"" + s + "\": day " + std::to_string(day) +
                                " does not exist in month " + std::to_string(month));
  }
  if (hour > 23 || minute > 59 || second > 59) {
    throw std::invalid_argument("UTC time \"" + s +
                                "\": the time of day is out of range (00:00:00 to 23:59:59)");
  }
  return static_cast<double>(DaysFromCivil(year, month, day) * 86400 + hour * 3600 + minute * 60 +
                             second);
}

std::string FormatIsoUtc(double unix_s) {
  const long long total = std::llround(unix_s);
  long long days = total / 86400, sod = total % 86400;
  if (sod < 0) {
    sod += 86400;
    days -= 1;
  }
  long long y = 0, m = 0, d = 0;
  CivilFromDays(days, y, m, d);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04lld-%02lld-%02lldT%02lld:%02lld:%02lldZ", y, m, d, sod / 3600,
                (sod % 3600) / 60, sod % 60);
  return buf;
}

}  // namespace tiltops::sim
