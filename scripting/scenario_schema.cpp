// The scenario schema (scenario_schema.hpp). procedures/scenarios/koreasat_i2.lua is its
// example and procedures/README.md its reference.
#include "scripting/scenario_schema.hpp"

#include <filesystem>
#include <stdexcept>

#include "control/run_verdict.hpp"
#include "sim/scenario_validation.hpp"
#include "sim/units.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::scripting::scenario {
namespace {

namespace fs = std::filesystem;

// (kDeg, the unit of angles in messages, is in scenario_schema.hpp)

void ReadSpacecraft(Reader& top, sim::SpacecraftParams& sc) {
  Reader r = top.Sub("spacecraft");
  {
    Reader in = r.Sub("inertia_kgm2");
    Num Ix = in.Number("Ix", "kg·m²").Positive();
    Num Iy = in.Number("Iy", "kg·m²").Positive();
    Num Iz = in.Number("Iz", "kg·m²").Positive();
    if (AllOk({&Ix, &Iy, &Iz})) {
      // No rigid body has one principal moment above the sum of the other two.
      const char* kWhy = " (principal moments obey the triangle inequality)";
      Ix.Require(*Ix < *Iy + *Iz, "must be < Iy + Iz = " + FormatNumber(*Iy + *Iz) + kWhy);
      Iy.Require(*Iy < *Ix + *Iz, "must be < Ix + Iz = " + FormatNumber(*Ix + *Iz) + kWhy);
      Iz.Require(*Iz < *Ix + *Iy, "must be < Ix + Iy = " + FormatNumber(*Ix + *Iy) + kWhy);
    }
    sc.Ix = *Ix;
    sc.Iy = *Iy;
    sc.Iz = *Iz;
    in.Finish();
  }
  {
    Reader w = r.Sub("wheel");
    Num h = w.Number("h_nominal_Nms", "N·m·s").Positive();
    Num h_min = w.Number("h_min_Nms", "N·m·s").NonNegative();
    Num h_max = w.Number("h_max_Nms", "N·m·s");
    Num torque = w.Number("torque_max_Nm", "N·m").Positive();
    if (AllOk({&h, &h_min, &h_max})) {
      h_min.Require(*h_min < *h, "must be < h_nominal_Nms = " + FormatNumber(*h));
      h_max.Require(*h_max > *h, "must be > h_nominal_Nms = " + FormatNumber(*h));
    }
    sc.h_nominal_Nms = *h;
    sc.h_min_Nms = *h_min;
    sc.h_max_Nms = *h_max;
    sc.wheel_torque_max_Nm = *torque;
    w.Finish();
  }
  {
    Reader p = r.Sub("pivot");
    sc.pivot_max_rad = rad(*p.Number("max_deg", kDeg).In(0.0, 90.0, false, false));
    sc.pivot_rate_max_rad_s = rad(*p.Number("rate_max_deg_s", "deg/s").Positive());
    p.Finish();
  }
  {
    Reader t = r.Sub("torquer");
    sc.torquer_dipole_Am2 = *t.Number("dipole_Am2", "A·m²").NonNegative();
    sc.torquer_skew_rad = rad(*t.Number("skew_deg", kDeg).In(-180.0, 180.0, true, true));
    t.Finish();
  }
  r.Finish();
}

void ReadOrbit(Reader& top, sim::OrbitParams& orbit, const std::string& file) {
  Reader r = top.Sub("orbit");
  r.DescribeField("opm", "string", "the path of a CCSDS OPM, relative to the scenario", false);
  r.DescribeField("oem", "string", "the path of a CCSDS OEM, relative to the scenario", false);
  const Value* opm = r.Get("opm");  // issue 13: an OPM or an OEM instead of elements
  const Value* oem = r.Get("oem");
  ReadOrbitFrame(r, orbit, opm != nullptr || oem != nullptr);  // issue 27
  if (opm != nullptr || oem != nullptr) {
    // The message supersedes elements a base scenario gave (extends merges tables); elements
    // given beside it in the same file, or by the file loaded over a base's message, are a
    // contradiction: which orbit was meant? Refused, not resolved silently.
    const Value& message = opm != nullptr ? *opm : *oem;
    for (const char* k : {"epoch_utc", "a_km", "e", "i_deg", "raan_deg", "argp_deg", "nu_deg"}) {
      const Value* element = r.Get(k);
      if (element != nullptr && (element->origin == message.origin || element->origin == 0)) {
        r.Invalid(k, *element, std::string("absent when orbit.") + (opm != nullptr ? "opm" : "oem") + " is given",
                  "the message gives the orbit; give elements or a message, not both");
      }
    }
    if (opm != nullptr && oem != nullptr) {
      r.Invalid("oem", *oem, "absent when opm is given", "orbit takes one message, opm or oem");
    } else if (opm != nullptr) {
      ReadOrbitOpm(r, *opm, file, orbit);
    } else {
      ReadOrbitOem(r, *oem, file, orbit);
    }
    ReadSlot(r, orbit);
    ReadOrbitModel(r, orbit);  // issue 13
    r.Finish();
    return;
  }
  if (const auto epoch = r.String("epoch_utc", "an ISO 8601 UTC time such as \"2026-03-20T00:00:00Z\"")) {
    std::string why;
    if (const auto t = TryParseUtc(*epoch, why)) {
      orbit.epoch_utc = *epoch;
      orbit.epoch_unix_s = *t;
    } else {
      r.Invalid("epoch_utc", *r.Get("epoch_utc"), "an ISO 8601 UTC time \"YYYY-MM-DDTHH:MM:SSZ\"", why);
    }
  }
  const double re_km = kEarthRadius_m / 1000.0;
  Num a_km = r.Number("a_km", "km");
  a_km.Require(*a_km > re_km, "must be > " + FormatNumber(re_km) + " (the Earth's radius, km)");
  Num e = r.Number("e", "dimensionless").In(0.0, 1.0, true, false);
  if (AllOk({&a_km, &e})) {
    const double perigee_km = *a_km * (1.0 - *e);
    e.Require(perigee_km > re_km, "puts the perigee a·(1 − e) = " + FormatNumber(perigee_km) +
                                      " km inside the Earth (radius " + FormatNumber(re_km) +
                                      " km)");
  }
  sim::OrbitElements& el = orbit.elements;
  el.a_m = *a_km * 1000.0;
  el.e = *e;
  el.i_rad = rad(*r.Number("i_deg", kDeg).In(0.0, 180.0, true, true));
  el.raan_rad = rad(*r.Number("raan_deg", kDeg));
  el.argp_rad = rad(*r.Number("argp_deg", kDeg));
  el.nu_rad = rad(*r.Number("nu_deg", kDeg));
  ConvertOrbitFrame(orbit);  // issue 27
  ReadSlot(r, orbit);  // issue 14 (scenario_schema_service.cpp)
  ReadOrbitModel(r, orbit);  // issue 13
  r.Finish();
}

void ReadEnvironment(Reader& top, sim::EnvironmentParams& env) {
  Reader r = top.Sub("environment");
  const auto model = r.Choice("magnetic_model", {"constant", "tilted_dipole"});
  env.magnetic_model = model == "tilted_dipole" ? sim::MagneticModel::kTiltedDipole
                                                : sim::MagneticModel::kConstantPitchField;
  env.field_Bz_T = *r.Number("field_Bz_nT", "nT") * 1e-9;
  // The tilt matters only to the tilted dipole, the torque only with solar pressure on.
  Num tilt = model == "tilted_dipole" ? r.Number("dipole_tilt_deg", kDeg)
                                      : r.NumberOr("dipole_tilt_deg", 0.0, kDeg);
  env.dipole_tilt_rad = rad(*tilt.In(-180.0, 180.0, true, true));
  env.gravity_gradient = r.Bool("gravity_gradient").value_or(false);
  const std::optional<bool> srp = r.Bool("solar_pressure");
  env.solar_pressure = srp.value_or(false);
  Num torque = srp.value_or(false) ? r.Number("solar_torque_Nm", "N·m")
                                   : r.NumberOr("solar_torque_Nm", 0.0, "N·m");
  env.solar_torque_Nm = *torque.NonNegative();
  r.Finish();
}

void ReadSensors(Reader& top, sim::SensorParams& sensors) {
  Reader r = top.Sub("sensors");
  sensors.earth_sensor_noise_var_rad2 = *r.Number("earth_sensor_noise_var_rad2", "rad²").NonNegative();
  sensors.wheel_noise_var_Nms2 = *r.Number("wheel_noise_var_Nms2", "(N·m·s)²").NonNegative();
  sensors.telemetry_period_s = *r.Number("telemetry_period_s", "s").Positive();
  r.Finish();
}

// sc_ok: the spacecraft section was valid, so the cross-checks against it mean something.
void ReadInitial(Reader& top, const sim::SpacecraftParams& sc, bool sc_ok, sim::InitialState& init) {
  Reader r = top.Sub("initial");
  // Roll is the middle 3-2-1 angle: the Euler-rate relation is singular at ±90°.
  init.roll_rad = rad(*r.Number("roll_deg", kDeg).In(-90.0, 90.0, false, false));
  init.pitch_rad = rad(*r.Number("pitch_deg", kDeg));
  init.yaw_rad = rad(*r.Number("yaw_deg", kDeg));
  const std::array<Num, 3> w = r.Vector3("rate_dev_deg_s", "deg/s");
  init.wx_rad_s = rad(*w[0]);
  init.wy_rad_s = rad(*w[1]);
  init.wz_rad_s = rad(*w[2]);
  Num h = r.NumberOr("h_Nms", sc.h_nominal_Nms, "N·m·s", "spacecraft.wheel.h_nominal_Nms");
  if (sc_ok) {
    h.In(sc.h_min_Nms, sc.h_max_Nms, true, true, "[spacecraft.wheel.h_min_Nms, h_max_Nms]");  // the wheel's range
  }
  init.h_Nms = *h;
  Num pivot = r.Number("pivot_deg", kDeg);
  if (sc_ok) {
    const double max_deg = deg(sc.pivot_max_rad);
    pivot.Require(std::abs(*pivot) <= max_deg,
                  "must be within ±spacecraft.pivot.max_deg = ±" + FormatNumber(max_deg));
  }
  init.pivot_rad = rad(*pivot);
  r.Finish();
}

void ReadEstimator(Reader& top, const sim::SpacecraftParams& sc, sim::EstimatorParams& est) {
  Reader r = top.Sub("estimator");
  est.enabled = r.Bool("enabled").value_or(false);
  {
    // 1-σ initial uncertainty; P0 is its square, state [ψ, φ, θ, ωx, ωy, ωz, h].
    Reader s = r.Sub("sigma0");
    const double yaw = rad(*s.Number("yaw_deg", kDeg).Positive());
    const double roll = rad(*s.Number("roll_deg", kDeg).Positive());
    const double pitch = rad(*s.Number("pitch_deg", kDeg).Positive());
    const double rate = *s.Number("rate_rad_s", "rad/s").Positive();
    const double h = *s.Number("h_Nms", "N·m·s").Positive();
    est.P0_diag = {yaw * yaw, roll * roll, pitch * pitch, rate * rate, rate * rate, rate * rate, h * h};
    s.Finish();
  }
  {
    Reader q = r.Sub("Q");
    const double angle = *q.Number("angle", "rad² per telemetry step").NonNegative();
    const double rate = *q.Number("rate", "(rad/s)² per telemetry step").NonNegative();
    const double h = *q.Number("h_Nms2", "(N·m·s)² per telemetry step").NonNegative();
    est.Q_diag = {angle, angle, angle, rate, rate, rate, h};
    q.Finish();
  }
  {
    Reader m = r.Sub("R");  // measurements [θ, φ, h]
    const double pitch = *m.Number("pitch_rad2", "rad²").NonNegative();
    const double roll = *m.Number("roll_rad2", "rad²").NonNegative();
    const double h = *m.Number("h_Nms2", "(N·m·s)²").NonNegative();
    est.R_diag = {pitch, roll, h};
    m.Finish();
  }
  // The paper starts the filter at zero attitude, the orbit-frame rate about pitch and the
  // nominal wheel momentum.
  est.x0 = {0.0, 0.0, 0.0, 0.0, 0.0, kEarthRate_rad_s, sc.h_nominal_Nms};
  r.Finish();
}

void ReadControl(Reader& top, sim::ControlParams& control) {
  Reader r = top.Sub("control");
  const auto feedback = r.Choice("feedback", {"estimate", "truth"});
  control.feedback = feedback == "truth" ? sim::FeedbackSource::kTruth : sim::FeedbackSource::kEstimate;
  control.uplink_delay_s = *r.Number("uplink_delay_s", "s").NonNegative();
  {
    Reader p = r.Sub("pitch");
    control.pitch.enabled = p.Bool("enabled").value_or(false);
    control.pitch.Kp_Nm_rad = *p.Number("Kp_Nm_rad", "N·m/rad").Positive();
    control.pitch.Kd_s = *p.Number("Kd_s", "s").Positive();
    control.pitch.update_s = *p.Number("update_s", "s").Positive();
    const auto profile = p.Choice("profile", {"step", "ramp"}, "step");  // issue 10, optional
    if (profile) control.pitch.profile = *profile == "ramp" ? sim::PitchProfile::kRamp : sim::PitchProfile::kStep;
    p.Finish();
  }
  {
    Reader p = r.Sub("pivot");
    control.pivot.enabled = p.Bool("enabled").value_or(false);
    Num interval = p.Number("interval_s", "s").Positive();
    control.pivot.first_s = *p.Number("first_s", "s").NonNegative();
    Num tau = p.Number("tau_s", "s").Positive();
    if (AllOk({&interval, &tau})) {
      tau.Require(2.0 * *tau < *interval, "must be < interval_s / 2 = " + FormatNumber(*interval / 2.0) +
                                              " (both pulses of a pair fit in one interval)");
    }
    control.pivot.interval_s = *interval;
    control.pivot.tau_s = *tau;
    control.pivot.lead_s = *p.Number("lead_s", "s").NonNegative();
    ReadPivotMode(p, control);  // scenario_schema_pivot.cpp
    p.Finish();
  }
  {
    Reader t = r.Sub("torquer");
    control.torquer.enabled = t.Bool("enabled").value_or(false);
    control.torquer.update_s = *t.Number("update_s", "s").Positive();
    control.torquer.threshold_rad = rad(*t.Number("threshold_deg", kDeg).NonNegative());
    control.torquer.delay_s = *t.Number("delay_s", "s (0: half the nutation period)").NonNegative();
    const auto law = t.Choice("law", {"paper", "momentum"});
    if (law) control.torquer.law = *law == "paper" ? sim::TorquerLaw::kPaper : sim::TorquerLaw::kMomentum;
    t.Finish();
  }
  r.Finish();
}

void ReadIntegrator(Reader& top, sim::IntegratorParams& integ) {
  Reader r = top.Sub("integrator", /*required=*/false);  // defaults: sim::IntegratorParams
  integ.rtol = *r.NumberOr("rtol", integ.rtol, "relative").Positive();
  integ.atol_angle_rad = *r.NumberOr("atol_angle_rad", integ.atol_angle_rad, "rad").Positive();
  integ.atol_rate_rad_s = *r.NumberOr("atol_rate_rad_s", integ.atol_rate_rad_s, "rad/s").Positive();
  integ.atol_h_Nms = *r.NumberOr("atol_h_Nms", integ.atol_h_Nms, "N·m·s").Positive();
  r.Finish();
}

void ReadTolerances(Reader& top, sim::Tolerances& tol) {
  Reader r = top.Sub("tolerances");
  tol.roll_max_rad = rad(*r.Number("roll_max_deg", kDeg).Positive());
  tol.pitch_rms_rad = rad(*r.Number("pitch_rms_deg", kDeg).Positive());
  tol.yaw_max_rad = rad(*r.Number("yaw_max_deg", kDeg).Positive());
  tol.settle_s = *r.Number("settle_s", "s").NonNegative();
  ReadServiceTolerances(r, tol);  // issue 14
  r.Finish();
}

void ReadTop(Reader& top, const std::string& default_name, sim::Scenario& s) {
  top.Known("extends");  // consumed by the loader; known so that a typo of it is suggested
  top.DescribeField("extends", "string", "a scenario name or a path relative to the file", false);
  top.DescribeField("seed", "integer", "", false, "1");
  top.DescribeField("fail_on", "string", "red, unverified, limits or none, separated by commas", false);
  top.DescribeField("duration", "duration", "s, or \"90\", \"15m\", \"6h\", \"1.5d\"", true);
  s.name = top.String("name", "a string", default_name).value_or(default_name);
  if (const Value* name = top.Get("name"); name != nullptr && s.name.empty()) {
    top.WrongType("name", *name, "a non-empty string");
  }
  s.description = top.String("description", "a string", std::string()).value_or("");
  if (const Value* seed = top.Get("seed")) {
    const bool integral = seed->kind == Value::Kind::kNumber &&
                          (seed->is_integer ? seed->integer >= 0
                                            : seed->number >= 0.0 && seed->number < 9.2e18 &&
                                                  std::floor(seed->number) == seed->number);
    if (integral) {
      s.seed = seed->is_integer ? static_cast<std::uint64_t>(seed->integer)
                                : static_cast<std::uint64_t>(seed->number);
    } else {
      top.WrongType("seed", *seed, "an integer >= 0");
    }
  }
  if (const Value* f = top.Get("fail_on")) {  // issue 28: control/run_verdict.hpp
    if (f->kind != Value::Kind::kString) {
      top.WrongType("fail_on", *f, "a string such as \"red,unverified\"");
    } else {
      try {
        control::ParseFailOn(f->string, "fail_on");
        s.fail_on = f->string;
      } catch (const std::invalid_argument& e) {
        top.Invalid("fail_on", *f, "red, unverified, limits or none, separated by commas", e.what());
      }
    }
  }
  if (const Value* d = top.Get("duration")) {
    std::string why;
    std::optional<double> seconds;
    if (d->kind == Value::Kind::kString) {
      seconds = TryParseDuration(d->string, why);
    } else if (d->kind == Value::Kind::kNumber) {
      seconds = util::TryCheckDuration(d->number, why);  // the text form's range: [0, 3650 d]
    } else {
      why = "expected seconds or a string";
    }
    if (seconds && *seconds > 0.0) {
      s.default_duration_s = *seconds;
    } else {
      if (seconds) why = "it must be > 0";
      top.Invalid("duration", *d, "a duration such as \"90\", \"15m\", \"6h\" or \"1.5d\"", why);
    }
  } else {
    top.Missing("duration", "a duration such as \"4d\", \"6h\" or a number of seconds");
  }
}

}  // namespace

sim::Scenario BuildScenario(const Table& root, const std::string& file, const Sources& sources) {
  Checker checker(file, sources);
  sim::Scenario s;
  ReadScenarioFields(checker, root, file, s);
  checker.ThrowIfAny();
  sim::ValidateScenario(s, file);  // the ranges the model is valid in (sim/scenario_validation.hpp)
  return s;
}

void ReadScenarioFields(Checker& checker, const Table& root, const std::string& file, sim::Scenario& s) {
  Reader top(checker, &root, "");
  s.source_path = file;
  ReadTop(top, fs::path(file).stem().string(), s);
  const std::size_t before = checker.count();
  ReadSpacecraft(top, s.spacecraft);
  const bool spacecraft_ok = checker.count() == before;
  ReadOrbit(top, s.orbit, file);
  ReadTruthOrbit(top, s.truth_orbit);  // issue 13
  ReadEnvironment(top, s.environment);
  ReadSensors(top, s.sensors);
  ReadInitial(top, s.spacecraft, spacecraft_ok, s.initial);
  ReadEstimator(top, s.spacecraft, s.estimator);
  ReadControl(top, s.control);
  ReadIntegrator(top, s.integrator);
  ReadTolerances(top, s.tolerances);
  ReadService(top, s.orbit, s.service);  // issue 14
  ReadLimits(top, s.limits);             // issue 9
  ReadFaults(top, s.faults);             // issue 11
  top.Finish();
  if (checker.count() == 0) CheckLimits(checker, s);
}

}  // namespace tiltops::scripting::scenario
