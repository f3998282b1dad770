// The scenario schema's reference (scenario_schema_docs.hpp). The type, unit, default and
// range of each field are recorded while the schema code reads (scenario_reader.hpp): the
// walk runs the loader's own reading over every shipped scenario, once more with a fault of
// every kind and a station of every tracking mode, and once over an empty table, so that
// every branch that reads a field runs. What a field means is written here, one row a path;
// the tests hold the rows to the fields read, both ways.
#include "scripting/scenario_schema_docs.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <filesystem>
#include <map>
#include <memory>
#include <string_view>

#include "control/limits.hpp"
#include "scripting/scenario_extends.hpp"
#include "scripting/scenario_loader.hpp"
#include "scripting/scenario_schema.hpp"
#include "sim/fault_spec.hpp"
#include "sim/scenario_validation.hpp"
#include "util/doc_text.hpp"
#include "util/input_file.hpp"

namespace tiltops::scripting {
namespace {

namespace fs = std::filesystem;
using scenario::FieldRecord;
using scenario::SchemaRecord;
using scenario::Table;
using scenario::Value;

struct Meaning {
  const char* path;
  const char* text;
};

constexpr Meaning kMeanings[] = {
    {"extends", "the base scenario, loaded first and merged under this one (a name next to the file, then "
                "shipped in procedures/scenarios/; or a path relative to the file)"},
    {"name", "the scenario's name (the default: the file's stem); never inherited"},
    {"description", "a line about the scenario"},
    {"seed", "the seed of every random draw of the run (an integer >= 0)"},
    {"fail_on", "what else fails a run besides failed checks (control/run_verdict.hpp)"},
    {"duration", "the run's default length (--duration overrides it)"},
    {"spacecraft", "the spacecraft's constants"},
    {"spacecraft.inertia_kgm2", "the principal moments of inertia; each must be < the sum of the other two"},
    {"spacecraft.inertia_kgm2.Ix", "about the roll axis"},
    {"spacecraft.inertia_kgm2.Iy", "about the pitch axis"},
    {"spacecraft.inertia_kgm2.Iz", "about the yaw axis"},
    {"spacecraft.wheel", "the momentum wheel"},
    {"spacecraft.wheel.h_nominal_Nms", "nominal wheel momentum"},
    {"spacecraft.wheel.h_min_Nms", "lower end of the wheel's range (< h_nominal_Nms)"},
    {"spacecraft.wheel.h_max_Nms", "upper end of the wheel's range (> h_nominal_Nms)"},
    {"spacecraft.wheel.torque_max_Nm", "the wheel's torque limit"},
    {"spacecraft.pivot", "the wheel's pivot (the roll actuator)"},
    {"spacecraft.pivot.max_deg", "the pivot's travel, ±"},
    {"spacecraft.pivot.rate_max_deg_s", "the pivot's rate limit"},
    {"spacecraft.torquer", "the magnetic torquer (the yaw actuator)"},
    {"spacecraft.torquer.dipole_Am2", "its dipole"},
    {"spacecraft.torquer.skew_deg", "β of Eq. 17: the dipole's skew from the roll axis"},
    {"orbit", "the orbit: elements at epoch_utc, or a CCSDS message (opm or oem)"},
    {"orbit.opm", "an OPM's state vector instead of the elements (sim/opm.hpp)"},
    {"orbit.oem", "an OEM's first state vector instead of the elements (sim/oem.hpp)"},
    {"orbit.epoch_utc", "the epoch of the elements and the run's start, exactly \"YYYY-MM-DDTHH:MM:SSZ\""},
    {"orbit.a_km", "semi-major axis; the perigee a(1 - e) must be above the Earth"},
    {"orbit.e", "eccentricity"},
    {"orbit.i_deg", "inclination"},
    {"orbit.raan_deg", "right ascension of the ascending node"},
    {"orbit.argp_deg", "argument of perigee"},
    {"orbit.nu_deg", "true anomaly at epoch"},
    {"orbit.frame", "the frame of the elements: the mean equator and equinox of the epoch, of J2000, or the "
                    "GCRF; converted at load to the mean of the epoch (ignored with opm/oem)"},
    {"orbit.dut1_s", "UT1 - UTC (IERS Bulletin A), held over the run"},
    {"orbit.xp_arcsec", "polar motion x of the CIP (IERS Bulletin A)"},
    {"orbit.yp_arcsec", "polar motion y of the CIP (IERS Bulletin A)"},
    {"orbit.slot_lon_deg", "the orbital slot, deg E; refused when the elements' mean longitude at epoch is more "
                           "than 0.05 deg from it"},
    {"orbit.model", "the truth orbit's propagation: Keplerian, or with the secular drift of i and Ω"},
    {"truth_orbit", "the truth's orbit as an offset from the ground's knowledge (an orbit-determination error)"},
    {"truth_orbit.i_deg", "inclination offset"},
    {"truth_orbit.raan_deg", "node offset"},
    {"truth_orbit.a_km", "semi-major axis offset"},
    {"truth_orbit.u_deg", "argument of latitude offset"},
    {"environment", "the disturbance environment"},
    {"environment.magnetic_model", "the geomagnetic field: constant along pitch, or a tilted dipole"},
    {"environment.field_Bz_nT", "the field along pitch (Eq. 16)"},
    {"environment.dipole_tilt_deg", "the dipole's tilt; required with magnetic_model = \"tilted_dipole\""},
    {"environment.gravity_gradient", "the gravity-gradient torque on or off"},
    {"environment.solar_pressure", "the solar radiation pressure torque on or off"},
    {"environment.solar_torque_Nm", "the solar torque's amplitude; required with solar_pressure"},
    {"sensors", "the sensors"},
    {"sensors.earth_sensor_noise_var_rad2", "the Earth sensor's noise variance (roll and pitch)"},
    {"sensors.wheel_noise_var_Nms2", "the wheel-momentum measurement's noise variance"},
    {"sensors.telemetry_period_s", "the telemetry frame period"},
    {"initial", "the initial state of the truth"},
    {"initial.roll_deg", "roll (the middle 3-2-1 angle: the Euler rates are singular at ±90)"},
    {"initial.pitch_deg", "pitch"},
    {"initial.yaw_deg", "yaw"},
    {"initial.rate_dev_deg_s", "the body rates' deviation from the orbit frame's rate"},
    {"initial.h_Nms", "wheel momentum"},
    {"initial.pivot_deg", "pivot angle, within ±spacecraft.pivot.max_deg"},
    {"estimator", "the EKF, state [ψ, φ, θ, ωx, ωy, ωz, h], measurements [θ, φ, h]"},
    {"estimator.enabled", "the estimator on or off"},
    {"estimator.sigma0", "the 1-σ initial uncertainty: P0 = diag(σψ², σφ², σθ², σω² ×3, σh²)"},
    {"estimator.sigma0.yaw_deg", "of yaw"},
    {"estimator.sigma0.roll_deg", "of roll"},
    {"estimator.sigma0.pitch_deg", "of pitch"},
    {"estimator.sigma0.rate_rad_s", "of each body rate"},
    {"estimator.sigma0.h_Nms", "of the wheel momentum"},
    {"estimator.Q", "the process noise: Q = diag(angle ×3, rate ×3, h_Nms2)"},
    {"estimator.Q.angle", "of each angle"},
    {"estimator.Q.rate", "of each rate"},
    {"estimator.Q.h_Nms2", "of the wheel momentum"},
    {"estimator.R", "the measurement noise: R = diag(pitch, roll, h)"},
    {"estimator.R.pitch_rad2", "of the Earth sensor's pitch"},
    {"estimator.R.roll_rad2", "of the Earth sensor's roll"},
    {"estimator.R.h_Nms2", "of the wheel momentum"},
    {"control", "the ground loop and the onboard pitch loop"},
    {"control.feedback", "what the controllers act on: the EKF's estimate, or the truth (the paper's Fig. 5)"},
    {"control.uplink_delay_s", "the delay of an uplinked command"},
    {"control.pitch", "the onboard pitch loop"},
    {"control.pitch.enabled", "on or off"},
    {"control.pitch.Kp_Nm_rad", "proportional gain"},
    {"control.pitch.Kd_s", "derivative time"},
    {"control.pitch.update_s", "the pitch reference's update period"},
    {"control.pitch.profile", "the pitch reference between updates: steps, or a ramp"},
    {"control.pivot", "the ground loop's pivot pairs (the roll)"},
    {"control.pivot.enabled", "on or off"},
    {"control.pivot.interval_s", "the time between pairs"},
    {"control.pivot.first_s", "the first pair's time"},
    {"control.pivot.tau_s", "a pulse's length; 2τ < interval_s"},
    {"control.pivot.lead_s", "how far ahead a pair is computed"},
    {"control.pivot.mode", "pulse pairs, or the continuous feed-forward (control/pivot_feed_forward.hpp)"},
    {"control.pivot.update_s", "the continuous feed-forward's cadence (> uplink_delay_s)"},
    {"control.torquer", "the ground loop's torquer logic (the yaw, Eq. 32)"},
    {"control.torquer.enabled", "on or off"},
    {"control.torquer.update_s", "the logic's period"},
    {"control.torquer.threshold_deg", "the yaw error that switches the torquer on"},
    {"control.torquer.delay_s", "t_d: off this long after the error changes sign (0: half the nutation period)"},
    {"control.torquer.law", "\"paper\": Eq. 32 exactly (the yaw error alone); \"momentum\": the momentum "
                            "direction's error projected on the torque, also off t_d after |e| is back inside "
                            "half the threshold"},
    {"integrator", "CVODE's tolerances (optional; defaults: sim::IntegratorParams)"},
    {"integrator.rtol", "relative tolerance"},
    {"integrator.atol_angle_rad", "absolute tolerance of the angles"},
    {"integrator.atol_rate_rad_s", "absolute tolerance of the rates"},
    {"integrator.atol_h_Nms", "absolute tolerance of the wheel momentum"},
    {"tolerances", "the pointing the daily plan checks, after settling"},
    {"tolerances.roll_max_deg", "largest |roll error|"},
    {"tolerances.pitch_rms_deg", "RMS pitch error"},
    {"tolerances.yaw_max_deg", "largest |yaw error|"},
    {"tolerances.settle_s", "when the checks (and the error limits) start"},
    {"tolerances.eirp_loss_max_dB", "largest EIRP loss at the target (estimate)"},
    {"tolerances.pol_error_max_deg", "largest polarization error at the target"},
    {"service", "what the customer on the ground sees (control/service.hpp); optional"},
    {"service.target", "the beam's aim point; absent: the slot's sub-satellite point (the paper's references). "
                       "Given: the controllers track the exact geometric reference toward it; it must see the "
                       "satellite"},
    {"service.target.lat_deg", "geodetic latitude"},
    {"service.target.lon_deg", "longitude"},
    {"service.beam", "the satellite's beam (ITU-R S.672)"},
    {"service.beam.peak_eirp_dBW", "peak EIRP"},
    {"service.beam.beamwidth_3dB_deg", "3-dB beamwidth θ3dB"},
    {"service.polarization", "the beam's polarization"},
    {"service.polarization.kind", "linear only"},
    {"service.polarization.angle_deg", "at the target, from the target's north projected on the wave front"},
    {"stations", "earth stations; each adds telemetry columns NAME_az_deg, _el_deg, _range_km, _loss_dB, _link"},
    {"stations[].name", "letters, digits and _, unique"},
    {"stations[].lat_deg", "WGS-84 geodetic latitude"},
    {"stations[].lon_deg", "longitude"},
    {"stations[].alt_m", "height above the ellipsoid"},
    {"stations[].antenna_diameter_m", "antenna diameter D (θ3dB = 70 λ/D)"},
    {"stations[].frequency_GHz", "the downlink frequency"},
    {"stations[].loss_limit_dB", "the link is kept while the pointing loss is at most this"},
    {"stations[].step_threshold_dB", "step tracking re-peaks when the loss exceeds this"},
    {"stations[].program_step_s", "program tracking's az/el table step"},
    {"stations[].tracking", "fixed: pointed once at the slot; step: re-peaked on the satellite; program: "
                            "follows the predicted ephemeris"},
    {"limits", "the operator limits' yellow and red levels, one table a limit (below)"},
    {"faults", "faults the instructor schedules in the truth (sim/faults.hpp); kinds below"},
    {"faults[].at", "when the fault starts"},
    {"faults[].duration", "how long it lasts (none: until the end of the run or a `fault clear`)"},
    {"faults[].kind", "the fault (below)"},
    {"faults[].axis", "earth_sensor_bias: the axis"},
    {"faults[].value_deg", "earth_sensor_bias: the bias; sensor_intrusion: the peak"},
    {"faults[].body", "sensor_intrusion: the body in the sensor's view"},
    {"faults[].factor", "earth_sensor_noise, wheel_torque_degradation, geomagnetic_disturbance: the factor"},
    {"faults[].delay_s", "uplink_delay: the extra delay"},
    {"faults[].rate_deg_s", "pivot_drift: the creep rate (non-zero)"},
};

bool IsLimitPath(std::string_view path) { return path.starts_with("limits."); }

Value TableValue(std::shared_ptr<Table> t) {
  Value v;
  v.kind = Value::Kind::kTable;
  v.table = std::move(t);
  return v;
}
Value StringValue(std::string s) {
  Value v;
  v.kind = Value::Kind::kString;
  v.string = std::move(s);
  return v;
}

// "stations[1].x" -> "stations[].x", as the record's paths.
std::string NormalPath(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[') {
      while (i + 1 < path.size() && path[i + 1] != ']') ++i;
    }
  }
  return out;
}

std::string Interval(double lo, double hi, bool lo_closed, bool hi_closed) {
  if (!std::isfinite(hi)) return (lo_closed ? ">= " : "> ") + scenario::FormatNumber(lo);
  return std::string(lo_closed ? "[" : "(") + scenario::FormatNumber(lo) + ", " + scenario::FormatNumber(hi) +
         (hi_closed ? "]" : ")");
}

// The model's range (sim/scenario_validation.hpp), checked after the reader's, narrows it:
// the page shows what the loader as a whole takes.
void Narrow(FieldRecord& f, const sim::ModelBound& b) {
  if (!b.hi_text.empty()) {
    const std::string bound = "[" + scenario::FormatNumber(b.lo) + ", " + b.hi_text + "]";
    if (f.range.find(bound) == std::string::npos) f.range += (f.range.empty() ? "" : " and ") + bound;
    f.numeric_range = false;
    return;
  }
  if (!f.numeric_range) {
    if (!f.range.empty()) return;  // bounds from other fields: shown as they are
    f.numeric_range = true;
    f.lo = b.lo;
    f.hi = b.hi;
    f.lo_closed = f.hi_closed = true;
  } else {
    if (b.lo > f.lo) {
      f.lo = b.lo;
      f.lo_closed = true;
    }
    if (b.hi < f.hi) {
      f.hi = b.hi;
      f.hi_closed = true;
    }
  }
  f.range = Interval(f.lo, f.hi, f.lo_closed, f.hi_closed);
}

// Reads root with a recording checker (the problems found do not matter), then the model's
// bounds of what was read.
void Walk(const Table& root, SchemaRecord& record, std::vector<sim::ModelBound>& bounds) {
  scenario::Sources sources;
  sources.files = {"FILE.lua"};
  scenario::Checker checker("FILE.lua", sources);
  checker.Record(&record);
  sim::Scenario s;
  try {
    scenario::ReadScenarioFields(checker, root, "FILE.lua", s);
  } catch (const std::exception&) {  // a message file that cannot be read, ...: what was read is recorded
  }
  (void)sim::CheckScenarioBounds(s, &bounds);
}

SchemaRecord WalkAll() {
  SchemaRecord record;
  std::vector<sim::ModelBound> bounds;
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(scenario::ShippedScenariosDir(), ec)) {
    if (entry.path().extension() == ".lua") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  // The default first: its order of reading is the order of the page.
  std::stable_partition(files.begin(), files.end(), [](const fs::path& p) { return p.stem() == "koreasat_i2"; });
  std::shared_ptr<Table> base;
  for (const fs::path& f : files) {
    try {
      scenario::Sources sources;
      const Value merged =
          scenario::LoadMerged(util::ReadInputFile(f.string(), util::input::kScenario), f.string(), f.parent_path(), sources);
      if (merged.kind != Value::Kind::kTable) continue;
      Walk(*merged.table, record, bounds);
      if (base == nullptr) base = std::make_shared<Table>(*merged.table);
    } catch (const std::exception&) {  // a scenario that does not load documents nothing
    }
  }
  if (base == nullptr) base = std::make_shared<Table>();
  // A fault of every kind and a station of every tracking mode over the default.
  auto faults = std::make_shared<Table>();
  for (const sim::FaultKindInfo& k : sim::FaultKinds()) {
    auto item = std::make_shared<Table>();
    item->fields["kind"] = StringValue(std::string(k.name));
    faults->items.push_back(TableValue(item));
  }
  auto stations = std::make_shared<Table>();
  for (const char* mode : {"fixed", "step", "program"}) {
    auto item = std::make_shared<Table>();
    item->fields["tracking"] = StringValue(mode);
    stations->items.push_back(TableValue(item));
  }
  auto synthetic = std::make_shared<Table>(*base);
  synthetic->fields["faults"] = TableValue(faults);
  synthetic->fields["stations"] = TableValue(stations);
  // The optional tables whose fields are read only when they are given.
  auto service = std::make_shared<Table>();
  if (const auto it = base->fields.find("service"); it != base->fields.end() && it->second.table) *service = *it->second.table;
  service->fields["target"] = TableValue(std::make_shared<Table>());
  service->fields["polarization"] = TableValue(std::make_shared<Table>());
  synthetic->fields["service"] = TableValue(service);
  synthetic->fields["truth_orbit"] = TableValue(std::make_shared<Table>());
  Walk(*synthetic, record, bounds);
  Walk(Table{}, record, bounds);
  // Each field's model bound once (every walk and every station checks the same one).
  std::vector<std::string> narrowed;
  for (const sim::ModelBound& b : bounds) {
    const std::string path = NormalPath(b.path);
    if (std::find(narrowed.begin(), narrowed.end(), path) != narrowed.end()) continue;
    narrowed.push_back(path);
    for (FieldRecord& f : record.fields) {
      if (f.path == path) Narrow(f, b);
    }
  }
  return record;
}

const std::vector<ScenarioFieldDoc>& Docs() {
  static const std::vector<ScenarioFieldDoc> docs = [] {
    std::vector<ScenarioFieldDoc> out;
    for (const FieldRecord& f : WalkAll().fields) {
      ScenarioFieldDoc d;
      d.path = f.path;
      d.type = f.type;
      d.unit = f.unit;
      d.fallback = f.fallback;
      d.range = f.range;
      d.required = f.required;
      d.numeric_range = f.numeric_range;
      d.lo = f.lo;
      d.hi = f.hi;
      d.lo_closed = f.lo_closed;
      d.hi_closed = f.hi_closed;
      for (const Meaning& m : kMeanings) {
        if (f.path == m.path) d.meaning = m.text;
      }
      out.push_back(std::move(d));
    }
    return out;
  }();
  return docs;
}

std::string TypeText(const ScenarioFieldDoc& d) {
  std::string type = d.type;
  if (!d.unit.empty() && d.unit != "dimensionless" && d.unit != "a string") type += type.empty() ? d.unit : ", " + d.unit;
  return type;
}

std::string DefaultText(const ScenarioFieldDoc& d, bool markdown) {
  if (d.required) return "required";
  if (d.fallback.empty()) return "optional";
  return markdown ? d.fallback : "default " + d.fallback;
}

}  // namespace

std::vector<ScenarioFieldDoc> ScenarioFieldDocs() { return Docs(); }

std::vector<std::string> StaleScenarioMeanings() {
  std::vector<std::string> out;
  for (const Meaning& m : kMeanings) {
    const bool read = std::any_of(Docs().begin(), Docs().end(), [&](const ScenarioFieldDoc& d) { return d.path == m.path; });
    if (!read) out.emplace_back(m.path);
  }
  return out;
}

std::vector<std::string> UndocumentedScenarioFields() {
  std::vector<std::string> out;
  for (const ScenarioFieldDoc& d : Docs()) {
    if (d.meaning.empty() && !IsLimitPath(d.path)) out.push_back(d.path);
  }
  return out;
}

std::string ScenarioSchemaReference(bool markdown) {
  util::DocWriter w(markdown);
  w.Heading(1, "Scenario fields");
  w.Paragraph("Generated by `tiltops help scenario" + std::string(markdown ? " --markdown" : "") +
              "` from the schema code (scripting/scenario_schema*.cpp): the type, unit, default and range "
              "of each field are the ones the loader reads and checks. How a scenario file is written "
              "(units in the names, durations, `extends`, the sandbox): procedures/scenarios/README.md.");
  w.Paragraph("Unknown fields are errors (with a suggestion for a likely typo); every problem of a file is "
              "reported, one line each. After the fields, the ranges the model is valid in are checked "
              "(sim/scenario_validation.hpp: a geosynchronous-class orbit, bounded periods).");
  // One section a top-level table, in the order first read (the top level's own fields first).
  const auto section_of = [](const ScenarioFieldDoc& d) {
    const std::string top = d.path.substr(0, d.path.find_first_of(".["));
    const bool nested = top.size() < d.path.size() || d.type == "table" || d.type == "list of tables";
    return nested ? top : std::string();
  };
  std::vector<std::string> sections = {""};
  for (const ScenarioFieldDoc& d : Docs()) {
    if (std::find(sections.begin(), sections.end(), section_of(d)) == sections.end()) sections.push_back(section_of(d));
  }
  for (const std::string& sec : sections) {
    if (sec == "limits") continue;  // the limit table's, below
    std::vector<std::vector<std::string>> rows;
    for (const ScenarioFieldDoc& d : Docs()) {
      if (section_of(d) != sec) continue;
      rows.push_back({d.path, TypeText(d), DefaultText(d, markdown), d.range, d.meaning});
    }
    if (rows.empty()) continue;
    w.Heading(2, sec.empty() ? std::string("The top level") : "`" + sec + "`");
    w.Table({"field", "type, unit", "default", "range", "meaning"}, rows);
  }
  w.Heading(2, "`limits`");
  w.Paragraph("`limits = { NAME = { yellow = V, red = V } }`: the level of one operator limit, in its unit; a "
              "level left out keeps its default, `false` or `\"off\"` switches it off. The operator changes "
              "them live with `limit NAME yellow|red VALUE|off`.");
  // The defaults follow the scenario (its tolerances, the pivot's travel, ...): those of the
  // default scenario, as control::Limits computes them.
  std::optional<control::Limits> defaults;
  try {
    defaults.emplace(LoadScenarioFile(DefaultScenarioPath()));
  } catch (const std::exception&) {
  }
  std::vector<std::vector<std::string>> limits;
  for (std::size_t i = 0; i < control::LimitDefinitions().size(); ++i) {
    const control::LimitDef& l = control::LimitDefinitions()[i];
    std::string levels;
    if (defaults) {
      const control::LimitValues& v = defaults->at(static_cast<control::LimitId>(i));
      const auto level = [](double x) { return std::isnan(x) ? std::string("off") : scenario::FormatNumber(x); };
      levels = level(v.yellow) + " / " + level(v.red);
    }
    limits.push_back({std::string(l.name), std::string(l.alarm_key), std::string(l.unit), l.below ? "below" : "above",
                      levels, std::string(l.what)});
  }
  w.Table({"limit", "alarm key", "unit", "alarm when", "yellow / red on koreasat_i2", "value"}, limits);
  w.Heading(2, "Fault kinds (`faults[].kind`)");
  for (const sim::FaultKindInfo& k : sim::FaultKinds()) w.Entry(std::string(k.name), std::string(k.help));
  return w.str();
}

}  // namespace tiltops::scripting
