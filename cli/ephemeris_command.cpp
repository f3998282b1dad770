// `tiltops ephemeris --scenario S [--station NAME] --days 7 --step 10m --out F.csv`
//   csv: t_s, utc, sat_lat_deg, sat_lon_deg (geocentric), sat_radius_km [, az_deg, el_deg, range_km]
//   i11: the IESS-412 parameters fitted over the window, the epoch + 170 h check position and
//        the worst residual of the fit (service/iess412.hpp).
//   oem: a CCSDS OEM (502.0-B-2 KVN, sim/oem.hpp) of the two-body orbit over the window,
//        EME2000 km and km/s every step; a scenario reads it back with orbit = { oem = F }.
#include "cli/ephemeris_command.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "service/iess412.hpp"
#include "persistence/recorder.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/earth.hpp"
#include "sim/ephemeris.hpp"
#include "sim/oem.hpp"
#include "sim/units.hpp"
#include "util/names.hpp"
#include "util/number.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::cli {
namespace {

constexpr double kMaxDays = 3650.0;  // the time grammar's longest duration

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr && f != stdout) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File OpenOut(const std::string& path) {
  if (path.empty() || path == "-") return File(stdout);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::invalid_argument("ephemeris: cannot write " + path + ": " + std::strerror(errno));
  return File(f);
}

void Put(std::FILE* f, const std::string& text, const std::string& path) {
  if (std::fputs(text.c_str(), f) < 0) throw std::runtime_error("ephemeris: write to " + path + " failed");
}

std::string Fixed(double v, int decimals) {
  std::string s;
  persistence::AppendFixed(s, v, decimals);
  return s;
}

}  // namespace

int RunEphemerisCommand(int argc, char** argv) {
  CLI::App app{"Satellite ephemeris over the rotating Earth (IAU 2006/2000A, UT1 = UTC + DUT1): a program-track "
               "table, or the IESS-412 11-parameter set fitted to it.",
               "tiltops ephemeris"};
  std::string scenario_name, station_name, step_text = "10m", out, format = "csv", start_text = "0", days_text = "7";
  app.add_option("--scenario", scenario_name, "scenario file or name (default: the default scenario)");
  app.add_option("--station", station_name, "a station of the scenario's `stations`: adds az_deg, el_deg, range_km");
  app.add_option("--days", days_text, "window length in days, (0, 3650]")->capture_default_str();
  app.add_option("--step", step_text, "table step, a duration from 1 s to 30 d (600, 10m, 1h)")->capture_default_str();
  app.add_option("--start", start_text, "window start after the scenario epoch, a duration (at most 3650 d)")->capture_default_str();
  app.add_option("--format", format, "csv (the table), i11 (the IESS-412 11-parameter set) or oem (a CCSDS OEM of the orbit)")
      ->check(CLI::IsMember({"csv", "i11", "oem"}))
      ->capture_default_str();
  app.add_option("--out", out, "output file (default: standard output)");
  try {
    app.parse(argc - 1, argv + 1);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  // Every number bounded, and the size of the table, before the scenario is even read.
  const double days = util::ParseNumber(days_text, {"--days", "d", 0.0, kMaxDays, "ephemeris", /*min_open=*/true});
  const double step = util::ParseDuration(step_text, {"--step", "s", 1.0, 30.0 * 86400.0, "ephemeris"});
  const double start = util::ParseDuration(start_text, {"--start", "s", 0.0, util::kMaxDuration_s, "ephemeris"});
  const double span = days * 86400.0;
  util::CheckRowCount(span, step, fmt::format("--days {} at --step {} s", days, step), "ephemeris");
  const std::string path = scripting::ResolveScenarioPath(scenario_name.empty() ? scripting::DefaultScenarioPath() : scenario_name);
  const sim::Scenario sc = scripting::LoadScenarioFile(path);
  const sim::StationParams* station = nullptr;
  for (const sim::StationParams& st : sc.service.stations) {
    if (st.name == station_name) station = &st;
  }
  if (!station_name.empty() && station == nullptr) {
    std::string known;
    for (const sim::StationParams& st : sc.service.stations) known += (known.empty() ? "" : ", ") + st.name;
    throw std::invalid_argument("ephemeris: --station " + station_name + " is not in scenario " + path +
                                " (stations: " + (known.empty() ? "none" : known) + ")");
  }
  if (!out.empty() && out != "-") util::CheckOutputFile(out, "ephemeris: --out", {{"scenario", path}});  // issue 26
  File f = OpenOut(out);
  const std::string shown = out.empty() ? "standard output" : out;

  if (format == "oem") {
    if (station != nullptr) throw std::invalid_argument("ephemeris: --station has no meaning with --format oem");
    sim::OemMetadata meta;
    meta.object_name = sc.name;
    Put(f.get(), sim::WriteOem(meta, sim::TwoBodyEphemeris(sc.orbit, span, step, start)), shown);
  } else if (format == "i11") {
    const service::Iess412Fit fit = service::FitIess412(sc.orbit, start, span, step);
    const service::Iess412Elements& e = fit.elements;
    const double t170 = e.epoch_unix_s + 170.0 * 3600.0;
    const service::Iess412Position p = service::EvaluateIess412(e, t170);
    std::string s = "# IESS-412 11-parameter ephemeris of " + sc.name + ", least-squares fit to the two-body orbit\n";
    s += "# over " + Fixed(days, 3) + " d from the epoch below, " + std::to_string(fit.samples) + " samples every " +
         Fixed(step, 0) + " s (ITRS, IAU 2006/2000A; geocentric latitude)\n";
    s += "EPOCH  " + sim::FormatIsoUtc(e.epoch_unix_s) + "\n";
    const auto row = [&s](const char* name, double v, const char* unit) {
      s += fmt::format("{:<6} {:+.8e}  {}\n", name, v, unit);
    };
    row("LM0", e.LM0, "deg E");
    row("LM1", e.LM1, "deg/day");
    row("LM2", e.LM2, "deg/day^2");
    row("LONC", e.LONC, "deg");
    row("LONC1", e.LONC1, "deg/day");
    row("LONS", e.LONS, "deg");
    row("LONS1", e.LONS1, "deg/day");
    row("LATC", e.LATC, "deg");
    row("LATC1", e.LATC1, "deg/day");
    row("LATS", e.LATS, "deg");
    row("LATS1", e.LATS1, "deg/day");
    s += "EPOCH+170H  " + sim::FormatIsoUtc(t170) + "  lon " + Fixed(std::remainder(p.lon_deg, 360.0), 4) +
         " deg E  lat " + Fixed(p.lat_deg, 4) + " deg N\n";
    s += "WORST_RESIDUAL  lon " + Fixed(fit.worst_lon_residual_deg, 6) + " deg  lat " +
         Fixed(fit.worst_lat_residual_deg, 6) + " deg\n";
    Put(f.get(), s, shown);
  } else {
    const sim::Ephemeris eph(sc.orbit);
    Put(f.get(), station ? "t_s,utc,sat_lat_deg,sat_lon_deg,sat_radius_km,az_deg,el_deg,range_km\n"
                         : "t_s,utc,sat_lat_deg,sat_lon_deg,sat_radius_km\n",
        shown);
    const long n = static_cast<long>(std::floor(span / step + 1e-9));
    std::string line;
    for (long k = 0; k <= n; ++k) {
      const double t = start + static_cast<double>(k) * step;
      const sim::SubSatellitePoint p = eph.SubSatelliteAt(t);
      line = Fixed(t, 3) + ',' + sim::FormatIsoUtc(eph.unix_at(t)) + ',' + Fixed(deg(p.lat_rad), 6) + ',' +
             Fixed(deg(p.lon_rad), 6) + ',' + Fixed(p.radius_m / 1e3, 4);
      if (station != nullptr) {
        const sim::AzElRange look = sim::LookAngles(station->lat_rad, station->lon_rad, station->alt_m, eph.EcefAt(t));
        line += ',' + Fixed(deg(look.az_rad), 6) + ',' + Fixed(deg(look.el_rad), 6) + ',' + Fixed(look.range_m / 1e3, 4);
      }
      line += '\n';
      Put(f.get(), line, shown);
    }
  }
  if (std::fflush(f.get()) != 0) throw std::runtime_error("ephemeris: write to " + shown + " failed");
  return 0;
}

}  // namespace tiltops::cli
