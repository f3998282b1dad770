// Low-precision Sun and Moon (Montenbruck & Gill 2000, Sec. 3.3.2). See sim/sun_moon.hpp
// for the series.
#include "sim/sun_moon.hpp"

#include <cmath>

#include "sim/units.hpp"

namespace tiltops::sim {
namespace {

constexpr double kArcsec = kPi / (180.0 * 3600.0);
constexpr double kObliquityJ2000_rad = 23.43929111 * kDegToRad;
constexpr double kSecondsPerCentury = 36525.0 * 86400.0;

Eigen::Vector3d EclipticToEquatorial(const Eigen::Vector3d& v) {
  const double c = std::cos(kObliquityJ2000_rad), s = std::sin(kObliquityJ2000_rad);
  return {v.x(), c * v.y() - s * v.z(), s * v.y() + c * v.z()};
}

double Frac(double x) { return x - std::floor(x); }

}  // namespace

Eigen::Vector3d SunPositionEme2000(double t_tt_s) {
  const double T = t_tt_s / kSecondsPerCentury;
  const double M = 2.0 * kPi * Frac(0.9931267 + 99.9973583 * T);  // 357.5256° + 35999.049° T
  // M&G's ϖ = 282.9400° is the perihelion longitude of 2000; it advances by 0.3236°/century
  // in the J2000 frame (mean longitude rate 35999.3726°/century, Meeus Eq. 25.2 minus
  // precession), which this adds: 0.085° of longitude by 2026.
  const double L = 2.0 * kPi * Frac(0.7859444 + 0.3236 / 360.0 * T + M / (2.0 * kPi) +
                                    (6892.0 * std::sin(M) + 72.0 * std::sin(2.0 * M)) / 1296.0e3);
  const double r = 149.619e9 - 2.499e9 * std::cos(M) - 0.021e9 * std::cos(2.0 * M);
  return EclipticToEquatorial(Eigen::Vector3d(r * std::cos(L), r * std::sin(L), 0.0));
}

Eigen::Vector3d MoonPositionEme2000(double t_tt_s) {
  const double T = t_tt_s / kSecondsPerCentury;
  const double two_pi = 2.0 * kPi;
  // Mean arguments (revolutions): mean longitude (J2000 equinox), Moon's and Sun's mean
  // anomalies, argument of latitude, elongation.
  const double L0 = Frac(0.606433 + 1336.851344 * T);
  const double l = two_pi * Frac(0.374897 + 1325.552410 * T);
  const double lp = two_pi * Frac(0.993133 + 99.997361 * T);
  const double F = two_pi * Frac(0.259086 + 1342.227825 * T);
  const double D = two_pi * Frac(0.827361 + 1236.853086 * T);
  const double dL = 22640.0 * std::sin(l) - 4586.0 * std::sin(l - 2.0 * D) +
                    2370.0 * std::sin(2.0 * D) + 769.0 * std::sin(2.0 * l) - 668.0 * std::sin(lp) -
                    412.0 * std::sin(2.0 * F) - 212.0 * std::sin(2.0 * l - 2.0 * D) -
                    206.0 * std::sin(l + lp - 2.0 * D) + 192.0 * std::sin(l + 2.0 * D) -
                    165.0 * std::sin(lp - 2.0 * D) - 125.0 * std::sin(D) -
                    110.0 * std::sin(l + lp) + 148.0 * std::sin(l - lp) -
                    55.0 * std::sin(2.0 * F - 2.0 * D);
  const double lon = two_pi * Frac(L0 + dL / 1296.0e3);
  const double S = F + (dL + 412.0 * std::sin(2.0 * F) + 541.0 * std::sin(lp)) * kArcsec;
  const double h = F - 2.0 * D;
  const double N = -526.0 * std::sin(h) + 44.0 * std::sin(l + h) - 31.0 * std::sin(-l + h) -
                   23.0 * std::sin(lp + h) + 11.0 * std::sin(-lp + h) -
                   25.0 * std::sin(-2.0 * l + F) + 21.0 * std::sin(-l + F);
  const double lat = (18520.0 * std::sin(S) + N) * kArcsec;
  const double r = 385000e3 - 20905e3 * std::cos(l) - 3699e3 * std::cos(2.0 * D - l) -
                   2956e3 * std::cos(2.0 * D) - 570e3 * std::cos(2.0 * l) +
                   246e3 * std::cos(2.0 * l - 2.0 * D) - 205e3 * std::cos(lp - 2.0 * D) -
                   171e3 * std::cos(l + 2.0 * D) - 152e3 * std::cos(l + lp - 2.0 * D);
  const Eigen::Vector3d ecl(r * std::cos(lon) * std::cos(lat), r * std::sin(lon) * std::cos(lat),
                            r * std::sin(lat));
  return EclipticToEquatorial(ecl);
}

}  // namespace tiltops::sim
