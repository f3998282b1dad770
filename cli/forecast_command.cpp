// `tiltops forecast --scenario S --years 10 --out F.csv [--plot F.png] [--equator date|j2000]`
#include "cli/forecast_command.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "control/forecast.hpp"
#include "scripting/scenario_loader.hpp"
#include "sim/earth.hpp"
#include "sim/units.hpp"
#include "util/gnuplot.hpp"
#include "util/names.hpp"
#include "util/number.hpp"

namespace tiltops::cli {
namespace {

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw std::invalid_argument("forecast: cannot write " + path);
}

std::string PlotScript(const std::string& csv, const std::string& png, const std::string& title,
                       double limit_deg) {
  std::string s;
  s += "set datafile separator ','\n";
  s += "set terminal pngcairo size 1100,650\n";
  s += "set output " + util::GnuplotPath(png, "forecast --plot") + "\n";
  s += "set title " + util::GnuplotString(title) + " noenhanced\n";
  s += "set xlabel 'years from epoch'\nset ylabel 'deg'\nset grid\nset key center top\n";
  s += "plot " + util::GnuplotPath(csv, "forecast --out") +
       " using ($1/365.25):3 every ::1 with lines lw 2 title 'inclination i', '' using "
       "($1/365.25):5 every ::1 with lines lw 2 title 'pivot needed (max |gamma| of the day)', " +
       std::to_string(limit_deg) + " with lines dt 2 lw 2 title 'pivot travel'\n";
  return s;
}

}  // namespace

int RunForecastCommand(int argc, char** argv) {
  CLI::App app{"End of inclined-orbit life: the secular drift of the inclination vector (Sun, "
               "Moon, J2) day by day and the pivot excursion the daily plan needs against the "
               "pivot travel, rate and wheel range.",
               "tiltops forecast"};
  std::string scenario = scripting::DefaultScenarioPath();
  std::string years_text = "10", step_text = "1";
  std::string out = "forecast.csv", plot, equator = "date";
  bool no_plot = false;
  app.add_option("--scenario", scenario, "scenario name or file")->capture_default_str();
  app.add_option("--years", years_text, "how long to forecast (years, (0, 50])")->capture_default_str();
  app.add_option("--step", step_text, "output step (days, [0.01, 365])")->capture_default_str();
  app.add_option("--out", out, "CSV to write (one row per step)")->capture_default_str();
  app.add_option("--plot", plot, "PNG to draw with gnuplot (default: the CSV's name .png)");
  app.add_flag("--no-plot", no_plot, "write no plot");
  app.add_option("--equator", equator,
                 "equator the plan's inclination is taken in: date (mean of date) or j2000")
      ->check(CLI::IsMember({"date", "j2000"}))
      ->capture_default_str();
  try {
    app.parse(argc - 1, argv + 1);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    // The numbers and the table's size are checked before the scenario is read.
    control::ForecastOptions o;
    o.years = util::ParseNumber(years_text, {"--years", "years", 0.0, 50.0, "forecast", /*min_open=*/true});
    o.step_days = util::ParseNumber(step_text, {"--step", "d", 0.01, 365.0, "forecast"});
    util::CheckRowCount(o.years * 365.25, o.step_days, fmt::format("--years {} at --step {} d", o.years, o.step_days),
                        "forecast");
    if (!no_plot) {
      if (plot.empty()) {
        plot = out;
        const auto dot = plot.rfind('.');
        if (dot != std::string::npos && plot.find('/', dot) == std::string::npos) plot.resize(dot);
        plot += ".png";
      }
      // File names gnuplot cannot be given (a newline) are refused before anything is written.
      (void)util::GnuplotPath(out, "forecast --out");
      (void)util::GnuplotPath(plot, "forecast --plot");
    }
    const sim::Scenario sc = scripting::LoadScenarioFile(scripting::ResolveScenarioPath(scenario));
    util::CheckOutputFile(out, "forecast: --out", {{"scenario", sc.source_path}});  // issue 26
    o.of_date = equator == "date";
    const control::ForecastResult r = control::ComputeForecast(sc, o);
    WriteFile(out, control::ForecastCsv(r, sc));
    const control::ForecastDay& d0 = r.days.front();
    const control::ForecastDay& lo = r.days[r.min_index];
    std::printf("forecast %s: epoch %s, i = %.3f deg, node %.2f deg (%s), k = re/(a - re) = %.4f\n",
                sc.name.c_str(), sim::FormatIsoUtc(d0.t_unix_s).c_str(), d0.i_deg, d0.raan_deg,
                o.of_date ? "mean equator of date" : "J2000 equator", r.k);
    std::printf("  minimum inclination %.3f deg on %s (%.2f y)\n", lo.i_deg,
                sim::FormatIsoUtc(lo.t_unix_s).substr(0, 10).c_str(), lo.t_days / 365.25);
    std::printf("  slot %.2f deg E: triaxiality drift %+.5f deg/day^2, east-west dV %.2f m/s per year\n",
                r.slot_lon_deg, r.lon_accel_deg_day2, r.ew_dv_m_s_per_year);
    std::printf("  %s\n", r.verdict.c_str());
    std::printf("  csv: %s\n", out.c_str());
    if (!no_plot) {
      const std::string gp = plot + ".gp";
      for (const std::string& written : {plot, gp}) {  // issue 26: never the scenario nor the CSV
        util::CheckOutputFile(written, "forecast: --plot", {{"scenario", sc.source_path}, {"--out CSV", out}});
      }
      std::string title = sc.name + ": secular Sun, Moon and J2 drift";
      if (r.first_refusal >= 0) {
        const control::ForecastDay& f = r.days[static_cast<std::size_t>(r.first_refusal)];
        title += "; " + r.limit + " exhausted " + sim::FormatIsoUtc(f.t_unix_s).substr(0, 10) +
                 " at i = " + std::to_string(f.i_deg).substr(0, 5) + " deg";
      }
      WriteFile(gp, PlotScript(out, plot, title, deg(sc.spacecraft.pivot_max_rad)));
      const util::ChildResult g = util::RunGnuplot(gp);  // no shell between us and gnuplot
      if (!g.started || g.exit_code != 0) {
        std::fprintf(stderr, "forecast: gnuplot failed on %s (the CSV is written)%s%s\n", gp.c_str(),
                     g.output.empty() ? "" : ":\n", g.output.c_str());
        return 1;
      }
      std::printf("  plot: %s\n", plot.c_str());
    }
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "tiltops forecast: %s\n", e.what());
    return 2;
  }
}

}  // namespace tiltops::cli
