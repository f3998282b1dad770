// scripting/scenario_loader: the default scenario carries the paper's numbers in SI, the
// paper presets differ from it exactly as intended, and every kind of bad file fails with
// a message that names the file, the field (or file:line) and what was expected.
#include "scripting/scenario_loader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sim/units.hpp"
#include "scratch_dir.hpp"

namespace tiltops::scripting {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

const std::string kSourceDir = TILTOPS_SOURCE_DIR;
const std::string kScenarios = kSourceDir + "/procedures/scenarios/";
const std::string kData = kSourceDir + "/tests/scripting/data/";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The message of the std::invalid_argument that f throws ("" and a failure if none).
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument";
  return "";
}

std::string FileError(const std::string& fixture) {
  return ErrorOf([&] { LoadScenarioFile(kData + fixture); });
}

// Replaces the one occurrence of `from` in text (the test fails if there is none).
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// Sets an environment variable for the lifetime of the guard.
class EnvGuard {
 public:
  EnvGuard(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~EnvGuard() {
    if (old_.empty()) {
      ::unsetenv(name_);
    } else {
      ::setenv(name_, old_.c_str(), 1);
    }
  }
  EnvGuard(const EnvGuard&) = delete;
  EnvGuard& operator=(const EnvGuard&) = delete;

 private:
  const char* name_;
  std::string old_;
};

// ----- The default scenario: the paper's KOREASAT case in SI.

TEST(DefaultScenario, HasThePapersNumbersInSi) {
  const sim::Scenario s = LoadScenarioFile(kScenarios + "koreasat_i2.lua");
  EXPECT_EQ(s.name, "koreasat_i2");
  EXPECT_EQ(s.source_path, kScenarios + "koreasat_i2.lua");
  EXPECT_FALSE(s.description.empty());
  EXPECT_EQ(s.seed, 20000209u);
  EXPECT_DOUBLE_EQ(s.default_duration_s, 4 * 86400.0);

  // Ix = 16,533, Iy = 16,374, Iz = 3,565 in·lbf·s²; h = 475 in·lbf·s.
  EXPECT_NEAR(s.spacecraft.Ix, 1867.98, 0.01);
  EXPECT_NEAR(s.spacecraft.Iy, 1850.01, 0.01);
  EXPECT_NEAR(s.spacecraft.Iz, 402.79, 0.01);
  EXPECT_NEAR(s.spacecraft.h_nominal_Nms, 53.668, 0.001);
  EXPECT_NEAR(s.spacecraft.h_min_Nms, 0.9 * 53.668, 0.001);
  EXPECT_NEAR(s.spacecraft.h_max_Nms, 1.1 * 53.668, 0.001);
  EXPECT_DOUBLE_EQ(s.spacecraft.wheel_torque_max_Nm, 0.1);
  EXPECT_DOUBLE_EQ(s.spacecraft.pivot_max_rad, rad(4.0));
  EXPECT_DOUBLE_EQ(s.spacecraft.pivot_rate_max_rad_s, rad(0.1));
  EXPECT_DOUBLE_EQ(s.spacecraft.torquer_dipole_Am2, 300.0);
  EXPECT_DOUBLE_EQ(s.spacecraft.torquer_skew_rad, rad(60.0));

  EXPECT_EQ(s.orbit.epoch_utc, "2026-03-19T22:59:41Z");  // issue 14: puts the elements at 116.0° E
  EXPECT_DOUBLE_EQ(s.orbit.epoch_unix_s, 1773961181.0);  // date -u -d 2026-03-19T22:59:41Z +%s
  EXPECT_DOUBLE_EQ(s.orbit.elements.a_m, 42166.9e3);
  EXPECT_DOUBLE_EQ(s.orbit.elements.e, 0.00007);
  EXPECT_DOUBLE_EQ(s.orbit.elements.i_rad, 2.0 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(s.orbit.elements.raan_rad, rad(235.28));
  EXPECT_DOUBLE_EQ(s.orbit.elements.argp_rad, rad(23.05));
  EXPECT_DOUBLE_EQ(s.orbit.elements.nu_rad, rad(20.094));

  EXPECT_EQ(s.environment.magnetic_model, sim::MagneticModel::kConstantPitchField);
  EXPECT_NEAR(s.environment.field_Bz_T, 104.52e-9, 1e-15);
  EXPECT_DOUBLE_EQ(s.environment.dipole_tilt_rad, rad(11.5));
  EXPECT_FALSE(s.environment.gravity_gradient);
  EXPECT_FALSE(s.environment.solar_pressure);
  EXPECT_DOUBLE_EQ(s.environment.solar_torque_Nm, 5e-6);

  EXPECT_DOUBLE_EQ(s.sensors.earth_sensor_noise_var_rad2, 7.925e-8);
  EXPECT_NEAR(s.sensors.wheel_noise_var_Nms2, 1.2766e-3, 1e-7);  // 0.1 (in·lbf·s)²
  EXPECT_DOUBLE_EQ(s.sensors.telemetry_period_s, 2.0);

  // The paper's initial errors: φ = 0.5°, ψ = −0.3°, θ = 0.05°.
  EXPECT_DOUBLE_EQ(s.initial.roll_rad, rad(0.5));
  EXPECT_DOUBLE_EQ(s.initial.yaw_rad, rad(-0.3));
  EXPECT_DOUBLE_EQ(s.initial.pitch_rad, rad(0.05));
  EXPECT_EQ(s.initial.wx_rad_s, 0.0);
  EXPECT_EQ(s.initial.wy_rad_s, 0.0);
  EXPECT_EQ(s.initial.wz_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(s.initial.h_Nms, s.spacecraft.h_nominal_Nms);  // defaulted
  EXPECT_EQ(s.initial.pivot_rad, 0.0);

  const sim::EstimatorParams& est = s.estimator;
  EXPECT_TRUE(est.enabled);
  EXPECT_DOUBLE_EQ(est.P0_diag[0], rad(1.0) * rad(1.0));  // yaw
  EXPECT_DOUBLE_EQ(est.P0_diag[1], rad(1.0) * rad(1.0));  // roll
  EXPECT_DOUBLE_EQ(est.P0_diag[2], rad(0.2) * rad(0.2));  // pitch
  for (int i = 3; i < 6; ++i) EXPECT_DOUBLE_EQ(est.P0_diag[static_cast<std::size_t>(i)], 1e-10);
  EXPECT_DOUBLE_EQ(est.P0_diag[6], 0.25);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(est.Q_diag[static_cast<std::size_t>(i)], 1e-16);
  for (int i = 3; i < 6; ++i) EXPECT_DOUBLE_EQ(est.Q_diag[static_cast<std::size_t>(i)], 1e-18);
  EXPECT_NEAR(est.Q_diag[6], 1.2766e-5, 1e-9);
  EXPECT_DOUBLE_EQ(est.R_diag[0], 7.925e-8);
  EXPECT_DOUBLE_EQ(est.R_diag[1], 7.925e-8);
  EXPECT_NEAR(est.R_diag[2], 1.2766e-3, 1e-7);
  const std::array<double, 7> x0{0, 0, 0, 0, 0, kEarthRate_rad_s, s.spacecraft.h_nominal_Nms};
  EXPECT_EQ(est.x0, x0);

  EXPECT_EQ(s.control.feedback, sim::FeedbackSource::kEstimate);
  EXPECT_EQ(s.control.uplink_delay_s, 0.0);
  EXPECT_TRUE(s.control.pitch.enabled);
  EXPECT_NEAR(s.control.pitch.Kp_Nm_rad, 0.0004 * s.spacecraft.Iz, 1e-12);  // ωn = 0.02 rad/s
  EXPECT_DOUBLE_EQ(s.control.pitch.Kd_s, 70.0);                              // ζ = 0.7
  EXPECT_DOUBLE_EQ(s.control.pitch.update_s, 20.0);
  EXPECT_TRUE(s.control.pivot.enabled);
  EXPECT_DOUBLE_EQ(s.control.pivot.interval_s, 1800.0);
  EXPECT_DOUBLE_EQ(s.control.pivot.first_s, 60.0);
  EXPECT_DOUBLE_EQ(s.control.pivot.tau_s, 10.0);
  EXPECT_DOUBLE_EQ(s.control.pivot.lead_s, 900.0);
  EXPECT_TRUE(s.control.torquer.enabled);
  EXPECT_DOUBLE_EQ(s.control.torquer.update_s, 16.0);
  EXPECT_DOUBLE_EQ(s.control.torquer.threshold_rad, rad(0.05));
  EXPECT_EQ(s.control.torquer.delay_s, 0.0);

  const sim::IntegratorParams defaults;
  EXPECT_EQ(s.integrator.rtol, defaults.rtol);
  EXPECT_EQ(s.integrator.atol_angle_rad, defaults.atol_angle_rad);
  EXPECT_EQ(s.integrator.atol_rate_rad_s, defaults.atol_rate_rad_s);
  EXPECT_EQ(s.integrator.atol_h_Nms, defaults.atol_h_Nms);

  EXPECT_DOUBLE_EQ(s.tolerances.roll_max_rad, rad(0.35));
  EXPECT_DOUBLE_EQ(s.tolerances.pitch_rms_rad, rad(0.005));
  EXPECT_DOUBLE_EQ(s.tolerances.yaw_max_rad, rad(0.4));
  EXPECT_DOUBLE_EQ(s.tolerances.settle_s, 2 * 86400.0);
}

TEST(DefaultScenario, NutationPeriodIsThePapers220s) {
  // A fact of the numbers above: σ = hg/√(Ix Iy), hg = (−Ix − Iy + Iz) ω0 + h.
  const sim::Scenario s = LoadScenarioFile(DefaultScenarioPath());
  const sim::SpacecraftParams& sc = s.spacecraft;
  const double hg = (-sc.Ix - sc.Iy + sc.Iz) * kEarthRate_rad_s + sc.h_nominal_Nms;
  const double period_s = 2 * kPi / (hg / std::sqrt(sc.Ix * sc.Iy));
  EXPECT_NEAR(period_s, 220.0, 5.0);
  EXPECT_LT(2 * s.control.pivot.tau_s + period_s / 2, s.control.pivot.interval_s);
}

// ----- The paper presets: each extends the default and changes only what its figure needs.

sim::Scenario Base() { return LoadScenarioFile(kScenarios + "koreasat_i2.lua"); }

void ExpectSamePlant(const sim::Scenario& a, const sim::Scenario& b) {
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.spacecraft.Ix, b.spacecraft.Ix);
  EXPECT_EQ(a.spacecraft.h_nominal_Nms, b.spacecraft.h_nominal_Nms);
  EXPECT_EQ(a.spacecraft.pivot_max_rad, b.spacecraft.pivot_max_rad);
  EXPECT_EQ(a.orbit.elements.i_rad, b.orbit.elements.i_rad);
  EXPECT_EQ(a.orbit.epoch_unix_s, b.orbit.epoch_unix_s);
  EXPECT_EQ(a.environment.field_Bz_T, b.environment.field_Bz_T);
  EXPECT_EQ(a.initial.roll_rad, b.initial.roll_rad);
  EXPECT_EQ(a.initial.yaw_rad, b.initial.yaw_rad);
  EXPECT_EQ(a.estimator.P0_diag, b.estimator.P0_diag);
  EXPECT_EQ(a.estimator.R_diag, b.estimator.R_diag);
  EXPECT_EQ(a.control.pitch.Kp_Nm_rad, b.control.pitch.Kp_Nm_rad);
  EXPECT_EQ(a.control.pivot.tau_s, b.control.pivot.tau_s);
  EXPECT_EQ(a.tolerances.roll_max_rad, b.tolerances.roll_max_rad);
}

TEST(PaperPresets, Fig5ControlsPitchAndRollOnTheTruthWithoutTorquer) {
  const sim::Scenario s = LoadScenarioFile(ResolveScenarioPath("paper_fig5"));
  ExpectSamePlant(s, Base());
  EXPECT_EQ(s.name, "paper_fig5");  // a name is never inherited
  EXPECT_THAT(s.description, HasSubstr("Fig. 5"));
  EXPECT_EQ(s.control.feedback, sim::FeedbackSource::kTruth);
  EXPECT_TRUE(s.control.pitch.enabled);
  EXPECT_TRUE(s.control.pivot.enabled);
  EXPECT_FALSE(s.control.torquer.enabled);
  EXPECT_TRUE(s.estimator.enabled);  // its columns exist, nothing uses them
  EXPECT_DOUBLE_EQ(s.default_duration_s, 4 * 86400.0);
}

TEST(PaperPresets, Fig8RunsTheEstimatorWithOnlyTheOnboardPitchLoop) {
  const sim::Scenario s = LoadScenarioFile(ResolveScenarioPath("paper_fig8"));
  ExpectSamePlant(s, Base());
  EXPECT_EQ(s.name, "paper_fig8");
  EXPECT_THAT(s.description, HasSubstr("Fig. 8"));
  EXPECT_TRUE(s.estimator.enabled);
  EXPECT_TRUE(s.control.pitch.enabled);
  EXPECT_FALSE(s.control.pivot.enabled);
  EXPECT_FALSE(s.control.torquer.enabled);
  EXPECT_DOUBLE_EQ(s.default_duration_s, 2 * 3600.0);
}

TEST(PaperPresets, Fig9RunsEverythingOnTheEstimate) {
  const sim::Scenario s = LoadScenarioFile(ResolveScenarioPath("paper_fig9.lua"));
  ExpectSamePlant(s, Base());
  EXPECT_EQ(s.name, "paper_fig9");
  EXPECT_THAT(s.description, HasSubstr("Fig. 9"));
  EXPECT_EQ(s.control.feedback, sim::FeedbackSource::kEstimate);
  EXPECT_TRUE(s.estimator.enabled);
  EXPECT_TRUE(s.control.pitch.enabled);
  EXPECT_TRUE(s.control.pivot.enabled);
  EXPECT_TRUE(s.control.torquer.enabled);
  EXPECT_DOUBLE_EQ(s.default_duration_s, 4 * 86400.0);
}

// ----- Inheritance and defaults.

TEST(Extends, ChildWinsPerKeyAndNestedTablesMerge) {
  const sim::Scenario s = LoadScenarioString(R"(
    return {
      extends = "koreasat_i2",
      spacecraft = { wheel = { h_max_Nms = 70 } },
      initial = { rate_dev_deg_s = { 0.01, 0, -0.02 }, h_Nms = 55 },
      integrator = { rtol = 1e-8 },
    })", "inline");
  const sim::Scenario base = Base();
  EXPECT_EQ(s.name, "inline");
  EXPECT_EQ(s.spacecraft.h_max_Nms, 70.0);
  EXPECT_EQ(s.spacecraft.h_min_Nms, base.spacecraft.h_min_Nms);  // sibling kept
  EXPECT_EQ(s.spacecraft.Ix, base.spacecraft.Ix);
  EXPECT_DOUBLE_EQ(s.initial.wx_rad_s, rad(0.01));  // a list replaces the base's list
  EXPECT_DOUBLE_EQ(s.initial.wz_rad_s, rad(-0.02));
  EXPECT_EQ(s.initial.h_Nms, 55.0);
  EXPECT_EQ(s.integrator.rtol, 1e-8);
  EXPECT_EQ(s.integrator.atol_h_Nms, sim::IntegratorParams{}.atol_h_Nms);
}

TEST(Extends, CrossChecksApplyToTheMergedTable) {
  const std::string msg = ErrorOf([] {
    LoadScenarioString("return { extends = 'koreasat_i2', initial = { h_Nms = 100 } }", "child.lua");
  });
  EXPECT_THAT(msg, StartsWith("scenario child.lua: initial.h_Nms must be in ["));
  EXPECT_THAT(msg, HasSubstr("got 100"));
}

TEST(Extends, ValuesFromTheBaseAreNamedInMessages) {
  // The child raises h_nominal above the base's h_max: the offending value is the base's.
  const std::string msg = ErrorOf([] {
    LoadScenarioString("return { extends = 'koreasat_i2', spacecraft = { wheel = { h_nominal_Nms = 70 } } }",
                       "child.lua");
  });
  EXPECT_THAT(msg, StartsWith("scenario child.lua: spacecraft.wheel.h_max_Nms must be > h_nominal_Nms = 70, got "));
  EXPECT_THAT(msg, HasSubstr("(set in " + kScenarios + "koreasat_i2.lua)"));
}

TEST(Extends, CycleAndMissingBaseAreReported) {
  // Named by the file whose `extends` closes the cycle.
  EXPECT_EQ(FileError("extends_cycle_a.lua"),
            "scenario " + kData + "extends_cycle_b.lua: extends cycle: " + kData + "extends_cycle_a.lua -> " +
                kData + "extends_cycle_b.lua -> " + kData + "extends_cycle_a.lua");
  EXPECT_THAT(FileError("extends_missing.lua"),
              AllOf(StartsWith("scenario " + kData + "extends_missing.lua: extends = \"no_such_base\": no such scenario"),
                    HasSubstr(kData + "no_such_base.lua")));
}

// An operator's own scenario outside procedures/scenarios/ extends a shipped one by name; a
// scenario of that name next to it comes first.
TEST(Extends, ABareNameFallsBackToTheShippedScenarios) {
  const std::filesystem::path dir = tiltops::testing::ProcessScratch("tiltops-extends-test");
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string mine = write("bad_day.lua", "return { extends = 'koreasat_i2', seed = 77 }");
  const sim::Scenario s = LoadScenarioFile(mine);
  EXPECT_EQ(s.seed, 77u);
  EXPECT_EQ(s.name, "bad_day");
  const sim::Scenario shipped = LoadScenarioFile(DefaultScenarioPath());
  EXPECT_EQ(s.spacecraft.h_max_Nms, shipped.spacecraft.h_max_Nms);  // from the shipped base

  // A local paper_fig9.lua is the one extended, not the shipped one.
  write("paper_fig9.lua", "return { extends = 'koreasat_i2', seed = 5, duration = '2d' }");
  const sim::Scenario local = LoadScenarioFile(write("child.lua", "return { extends = 'paper_fig9' }"));
  EXPECT_EQ(local.seed, 5u);

  // Not found anywhere: both places are named.
  const std::string msg = ErrorOf([&] { LoadScenarioFile(write("lost.lua", "return { extends = 'no_such_base' }")); });
  EXPECT_THAT(msg, HasSubstr((dir / "no_such_base.lua").string()));
  EXPECT_THAT(msg, HasSubstr((std::filesystem::path(ProceduresDir()) / "scenarios" / "no_such_base.lua").string()));
}

// ----- Bad files: each message names the file and the field (or file:line).

TEST(BadScenario, SyntaxErrorGivesFileAndLine) {
  const std::string msg = FileError("syntax_error.lua");
  EXPECT_THAT(msg, StartsWith("scenario " + kData + "syntax_error.lua:5: "));
  EXPECT_THAT(msg, HasSubstr("'}' expected (to close '{' at line 2) near 'duration'"));
}

TEST(BadScenario, RuntimeErrorGivesFileAndLine) {
  const std::string msg = FileError("runtime_error.lua");
  EXPECT_THAT(msg, StartsWith("scenario " + kData + "runtime_error.lua:4: undefined global 'IN_LB'"));
  EXPECT_THAT(msg, HasSubstr("stack traceback:"));
}

TEST(BadScenario, MissingFieldNamesTheFieldAndWhatIsExpected) {
  EXPECT_EQ(FileError("missing_field.lua"),
            "scenario " + kData +
                "missing_field.lua: spacecraft.inertia_kgm2.Ix is missing (expected a number, kg·m²)");
  // The same from the default scenario with Ix deleted: exactly one line.
  const std::string text = Replace(ReadText(DefaultScenarioPath()), "Ix = 16533 * IN_LBF, ", "");
  EXPECT_EQ(ErrorOf([&] { LoadScenarioString(text, "edited.lua"); }),
            "scenario edited.lua: spacecraft.inertia_kgm2.Ix is missing (expected a number, kg·m²)");
}

TEST(BadScenario, WrongType) {
  EXPECT_EQ(FileError("wrong_type.lua"),
            "scenario " + kData +
                "wrong_type.lua: spacecraft.inertia_kgm2.Ix must be a number, got string \"1867.98\"");
}

TEST(BadScenario, NegativeInertia) {
  EXPECT_EQ(FileError("negative_inertia.lua"),
            "scenario " + kData + "negative_inertia.lua: spacecraft.inertia_kgm2.Ix must be > 0, got -1");
}

TEST(BadScenario, EccentricityOfOneIsNotAnOrbit) {
  EXPECT_EQ(FileError("hyperbolic_orbit.lua"),
            "scenario " + kData + "hyperbolic_orbit.lua: orbit.e must be in [0, 1), got 1");
}

TEST(BadScenario, UnknownFieldSuggestsTheNearestName) {
  EXPECT_EQ(FileError("unknown_field.lua"),
            "scenario " + kData + "unknown_field.lua: unknown field control.pivot.tua_s; did you mean tau_s?");
  EXPECT_THAT(ErrorOf([] { LoadScenarioString("return { extends = 'koreasat_i2', colour = 1 }", "x.lua"); }),
              AllOf(HasSubstr("unknown field colour (known fields here: "), HasSubstr("tolerances")));
}

TEST(BadScenario, EndlessLoopStopsWithAClearError) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT(FileError("endless_loop.lua"),
              AllOf(StartsWith("scenario " + kData + "endless_loop.lua:"),
                    HasSubstr("the scenario exceeded 10000000 Lua instructions (an endless loop?)")));
  // pcall cannot catch its way past the limit.
  EXPECT_THAT(FileError("endless_pcall_loop.lua"), HasSubstr("exceeded 10000000 Lua instructions"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
}

TEST(BadScenario, MustReturnATable) {
  EXPECT_EQ(FileError("not_a_table.lua"),
            "scenario " + kData + "not_a_table.lua: must return a table, got number (end the file with return { ... })");
  EXPECT_THAT(ErrorOf([] { LoadScenarioString("local x = 1", "empty.lua"); }),
              HasSubstr("scenario empty.lua: must return a table, got nil"));
}

TEST(BadScenario, MissingFile) {
  EXPECT_THAT(FileError("no_such_file.lua"),
              StartsWith(kData + "no_such_file.lua: cannot open the scenario: no such file"));
  EXPECT_THAT(ErrorOf([] { LoadScenarioFile(kData); }),
              HasSubstr(": cannot read the scenario: it is a directory, not a regular file"));
}

TEST(BadScenario, EveryProblemIsReportedOnItsOwnLine) {
  const std::string msg = FileError("bad_values.lua");
  const std::string p = "scenario " + kData + "bad_values.lua: ";
  EXPECT_THAT(msg, HasSubstr(p + "spacecraft.inertia_kgm2.Iz must be < Ix + Iy = "));
  EXPECT_THAT(msg, HasSubstr("(principal moments obey the triangle inequality), got 5000"));
  EXPECT_THAT(msg, HasSubstr(p + "spacecraft.wheel.h_min_Nms must be < h_nominal_Nms = "));
  EXPECT_THAT(msg, HasSubstr(p + "spacecraft.pivot.max_deg must be in (0, 90), got 95"));
  EXPECT_THAT(msg, HasSubstr(p + "orbit.a_km must be > 6378.137 (the Earth's radius, km), got 6000"));
  EXPECT_THAT(msg, HasSubstr(p + "orbit.epoch_utc must be an ISO 8601 UTC time \"YYYY-MM-DDTHH:MM:SSZ\""
                                 ", got string \"2026-02-30T00:00:00Z\": day 30 does not exist in month 2"));
  EXPECT_THAT(msg, HasSubstr(p + "environment.magnetic_model must be one of \"constant\", \"tilted_dipole\", "
                                 "got \"tilted-dipole\"; did you mean \"tilted_dipole\"?"));
  EXPECT_THAT(msg, HasSubstr(p + "control.feedback must be one of \"estimate\", \"truth\", got \"truht\"; "
                                 "did you mean \"truth\"?"));
  EXPECT_THAT(msg, HasSubstr(p + "control.pivot.tau_s must be < interval_s / 2 = 900"));
  EXPECT_THAT(msg, HasSubstr(p + "duration must be a duration such as \"90\", \"15m\", \"6h\" or \"1.5d\", "
                                 "got string \"4 days\": unknown unit \"days\""));
  // Nothing derived from the broken spacecraft is reported on top (initial.h_Nms, pivot_deg).
  EXPECT_THAT(msg, Not(HasSubstr("initial.")));
}

TEST(Sandbox, NoBytecodeNoOsNoPrint) {
  EXPECT_THAT(FileError("bytecode.lua"),
              AllOf(StartsWith("scenario " + kData + "bytecode.lua:3: "),
                    HasSubstr("attempt to load a binary chunk (mode is 't')")));
  EXPECT_THAT(FileError("sandbox_os.lua"),
              StartsWith("scenario " + kData + "sandbox_os.lua:2: undefined global 'os'"));
  for (const char* name : {"io", "package", "debug", "dofile", "loadfile", "require", "print"}) {
    EXPECT_THAT(ErrorOf([&] { LoadScenarioString(std::string("local x = ") + name + "\nreturn {}", "g.lua"); }),
                StartsWith(std::string("scenario g.lua:1: undefined global '") + name + "'"));
  }
  // load() of source text still works, and math is there.
  const sim::Scenario s = LoadScenarioString(
      "return { extends = 'koreasat_i2', seed = load('return 6 * 7')() + math.floor(0.5) }", "ok.lua");
  EXPECT_EQ(s.seed, 42u);
}

TEST(Sandbox, MemoryIsCapped) {
  EXPECT_EQ(ErrorOf([] { LoadScenarioString("local s = string.rep('x', 100 * 1024 * 1024)\nreturn {}", "mem.lua"); }),
            "scenario mem.lua: not enough memory (a scenario may use 64 MiB)");
}

TEST(Sandbox, NonDataValuesAreRejected) {
  EXPECT_THAT(ErrorOf([] { LoadScenarioString("return { extends = 'koreasat_i2', seed = print }", "f.lua"); }),
              HasSubstr("undefined global 'print'"));
  EXPECT_EQ(ErrorOf([] { LoadScenarioString("return { extends = 'koreasat_i2', seed = function() end }", "f.lua"); }),
            "scenario f.lua: seed must be data (a number, string, boolean or table), got function");
  EXPECT_THAT(ErrorOf([] { LoadScenarioString("local t = {}; t.t = t; return t", "c.lua"); }),
              HasSubstr("nested too deeply"));
}

// ----- Durations and paths.

TEST(ParseDuration, AcceptsSecondsMinutesHoursDays) {
  EXPECT_EQ(ParseDuration("90"), 90.0);
  EXPECT_EQ(ParseDuration("90s"), 90.0);
  EXPECT_EQ(ParseDuration("15m"), 900.0);
  EXPECT_EQ(ParseDuration("6h"), 21600.0);
  EXPECT_EQ(ParseDuration("3d"), 259200.0);
  EXPECT_EQ(ParseDuration("1.5d"), 129600.0);
  EXPECT_EQ(ParseDuration(" 2h "), 7200.0);
  EXPECT_EQ(ParseDuration("30 m"), 1800.0);
  EXPECT_EQ(ParseDuration("0"), 0.0);
  EXPECT_EQ(ParseDuration("2.5e1s"), 25.0);
}

TEST(ParseDuration, RejectsNegativeEmptyAndGarbage) {
  EXPECT_EQ(ErrorOf([] { ParseDuration(""); }),
            "duration \"\": it is empty (expected e.g. \"90\", \"90s\", \"15m\", \"6h\", \"1.5d\")");
  EXPECT_THAT(ErrorOf([] { ParseDuration("-5m"); }), StartsWith("duration \"-5m\": it is negative"));
  EXPECT_THAT(ErrorOf([] { ParseDuration("abc"); }), HasSubstr("it does not start with a number"));
  EXPECT_THAT(ErrorOf([] { ParseDuration("5x"); }), HasSubstr("unknown unit \"x\""));
  EXPECT_THAT(ErrorOf([] { ParseDuration("1.5.d"); }), HasSubstr("unknown unit \".d\""));
  EXPECT_THAT(ErrorOf([] { ParseDuration("h"); }), HasSubstr("it does not start with a number"));
  EXPECT_THAT(ErrorOf([] { ParseDuration("inf"); }), HasSubstr("it is not a finite number"));
  EXPECT_THAT(ErrorOf([] { ParseDuration("1e999"); }), HasSubstr("out of range"));
}

TEST(Paths, ResolveANameOrAPath) {
  const EnvGuard env("TILTOPS_PROCEDURES", (kSourceDir + "/procedures").c_str());
  EXPECT_EQ(ProceduresDir(), kSourceDir + "/procedures");
  EXPECT_EQ(DefaultScenarioPath(), kScenarios + "koreasat_i2.lua");
  EXPECT_EQ(ResolveScenarioPath("koreasat_i2"), kScenarios + "koreasat_i2.lua");
  EXPECT_EQ(ResolveScenarioPath("koreasat_i2.lua"), kScenarios + "koreasat_i2.lua");
  EXPECT_EQ(ResolveScenarioPath(kData + "wrong_type.lua"), kData + "wrong_type.lua");
  EXPECT_EQ(ErrorOf([] { ResolveScenarioPath("nope"); }),
            "scenario nope: no such file (looked in nope, " + kScenarios + "nope, " + kScenarios + "nope.lua)");
}

TEST(Paths, ProceduresDirFollowsTheEnvironment) {
  {
    const EnvGuard env("TILTOPS_PROCEDURES", "/opt/tiltops/procedures");
    EXPECT_EQ(ProceduresDir(), "/opt/tiltops/procedures");
    EXPECT_THAT(ErrorOf([] { ResolveScenarioPath("koreasat_i2"); }),
                HasSubstr("/opt/tiltops/procedures/scenarios/koreasat_i2.lua"));
  }
  const EnvGuard empty("TILTOPS_PROCEDURES", "");
  EXPECT_EQ(ProceduresDir(), TILTOPS_SOURCE_PROCEDURES);
}

}  // namespace
}  // namespace tiltops::scripting
