// Issue 27's done-when check: `tiltops ephemeris --scenario koreasat_opm --station seoul_1m2
// --days 1 --step 10m` against an independent IAU 2006/2000A computation of the same EME2000
// orbit, row by row: ERFA's one-call eraC2t06a (GCRS → ITRS), the IAU 2000 frame bias
// eraBp00 (EME2000 → GCRS), UTC → TT by eraUtctai/eraTaitt, and the station's WGS-84 vector
// and topocentric axes written out here. The only project code on this side is the OPM's
// parser and the two-body propagation in EME2000 (the frames are what is checked).
#include <erfa.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scratch_dir.hpp"
#include "sim/opm.hpp"
#include "sim/orbit.hpp"

namespace {

namespace fs = std::filesystem;
constexpr double kPiHere = 3.14159265358979323846;
constexpr double kDegHere = 180.0 / kPiHere;

struct Row {
  double t_s, lat, lon, az, el, range_km;
};

std::vector<Row> ReadRows(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,utc,sat_lat_deg,sat_lon_deg,sat_radius_km,az_deg,el_deg,range_km");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[8];
    for (std::string& x : f) std::getline(ss, x, ',');
    rows.push_back({std::stod(f[0]), std::stod(f[2]), std::stod(f[3]), std::stod(f[5]), std::stod(f[6]), std::stod(f[7])});
  }
  return rows;
}

TEST(EphemerisIau2006, ProgramTrackTableMatchesAnIndependentC2t06aComputation) {
  const fs::path dir = tiltops::testing::ProcessScratch("tiltops-iau2006");
  fs::create_directories(dir);
  const fs::path csv = dir / "seoul.csv";
  const std::string cmd = std::string(TILTOPS_BINARY) +
                          " ephemeris --scenario koreasat_opm --station seoul_1m2 --days 1 --step 10m --out " +
                          csv.string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::vector<Row> rows = ReadRows(csv);
  ASSERT_EQ(rows.size(), 145u);

  const tiltops::sim::Opm opm =
      tiltops::sim::LoadOpmFile(std::string(TILTOPS_SOURCE_DIR) + "/procedures/orbits/koreasat_116e.opm");
  ASSERT_EQ(opm.ref_frame, "EME2000");
  ASSERT_EQ(opm.epoch_text.substr(0, 19), "2026-03-19T23:58:43");
  const tiltops::sim::KeplerOrbit orbit(tiltops::sim::StateToElements(opm.state));
  double rb[3][3], rp[3][3], rbp[3][3];
  eraBp00(2451545.0, 0.0, rb, rp, rbp);  // rb: GCRS → EME2000
  // Seoul, seoul_1m2 of the scenario: 37.5° N, 127° E, 50 m (WGS-84).
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double phi = 37.5 / kDegHere, lam = 127.0 / kDegHere, hgt = 50.0;
  const double N = a / std::sqrt(1.0 - e2 * std::sin(phi) * std::sin(phi));
  const double st[3] = {(N + hgt) * std::cos(phi) * std::cos(lam), (N + hgt) * std::cos(phi) * std::sin(lam),
                        (N * (1.0 - e2) + hgt) * std::sin(phi)};
  const double east[3] = {-std::sin(lam), std::cos(lam), 0.0};
  const double north[3] = {-std::sin(phi) * std::cos(lam), -std::sin(phi) * std::sin(lam), std::cos(phi)};
  const double up[3] = {std::cos(phi) * std::cos(lam), std::cos(phi) * std::sin(lam), std::sin(phi)};
  double u1 = 0.0, u2 = 0.0;
  ASSERT_EQ(eraDtf2d("UTC", 2026, 3, 19, 23, 58, 43.0, &u1, &u2), 0);

  double worst_az = 0.0, worst_el = 0.0, worst_lon = 0.0, worst_range_m = 0.0;
  for (const Row& row : rows) {
    const double utc2 = u2 + row.t_s / 86400.0;  // no leap second on these days
    double a1 = 0, a2 = 0, t1 = 0, t2 = 0, rc2t[3][3];
    eraUtctai(u1, utc2, &a1, &a2);
    eraTaitt(a1, a2, &t1, &t2);
    eraC2t06a(t1, t2, u1, utc2, 0.0, 0.0, rc2t);  // UT1 = UTC (DUT1 = 0), no polar motion
    const Eigen::Vector3d r_eme = orbit.StateAt(row.t_s).r_m;
    double r_e[3] = {r_eme.x(), r_eme.y(), r_eme.z()}, r_g[3], r_t[3];
    eraTrxp(rb, r_e, r_g);  // rbᵀ: EME2000 → GCRS
    eraRxp(rc2t, r_g, r_t);
    const double lon = std::atan2(r_t[1], r_t[0]) * kDegHere;
    const double lat = std::atan2(r_t[2], std::hypot(r_t[0], r_t[1])) * kDegHere;
    const double rho[3] = {r_t[0] - st[0], r_t[1] - st[1], r_t[2] - st[2]};
    const auto dot = [](const double* x, const double* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
    const double E = dot(rho, east), Nn = dot(rho, north), U = dot(rho, up);
    double az = std::atan2(E, Nn) * kDegHere;
    if (az < 0.0) az += 360.0;
    const double el = std::atan2(U, std::hypot(E, Nn)) * kDegHere;
    const double range_m = std::sqrt(dot(rho, rho));
    EXPECT_NEAR(row.az, az, 1e-3) << row.t_s;
    EXPECT_NEAR(row.el, el, 1e-3) << row.t_s;
    EXPECT_NEAR(row.lon, lon, 1e-4) << row.t_s;
    EXPECT_NEAR(row.lat, lat, 1e-4) << row.t_s;
    EXPECT_NEAR(row.range_km * 1e3, range_m, 10.0) << row.t_s;
    worst_az = std::max(worst_az, std::abs(row.az - az));
    worst_el = std::max(worst_el, std::abs(row.el - el));
    worst_lon = std::max(worst_lon, std::abs(row.lon - lon));
    worst_range_m = std::max(worst_range_m, std::abs(row.range_km * 1e3 - range_m));
  }
  std::printf("[ measured ] %zu rows: worst |d az| %.2e deg, |d el| %.2e deg, |d lon| %.2e deg, |d range| %.2f m\n",
              rows.size(), worst_az, worst_el, worst_lon, worst_range_m);
}

}  // namespace
