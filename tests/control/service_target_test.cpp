// The service geometry against the ground's exact reference toward the target
// (control/target_reference.hpp): an ideal satellite pointed by it delivers the beam and the
// polarization exactly, and attitude errors move the beam as the geometry says.
#include "control/target_reference.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "service/service.hpp"
#include "sim/earth.hpp"
#include "sim/units.hpp"
#include "service_orbits.hpp"
#include "test_helpers.hpp"

namespace tiltops::control {
namespace {

using service::BeamSample;
using service::ServiceModel;

using testing::kSyncRadius_m;
using testing::PaperOrbit;

// A truly geostationary satellite (i = 0, e = 0, synchronous radius) over 116° E.
sim::Scenario IdealGeo() {
  sim::Scenario s = PaperOrbit();
  s.orbit.elements = {kSyncRadius_m, 0.0, 0.0, 0.0, 0.0, 0.0};
  const double lm = sim::Ephemeris(s.orbit).MeanLongitudeRad(0.0);
  s.orbit.elements.nu_rad = rad(116.0) - lm;  // ν = slot − (Ω + ω + M − GMST) at the epoch
  return s;
}

TEST(ServiceTarget, AnIdealSatelliteDeliversBeamAndPolarizationExactlyAllDay) {
  for (const bool seoul : {false, true}) {
    sim::Scenario sc = IdealGeo();
    sc.service.pol_angle_rad = rad(30.0);
    if (seoul) {
      sc.service.target_given = true;
      sc.service.target_lat_rad = rad(37.5);
      sc.service.target_lon_rad = rad(127.0);
    }
    const ServiceModel model(sc);
    const TargetReference ideal(sc.orbit, model.target_lat_rad(), model.target_lon_rad());
    for (double t = 0.0; t <= 86400.0; t += 3600.0) {
      const BeamSample b = model.Beam(t, model.ephemeris().EciAt(t), ideal.At(t, model.ephemeris().EciAt(t)));
      EXPECT_NEAR(b.beam_error_km, 0.0, 1e-3) << t;
      EXPECT_NEAR(b.eirp_loss_dB, 0.0, 1e-9);
      // (i = 0 to the epoch's mean equator: nutation tilts the Earth's equator of date by up to
      // 20″ from it, and the polarization at the target turns by a fraction of that.)
      EXPECT_NEAR(b.pol_error_deg, 0.0, 1e-3) << t;
      EXPECT_DOUBLE_EQ(b.xpd_dB, 99.0);
    }
  }
}

TEST(ServiceTarget, RollOrPitchErrorMovesTheBeamByAltitudeTimesTanYawDoesNot) {
  const sim::Scenario sc = IdealGeo();
  const ServiceModel model(sc);
  const TargetReference ideal(sc.orbit, model.target_lat_rad(), model.target_lon_rad());
  const double t = 7200.0;
  const sim::CartesianState s = model.ephemeris().EciAt(t);
  const double altitude = kSyncRadius_m - sim::kWgs84A_m;
  for (double err_deg : {0.02, 0.1, 0.3}) {
    Attitude321 roll = ideal.At(t, model.ephemeris().EciAt(t)), pitch = ideal.At(t, model.ephemeris().EciAt(t));
    roll.roll_rad += rad(err_deg);
    pitch.pitch_rad += rad(err_deg);
    const double expected_km = altitude * std::tan(rad(err_deg)) / 1e3;
    EXPECT_NEAR(model.Beam(t, s, roll).beam_error_km / expected_km, 1.0, 0.01) << err_deg;
    EXPECT_NEAR(model.Beam(t, s, pitch).beam_error_km / expected_km, 1.0, 0.01) << err_deg;
    EXPECT_NEAR(model.Beam(t, s, roll).off_axis_deg, err_deg, 1e-9);
  }
  Attitude321 yawed = ideal.At(t, model.ephemeris().EciAt(t));
  yawed.yaw_rad += rad(1.0);
  const BeamSample b = model.Beam(t, s, yawed);
  EXPECT_NEAR(b.beam_error_km, 0.0, 1e-3);  // yaw turns the beam about its own axis
  EXPECT_NEAR(std::abs(b.pol_error_deg), 1.0, 1e-6);  // ... and the polarization with it
  EXPECT_NEAR(b.pol_loss_dB, -20.0 * std::log10(std::cos(rad(1.0))), 1e-9);
  EXPECT_NEAR(b.xpd_dB, -20.0 * std::log10(std::tan(rad(1.0))), 1e-6);  // 35.2 dB
}

}  // namespace
}  // namespace tiltops::control
