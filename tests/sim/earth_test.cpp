// Facts about sim/earth.cpp against published values: n-vector's published geodetic -> ECEF
// example, the WGS-84 ellipsoid's axes, geodetic <-> ECEF round trips, look-angle geometry
// and the UTC grammar. (The Earth's rotation: tests/sim/earth_orientation_test.cpp.)
#include "sim/earth.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sim/units.hpp"
#include "test_helpers.hpp"

namespace tiltops::sim {
namespace {

constexpr double kArcsec = kPi / (180.0 * 3600.0);

TEST(Earth, GeodeticToEcefMatchesThePublishedNvectorExample) {
  // Gade's n-vector documentation, Example 4 (WGS-84): lat 1°, lon 2°, height 3 m ->
  // p_EB_E = (6373290.27721828, 222560.20067474, 110568.82718179) m.
  const Eigen::Vector3d r = GeodeticToEcef(rad(1.0), rad(2.0), 3.0);
  EXPECT_EIGEN_NEAR(r, Eigen::Vector3d(6373290.27721828, 222560.20067474, 110568.82718179), 1e-6);
}

TEST(Earth, Wgs84AxesAtTheEquatorAndPole) {
  EXPECT_EIGEN_NEAR(GeodeticToEcef(0.0, 0.0, 0.0), Eigen::Vector3d(6378137.0, 0.0, 0.0), 1e-9);
  EXPECT_EIGEN_NEAR(GeodeticToEcef(kPi / 2, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 6356752.314245), 1e-5);
  EXPECT_EIGEN_NEAR(GeodeticToEcef(0.0, kPi / 2, 100.0), Eigen::Vector3d(0.0, 6378237.0, 0.0), 1e-8);
}

TEST(Earth, SurfaceLatLonIsTheGeodeticLatitudeOfASurfacePoint) {
  for (double lat : {-90.0, -89.999, -60.0, -37.5, 0.0, 0.001, 36.1, 37.5, 45.0, 89.9999, 90.0}) {
    for (double lon : {-179.0, -105.64, 0.0, 116.0, 127.5, 180.0}) {
      const Eigen::Vector3d r = GeodeticToEcef(rad(lat), rad(lon), 0.0);
      double la = 0, lo = 0, iter_la = 0, iter_lo = 0, h = 0;
      SurfaceLatLon(r, la, lo);
      EcefToGeodetic(r, iter_la, iter_lo, h);
      EXPECT_NEAR(deg(la), lat, 1e-12) << lat << " " << lon;
      EXPECT_NEAR(la, iter_la, 1e-14) << lat << " " << lon;  // the iteration's answer
      EXPECT_EQ(lo, iter_lo);  // the same atan2(y, x)
    }
  }
  // Off the surface it is not the geodetic latitude: the closed form holds for h = 0 only.
  double la = 0, lo = 0;
  SurfaceLatLon(GeodeticToEcef(rad(45.0), 0.0, 35786e3), la, lo);
  EXPECT_GT(std::abs(deg(la) - 45.0), 0.1);
}

TEST(Earth, GeodeticRoundTripsEverywhereIncludingPolesAndGeo) {
  for (double lat : {-90.0, -89.999, -60.0, -37.5, 0.0, 0.001, 37.5, 45.0, 89.9999, 90.0}) {
    for (double lon : {-179.0, -105.64, 0.0, 116.0, 127.0, 180.0}) {
      for (double alt : {-400.0, 0.0, 4347.667, 35786e3}) {
        double la = 0, lo = 0, h = 0;
        EcefToGeodetic(GeodeticToEcef(rad(lat), rad(lon), alt), la, lo, h);
        EXPECT_NEAR(deg(la), lat, 1e-10) << lat << " " << lon << " " << alt;
        if (std::abs(lat) < 90.0) {
          EXPECT_NEAR(std::remainder(deg(lo) - lon, 360.0), 0.0, 1e-10);
        }
        EXPECT_NEAR(h, alt, 1e-6) << lat << " " << lon << " " << alt;
      }
    }
  }
}

TEST(Earth, LookAnglesFollowTheLocalEllipsoidNormal) {
  const double lat = rad(37.5), lon = rad(127.0), alt = 50.0;
  // A point straight up the ellipsoid normal is at the zenith.
  const AzElRange up = LookAngles(lat, lon, alt, GeodeticToEcef(lat, lon, alt + 1000e3));
  EXPECT_NEAR(deg(up.el_rad), 90.0, 1e-9);
  EXPECT_NEAR(up.range_m, 1000e3, 1e-6);
  // Displacements along the local east and north are on the horizon at 90° and 0°.
  const Eigen::Vector3d stn = GeodeticToEcef(lat, lon, alt);
  const Eigen::Vector3d east(-std::sin(lon), std::cos(lon), 0.0);
  const Eigen::Vector3d north(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat));
  const AzElRange e = LookAngles(lat, lon, alt, stn + 5e3 * east);
  EXPECT_NEAR(deg(e.az_rad), 90.0, 1e-9);
  EXPECT_NEAR(deg(e.el_rad), 0.0, 1e-9);
  const AzElRange n = LookAngles(lat, lon, alt, stn + 5e3 * north);
  EXPECT_NEAR(deg(n.az_rad), 0.0, 1e-9);
}

TEST(Earth, LookAnglesToAGeoSatelliteDueSouthMatchSphericalTrigonometry) {
  // A GEO satellite on the station's meridian is due south of a northern station; for a
  // geocentric station vector (lat_c) the elevation is atan((cos lat_c − R/r)/sin lat_c) with
  // R the station's geocentric radius, r the orbit radius (flat local plane tilted by φ − φc).
  const double lat = rad(37.5), lon = rad(127.0);
  const double r_geo = 42164.17e3;
  const Eigen::Vector3d sat(r_geo * std::cos(lon), r_geo * std::sin(lon), 0.0);
  const AzElRange look = LookAngles(lat, lon, 0.0, sat);
  EXPECT_NEAR(deg(look.az_rad), 180.0, 1e-9);
  const Eigen::Vector3d stn = GeodeticToEcef(lat, lon, 0.0);
  const double lat_c = std::atan2(stn.z(), std::hypot(stn.x(), stn.y()));
  const double R = stn.norm();
  const double el_c = std::atan((std::cos(lat_c) - R / r_geo) / std::sin(lat_c));
  // Elevation above the geodetic horizon = above the geocentric one minus (φ − φc).
  EXPECT_NEAR(deg(look.el_rad), deg(el_c - (lat - lat_c)), 1e-9);
  EXPECT_NEAR(look.range_m, (sat - stn).norm(), 1e-6);
}

TEST(Earth, IsoUtcRoundTripsAndRefusesNonsense) {
  EXPECT_DOUBLE_EQ(ParseIsoUtc("1970-01-01T00:00:00Z"), 0.0);
  EXPECT_DOUBLE_EQ(ParseIsoUtc("2000-01-01T12:00:00Z"), 946728000.0);
  EXPECT_DOUBLE_EQ(ParseIsoUtc("1992-08-20T12:14:00Z"), 714312840.0);
  EXPECT_EQ(FormatIsoUtc(714312840.0), "1992-08-20T12:14:00Z");
  EXPECT_EQ(FormatIsoUtc(951782400.0 + 0.4), "2000-02-29T00:00:00Z");
  EXPECT_EQ(FormatIsoUtc(-1.0), "1969-12-31T23:59:59Z");
  for (double t : {0.0, 1e9, 1.7e9, 4102444799.0}) EXPECT_DOUBLE_EQ(ParseIsoUtc(FormatIsoUtc(t)), t);
  EXPECT_THROW(ParseIsoUtc("2026-02-29T00:00:00Z"), std::invalid_argument);
  EXPECT_THROW(ParseIsoUtc("2026-13-01T00:00:00Z"), std::invalid_argument);
  EXPECT_THROW(ParseIsoUtc("2026-03-20 00:00:00"), std::invalid_argument);
  try {
    ParseIsoUtc("2026-03-20T24:00:00Z");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time of day"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tiltops::sim
