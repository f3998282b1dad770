// Facts about sim/earth_orientation (issue 27):
//   * SOFA/ERFA's own published test values (ERFA src/t_erfa_c.c, github.com/liberfa/erfa,
//     the SOFA test suite t_sofa_c.c) for every routine the module calls, through the module;
//   * leap seconds: 2016-12-31T23:59:60 converts, a second 60 elsewhere is refused;
//   * the frame bias (≈ 23 mas), the IAU 2000B difference, the CIP interpolation's error;
//   * the issue's table at the KOREASAT OPM's epoch and the ITRF round trip.
#include "sim/earth_orientation.hpp"

#include <erfa.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sim/earth.hpp"
#include "sim/ephemeris.hpp"
#include "sim/opm.hpp"
#include "sim/units.hpp"
#include "test_helpers.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::sim {
namespace {

constexpr double kDay = 86400.0;
constexpr double kMas = kPi / (180.0 * 3600.0 * 1000.0);
constexpr double kGeo_m = 42164.17e3;

// TT seconds since J2000 of an MJD-form two-part date (2400000.5 + mjd).
double FromMjd(double mjd) { return (2400000.5 - 2451545.0 + mjd) * kDay; }

// The rotation angle between two rotation matrices, rad.
double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d d = a * b.transpose();
  return std::acos(std::clamp(0.5 * (d.trace() - 1.0), -1.0, 1.0));
}
// The same, robust for the tiny angles here: |vee(skew part)|.
double SmallAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d d = a * b.transpose();
  return 0.5 * Eigen::Vector3d(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1)).norm();
}

TEST(EarthOrientation, C2t06aPublishedValue) {
  // t_erfa_c.c t_c2t06a: TT = UT1 = MJD 53736.0, xp = 2.55060238e-7, yp = 1.860359247e-6 rad.
  EarthOrientationParams eop;
  eop.xp_rad = 2.55060238e-7;
  eop.yp_rad = 1.860359247e-6;
  const Eigen::Matrix3d m = ItrsFromGcrs(FromMjd(53736.0), FromMjd(53736.0), eop);
  const double want[3][3] = {{-0.1810332128305897282, 0.9834769806938592296, 0.6555550962998436505e-4},
                             {-0.9834768134136214897, -0.1810332203649130832, 0.5749800844905594110e-3},
                             {0.5773474024748545878e-3, 0.3961816829632690581e-4, 0.9999998325501747785}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(m(i, j), want[i][j], 1e-12) << i << j;
  }
}

TEST(EarthOrientation, PiecesPublishedValues) {
  // t_xys06a, t_c2ixys, t_era00, t_pom00, t_sp00 of t_erfa_c.c: the routines ItrsFromGcrs composes.
  double x = 0, y = 0, s = 0;
  eraXys06a(2400000.5, 53736.0, &x, &y, &s);
  EXPECT_NEAR(x, 0.5791308482835292617e-3, 1e-14);
  EXPECT_NEAR(y, 0.4020580099454020310e-4, 1e-15);
  EXPECT_NEAR(s, -0.1220032294164579896e-7, 1e-18);
  double rc2i[3][3];
  eraC2ixys(0.5791308486706011000e-3, 0.4020579816732961219e-4, -0.1220040848472271978e-7, rc2i);
  EXPECT_NEAR(rc2i[0][0], 0.9999998323037157138, 1e-12);
  EXPECT_NEAR(rc2i[1][2], -0.4020579110169668931e-4, 1e-12);
  EXPECT_NEAR(rc2i[2][2], 0.9999998314954627590, 1e-12);
  EXPECT_NEAR(eraEra00(2400000.5, 54388.0), 0.4022837240028158102, 1e-12);
  EXPECT_NEAR(eraSp00(2400000.5, 52541.0), -0.6216698469981019309e-11, 1e-12);
  double rpom[3][3];
  eraPom00(2.55060238e-7, 1.860359247e-6, -0.1367174580728891460e-10, rpom);
  EXPECT_NEAR(rpom[0][2], 0.2550602379999972345e-6, 1e-16);
  EXPECT_NEAR(rpom[1][2], -0.1860359246998866389e-5, 1e-16);
}

TEST(EarthOrientation, BiasAndPrecessionPublishedValues) {
  // t_bp06 (date MJD 50123.9999): rb is the frame bias (date independent), rp the precession.
  const Eigen::Matrix3d& b = Eme2000FromGcrs();
  EXPECT_NEAR(b(0, 1), -0.7078368960971557145e-7, 1e-14);
  EXPECT_NEAR(b(0, 2), 0.8056213977613185606e-7, 1e-14);
  EXPECT_NEAR(b(1, 2), 0.3305943742989134124e-7, 1e-14);
  const Eigen::Matrix3d p = MeanOfDateFromEme2000(FromMjd(50123.9999));
  EXPECT_NEAR(p(0, 0), 0.9999995504864960278, 1e-12);
  EXPECT_NEAR(p(0, 1), 0.8696112578855404832e-3, 1e-14);
  EXPECT_NEAR(p(0, 2), 0.3778929293341390127e-3, 1e-14);
  EXPECT_NEAR(p(1, 2), -0.1691646168941896285e-6, 1e-14);
  EXPECT_NEAR(p(2, 1), -0.1594554040786495076e-6, 1e-14);
  // The bias is ≈ 23 mas (ξ0 = −16.617 mas, η0 = −6.819 mas, dα0 = −14.6 mas): ≈ 4.7 m at GEO.
  const double bias = SmallAngle(b, Eigen::Matrix3d::Identity());
  EXPECT_NEAR(bias / kMas, 23.1, 0.2);
  std::cout << "[ measured ] frame bias EME2000 vs GCRF: " << bias / kMas << " mas = " << bias * kGeo_m
            << " m at GEO\n";
  // The mean-of-date frame is the bias then the precession.
  EXPECT_EIGEN_NEAR(FrameFromGcrs(InertialFrame::kMeanOfDate, FromMjd(50123.9999)), p * b, 1e-15);
}

TEST(EarthOrientation, TimeScalesPublishedValues) {
  // t_dat: ΔAT 32 s on 2003-06-01, 33 s on 2008-01-17, 37 s on 2017-09-01.
  EXPECT_EQ(TaiMinusUtc_s(util::ParseUtc("2003-06-01T00:00:00Z")), 32.0);
  EXPECT_EQ(TaiMinusUtc_s(util::ParseUtc("2008-01-17T00:00:00Z")), 33.0);
  EXPECT_EQ(TaiMinusUtc_s(util::ParseUtc("2017-09-01T00:00:00Z")), 37.0);
  // t_utctai: UTC 2453750.5 + 0.892100694 (2006-01-15, 77077.4999616 s) is TAI
  // 2453750.5 + 0.8924826384444444444 (1e-12 d); t_taitt: TAI 0.892482639 is TT 0.892855139.
  const double sec = 0.892100694 * kDay - 77040.0;  // 21:24:37.4999616
  const double unix = util::ParseUtc("2006-01-15T00:00:00Z") + 0.892100694 * kDay;
  const double want_tai = (2453750.5 - 2451545.0 + 0.8924826384444444444) * kDay;
  const double want_tt = want_tai + (0.892855139 - 0.892482639) * kDay;
  EXPECT_NEAR(want_tt - want_tai, 32.184, 1e-6);
  EXPECT_NEAR(TtSecondsSinceJ2000(2006, 1, 15, 21, 24, sec), want_tt, 1e-6);
  EXPECT_NEAR(TtSecondsSinceJ2000(unix), want_tt, 1e-6);
  EXPECT_NEAR(UnixUtcFromTt(want_tt), unix, 1e-6);
  // t_ut1utc: UTC 2453750.5 + 0.892104561 with DUT1 = 0.3341 s is UT1 2453750.5 + 0.8921006941018518519
  // (that routine takes the UT1 and returns the UTC; ours adds DUT1 to the UTC).
  const double utc = util::ParseUtc("2006-01-15T00:00:00Z") + 0.8921006941018518519 * kDay;
  const EarthOrientation e("", utc, {0.3341, 0.0, 0.0});
  EXPECT_NEAR(e.ut1_s(0.0), (2453750.5 - 2451545.0 + 0.892104561) * kDay, 1e-4);  // the input's 1e-9 d
}

TEST(EarthOrientation, ALeapSecondConverts) {
  // 2016-12-31T23:59:60 UTC = 2017-01-01T00:00:36 TAI = 2017-01-01T00:01:08.184 TT.
  const double tt_jan1 = TtSecondsSinceJ2000(2017, 1, 1, 0, 0, 0.0);
  EXPECT_NEAR(TtSecondsSinceJ2000(2016, 12, 31, 23, 59, 60.0), tt_jan1 - 1.0, 1e-6);
  EXPECT_NEAR(TtSecondsSinceJ2000(2016, 12, 31, 23, 59, 59.0), tt_jan1 - 2.0, 1e-6);
  EXPECT_NEAR(TtSecondsSinceJ2000("2016-12-31T23:59:60.5Z"), tt_jan1 - 0.5, 1e-6);
  const double jan1 = util::ParseUtc("2017-01-01T00:00:00Z");
  EXPECT_NEAR(tt_jan1, jan1 - kJ2000Unix_s + 37.0 + 32.184, 1e-6);
  EXPECT_EQ(TaiMinusUtc_s(jan1 - 0.5), 36.0);
  EXPECT_EQ(TaiMinusUtc_s(jan1), 37.0);
  // A Unix time on either side converts with its own ΔAT; back through TT to the same time.
  for (double u : {jan1 - 2.0, jan1 - 1.0, jan1 - 0.25, jan1, jan1 + 1.0}) {
    EXPECT_NEAR(UnixUtcFromTt(TtSecondsSinceJ2000(u)), u, 1e-6) << u - jan1;
  }
  // Inside the leap second: POSIX reads it as the next day's start.
  EXPECT_NEAR(UnixUtcFromTt(tt_jan1 - 0.5), jan1 + 0.5, 1e-6);
  EXPECT_TRUE(EndsWithLeapSecond(2016, 12, 31));
  EXPECT_TRUE(EndsWithLeapSecond(2015, 6, 30));
  EXPECT_TRUE(EndsWithLeapSecond(1972, 6, 30));
  EXPECT_FALSE(EndsWithLeapSecond(2016, 12, 30));
  EXPECT_FALSE(EndsWithLeapSecond(2026, 3, 19));
  EXPECT_FALSE(EndsWithLeapSecond(2020, 12, 31));
  // A run started before it counts SI seconds: 2 s after 23:59:59 is 00:00:00 and its TT.
  const EarthOrientation before("2016-12-31T23:59:59Z", jan1 - 1.0);
  EXPECT_NEAR(before.unix_utc_at(2.0), jan1, 1e-6);
  EXPECT_NEAR(before.tt_s(2.0), tt_jan1, 1e-6);
  // A run started in it: the ISO text gives the TT; UT1 runs on continuously.
  EXPECT_EQ(util::ParseUtc("2016-12-31T23:59:60Z"), jan1);
  const EarthOrientation in("2016-12-31T23:59:60Z", jan1);
  EXPECT_NEAR(in.tt_s(0.0), tt_jan1 - 1.0, 1e-6);
  EXPECT_NEAR(in.unix_utc_at(1.0), jan1, 1e-6);
  EXPECT_NEAR(in.ut1_s(1.0) - in.ut1_s(0.0), 1.0, 1e-9);
}

TEST(EarthOrientation, SecondSixtyOnADayWithoutALeapSecondIsRefused) {
  for (const char* bad : {"2026-03-19T23:59:60Z", "2016-12-30T23:59:60Z", "2016-12-31T23:58:60Z",
                          "2016-12-31T12:59:60Z", "2016-12-31T23:59:61Z"}) {
    std::string why;
    EXPECT_FALSE(util::TryParseUtc(bad, why).has_value()) << bad;
    EXPECT_FALSE(why.empty()) << bad;
    EXPECT_THROW(TtSecondsSinceJ2000(std::string_view(bad)), std::invalid_argument) << bad;
  }
  std::string why;
  util::TryParseUtc("2026-03-19T23:59:60Z", why);
  EXPECT_NE(why.find("2026-03-19 does not end in a leap second"), std::string::npos) << why;
  EXPECT_TRUE(util::TryParseUtc("2015-06-30T23:59:60.9Z", why).has_value());
}

TEST(EarthOrientation, InterpolatedCipIsWithinAHundredthOfAMilliarcsecond) {
  // Every 7 min 30 s over 4 days (and across the nodes): the interpolated matrix against the
  // full IAU 2006/2000A evaluation; and what holding a node for its whole hour would cost.
  const EarthOrientation e("2026-03-19T22:59:41Z", util::ParseUtc("2026-03-19T22:59:41Z"));
  double worst = 0.0, held = 0.0;
  for (double t = 0.0; t <= 4.0 * kDay; t += 450.0) {
    worst = std::max(worst, SmallAngle(e.ItrsFromInertial(t), e.ItrsFromInertialExact(t)));
    const double node = std::floor(t / kCipNodeStep_s) * kCipNodeStep_s;
    // Holding: C(t_node) with the ERA of t.
    const Eigen::Matrix3d exact = e.ItrsFromInertialExact(t);
    const Eigen::Matrix3d at_node = e.ItrsFromInertialExact(node);
    const double dera = kEraRate_rad_s * (t - node);
    Eigen::Matrix3d r3;
    r3 << std::cos(dera), std::sin(dera), 0, -std::sin(dera), std::cos(dera), 0, 0, 0, 1;
    held = std::max(held, SmallAngle(r3 * at_node, exact));
  }
  std::cout << "[ measured ] CIP linear interpolation, nodes every " << kCipNodeStep_s << " s: worst "
            << worst / kMas << " mas; holding a node for the hour instead: " << held / kMas << " mas\n";
  EXPECT_LT(worst, 0.01 * kMas);
  EXPECT_GT(held, 1.0 * kMas);  // why it is interpolated
}

// IAU 2000B (77 luni-solar terms, IAU 2000 precession) against IAU 2006/2000A: ~2 mas over
// 2020-2030, most of it the 2000 vs 2006 precession; below every tolerance here (0.4 m at GEO).
TEST(EarthOrientation, Iau2000bDiffersFromIau2006_2000aByAFewMilliarcseconds) {
  double worst = 0.0;
  for (double day = 0.0; day < 3653.0; day += 7.3) {
    const double tt = TtSecondsSinceJ2000(util::ParseUtc("2020-01-01T00:00:00Z")) + day * kDay;
    double a[3][3], b[3][3];
    eraPnm06a(2451545.0, tt / kDay, a);
    eraPnm00b(2451545.0, tt / kDay, b);
    Eigen::Matrix3d ma, mb;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) ma(i, j) = a[i][j], mb(i, j) = b[i][j];
    }
    worst = std::max(worst, SmallAngle(ma, mb));
  }
  std::cout << "[ measured ] IAU 2000B vs IAU 2006/2000A precession-nutation, 2020-2030: worst "
            << worst / kMas * 1000.0 << " µas = " << worst * kGeo_m << " m at GEO\n";
  EXPECT_LT(worst, 3.0 * kMas);
}

TEST(EarthOrientation, FramesConvertBothWays) {
  const double tt = TtSecondsSinceJ2000(util::ParseUtc("2026-03-19T23:58:43Z"));
  const CartesianState s{{16608.694e3, -38735.502e3, 1247.156e3}, {2824.82, 1212.90, 56.96}};
  for (InertialFrame a : {InertialFrame::kMeanOfDate, InertialFrame::kEme2000, InertialFrame::kGcrf}) {
    for (InertialFrame b : {InertialFrame::kMeanOfDate, InertialFrame::kEme2000, InertialFrame::kGcrf}) {
      const CartesianState back = ConvertInertialState(ConvertInertialState(s, a, b, tt), b, a, tt);
      EXPECT_LT((back.r_m - s.r_m).norm(), 1e-7);  // rounding at 4e7 m
    }
  }
  // EME2000 → mean of 2026: 26 years of precession, 0.33° in right ascension (the issue's).
  const CartesianState mod = ConvertInertialState(s, InertialFrame::kEme2000, InertialFrame::kMeanOfDate, tt);
  const double dra = std::remainder(std::atan2(mod.r_m.y(), mod.r_m.x()) - std::atan2(s.r_m.y(), s.r_m.x()), 2 * kPi);
  EXPECT_NEAR(deg(dra), 0.332, 0.003);
  EXPECT_EQ(ParseInertialFrame("EME2000"), InertialFrame::kEme2000);
  EXPECT_EQ(ParseInertialFrame("mean_of_date"), InertialFrame::kMeanOfDate);
  EXPECT_FALSE(ParseInertialFrame("J2000").has_value());
}

// The issue's OPM (procedures/orbits/koreasat_116e.opm before it was re-derived): an EME2000
// state whose IAU 2006/2000A sub-satellite point is 116.3205° E, 1.7508° N.
const char* kIssueOpm =
    "CCSDS_OPM_VERS = 2.0\nCREATION_DATE = 2026-03-19T18:00:00\nORIGINATOR = TILTOPS FLIGHT DYNAMICS\n"
    "OBJECT_NAME = KOREASAT 1\nOBJECT_ID = 1995-041A\nCENTER_NAME = EARTH\nREF_FRAME = EME2000\nTIME_SYSTEM = UTC\n"
    "EPOCH = 2026-03-19T23:58:43.000\nX = 16608.694401556735 [km]\nY = -38735.502511836385 [km]\n"
    "Z = 1247.156218616221 [km]\nX_DOT = 2.824823280212438 [km/s]\nY_DOT = 1.212904595755018 [km/s]\n"
    "Z_DOT = 0.056956485928992 [km/s]\n";

TEST(EarthOrientation, TheIssuesTableAtTheOpmEpoch) {
  const Opm opm = ParseOpm(kIssueOpm, "issue27.opm");
  const Ephemeris eph(OpmToOrbitParams(opm));
  const SubSatellitePoint p = eph.SubSatelliteAt(0.0);
  EXPECT_NEAR(deg(p.lon_rad), 116.3205, 1e-4);
  EXPECT_NEAR(deg(p.lat_rad), 1.7508, 1e-4);
  const AzElRange look = LookAngles(rad(37.5), rad(127.0), 50.0, eph.EcefAt(0.0));
  EXPECT_NEAR(deg(look.az_rad), 197.908, 1e-3);
  EXPECT_NEAR(deg(look.el_rad), 47.034, 1e-3);
  EXPECT_NEAR(look.range_m / 1e3, 37266.9, 0.05);  // the table's last digit (0.1 km); 10 m: below
  // The same from ERFA's one-call eraC2t06a on the message's state (EME2000 → GCRS by the bias).
  double tt1 = 0, tt2 = 0, u1 = 0, u2 = 0, a1 = 0, a2 = 0, rc2t[3][3];
  eraDtf2d("UTC", 2026, 3, 19, 23, 58, 43.0, &u1, &u2);
  eraUtctai(u1, u2, &a1, &a2);
  eraTaitt(a1, a2, &tt1, &tt2);
  eraC2t06a(tt1, tt2, u1, u2, 0.0, 0.0, rc2t);
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = rc2t[i][j];
  }
  const Eigen::Vector3d r = m * Eme2000FromGcrs().transpose() * opm.state.r_m;
  EXPECT_LT((r - eph.EcefAt(0.0)).norm(), 1e-3);
}

std::string ItrfOpmText(const CartesianState& s, const char* epoch) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "CCSDS_OPM_VERS = 2.0\nCREATION_DATE = 2026-03-19T18:00:00\nORIGINATOR = T\n"
                "OBJECT_NAME = S\nOBJECT_ID = 1\nCENTER_NAME = EARTH\nREF_FRAME = ITRF2014\n"
                "TIME_SYSTEM = UTC\nEPOCH = %s\nX = %.12f\nY = %.12f\nZ = %.12f\n"
                "X_DOT = %.15f\nY_DOT = %.15f\nZ_DOT = %.15f\n",
                epoch, s.r_m.x() / 1e3, s.r_m.y() / 1e3, s.r_m.z() / 1e3, s.v_m_s.x() / 1e3, s.v_m_s.y() / 1e3,
                s.v_m_s.z() / 1e3);
  return buf;
}

TEST(EarthOrientation, ItrfOpmRoundTripsAndTheEphemerisGivesItsLongitude) {
  const Opm eme = ParseOpm(kIssueOpm, "issue27.opm");
  for (const EarthOrientationParams& eop :
       {EarthOrientationParams{}, EarthOrientationParams{0.45, 0.2 * kMas * 1000.0, 0.35 * kMas * 1000.0},
        EarthOrientationParams{-0.7, 0.0, 0.0}}) {
    const CartesianState gcrs{Eme2000FromGcrs().transpose() * eme.state.r_m, Eme2000FromGcrs().transpose() * eme.state.v_m_s};
    const CartesianState itrs = ItrsStateFromGcrs(gcrs, eme.epoch_unix_s, eop);
    const Opm itrf = ParseOpm(ItrfOpmText(itrs, "2026-03-19T23:58:43"), "itrf.opm");
    const CartesianState back = OpmStateEme2000(itrf, eop);
    EXPECT_LT((back.r_m - eme.state.r_m).norm(), 1e-3) << eop.dut1_s;
    EXPECT_LT((back.v_m_s - eme.state.v_m_s).norm(), 1e-6) << eop.dut1_s;
    OrbitParams orbit = OpmToOrbitParams(itrf, eop);
    const Ephemeris eph(orbit);
    EXPECT_NEAR(deg(eph.SubSatelliteAt(0.0).lon_rad), deg(std::atan2(itrs.r_m.y(), itrs.r_m.x())), 1e-6);
    EXPECT_NEAR(deg(eph.SubSatelliteAt(0.0).lat_rad), deg(std::atan2(itrs.r_m.z(), std::hypot(itrs.r_m.x(), itrs.r_m.y()))), 1e-6);
  }
  // DUT1 turns the Earth: 0.45 s moves the sub-satellite point 0.45 · 15.04″ = 6.8″ west.
  const CartesianState gcrs{Eme2000FromGcrs().transpose() * eme.state.r_m, {}};
  const Eigen::Vector3d r0 = ItrsFromGcrsAtUtc(eme.epoch_unix_s, {}) * gcrs.r_m;
  const Eigen::Vector3d r1 = ItrsFromGcrsAtUtc(eme.epoch_unix_s, {0.45, 0.0, 0.0}) * gcrs.r_m;
  EXPECT_NEAR(deg(std::atan2(r1.y(), r1.x()) - std::atan2(r0.y(), r0.x())) * 3600.0, -0.45 * 15.041, 0.01);
}

TEST(EarthOrientation, CopiesShareTheNodesAndAgree) {
  const EarthOrientation a("2026-03-19T22:59:41Z", util::ParseUtc("2026-03-19T22:59:41Z"));
  const EarthOrientation b = a;
  EXPECT_EIGEN_NEAR(a.ItrsFromInertial(12345.6), b.ItrsFromInertial(12345.6), 0.0);
  EXPECT_EIGEN_NEAR(a.ItrsFromInertial(0.0), a.ItrsFromInertialExact(0.0), 1e-15);
  EXPECT_THROW(a.ItrsFromInertial(std::nan("")), std::invalid_argument);
  const Eigen::Matrix3d m = a.ItrsFromInertial(-3.5 * kDay);
  EXPECT_NEAR(AngleBetween(m * m.transpose(), Eigen::Matrix3d::Identity()), 0.0, 1e-12);
}

}  // namespace
}  // namespace tiltops::sim
