// Service figures for `tiltops plot` (see plot/service_plot.hpp).
#include "plot/service_plot.hpp"

#include "util/input_file.hpp"

#include <cstdlib>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "util/gnuplot.hpp"

namespace tiltops::plot {
namespace {

// Names and titles by util/gnuplot.hpp's rules; file names as single-quoted literals.
std::string Quoted(const std::string& s) { return util::GnuplotString(s); }
std::string QuotedPath(const std::string& s) { return util::GnuplotPath(s, "plot: file name"); }

}  // namespace

ServicePlots BuildServicePlots(const std::string& dir, const std::string& telemetry_csv) {
  ServicePlots out;
  util::CheckInputFile(telemetry_csv, util::input::kTelemetry.what, util::input::kTelemetry.max_bytes);  // issue 26
  std::ifstream in(telemetry_csv);
  std::string header;
  if (!in || !std::getline(in, header)) return out;
  std::map<std::string, int> col;
  std::vector<std::string> names;
  {
    std::istringstream h(header);
    int k = 0;
    for (std::string name; std::getline(h, name, ',');) {
      if (!name.empty() && name.back() == '\r') name.pop_back();
      col[name] = ++k;
      names.push_back(name);
    }
  }
  if (!col.count("t_s") || !col.count("eirp_loss_dB") || !col.count("beam_lat_deg")) {
    return out;  // a run folder without service columns (made before issue 14): no service figures
  }
  long rows = 0;
  std::string last_line;
  for (std::string line; std::getline(in, line);) {
    ++rows;
    last_line.swap(line);
  }
  const double last_t = std::atof(last_line.c_str());  // t_s is the first column
  const long every = std::max(1L, rows / 4000);
  const auto c = [&col](const std::string& name) { return "$" + std::to_string(col.at(name)); };
  const auto png = [&](const std::string& file) {
    out.files.push_back(dir + "/" + file);
    return "set output " + QuotedPath(dir + "/" + file) + "\n";
  };
  std::ostringstream s;
  s << "\n# ---- service figures (issue 14, console/service_plot.cpp)\n"
    << "reset\nset datafile separator ','\nset grid lc rgb '#d9d9d9'\n"
    << "svc = " << QuotedPath(telemetry_csv) << "\n";
  // The trace is drawn about the target from summary.json (else about the mean beam centre).
  double target_lat = NAN, target_lon = NAN, from_s = 0.0;
  if (std::error_code ec; std::filesystem::exists(dir + "/summary.json", ec)) {
    std::istringstream sj(util::ReadInputFile(dir + "/summary.json", util::input::kRunRecord));  // issue 26
    const nlohmann::json j = nlohmann::json::parse(sj, nullptr, false);
    // A finite number at service.<path>, else the fallback: a summary.json of another shape
    // (or hand-edited) draws about the mean, it never throws a JSON library error.
    const auto number = [&j](std::initializer_list<const char*> path, double fallback) {
      const nlohmann::json* v = &j;
      for (const char* k : path) {
        if (!v->is_object() || !v->contains(k)) return fallback;
        v = &(*v)[k];
      }
      return v->is_number() && std::isfinite(v->get<double>()) ? v->get<double>() : fallback;
    };
    target_lat = number({"service", "target", "lat_deg"}, NAN);
    target_lon = number({"service", "target", "lon_deg"}, NAN);
    from_s = std::max(0.0, number({"service", "window_start_s"}, 0.0));  // after settling: no acquisition transient
  }
  // A run that ends before, or just after, it settles: the whole run, never an empty trace.
  if (from_s > 0.0 && last_t - from_s < 0.25 * last_t) from_s = 0.0;
  s << "stats svc every " << every << "::1 using " << c("beam_lon_deg").substr(1) << ":" << c("beam_lat_deg").substr(1)
    << " nooutput prefix 'B'\n";
  if (std::isfinite(target_lat) && std::isfinite(target_lon)) {
    s << "B_mean_x = " << target_lon << "\nB_mean_y = " << target_lat << "  # the target (summary.json)\n";
  } else {
    out.warnings.push_back("no summary.json service target: beam trace drawn about its mean");
  }
  s << png("service_beam_trace.png")
    << "set title 'Beam centre ground trace (truth) from t = " << from_s / 86400.0 << " d, km from the target'\n"
    << "set xlabel 'east (km)'\nset ylabel 'north (km)'\nT0 = " << from_s << "\n"
    << "R = 6371.0088 * pi / 180\n"
    << "plot svc every " << every << "::1 using ((" << c("t_s") << " < T0) ? NaN : ((" << c("beam_lon_deg")
    << ") - B_mean_x) * R * cos(B_mean_y * pi / 180)):((("
    << c("beam_lat_deg") << ") - B_mean_y) * R) with lines lc rgb '#1f77b4' title 'beam centre'\n"
    << "set output\nunset title\n";
  s << png("service_eirp_pol.png")
    << "set multiplot layout 2,1 title 'Service at the target'\n"
    << "set xlabel 'time (days)'\nset ylabel 'EIRP loss (dB)'\nset title 'EIRP loss at the target'\n"
    << "plot svc every " << every << "::1 using (" << c("t_s") << "/86400):" << c("eirp_loss_dB").substr(1)
    << " with lines lc rgb '#1f77b4' title 'truth', '' every " << every << "::1 using (" << c("t_s") << "/86400):"
    << c("eirp_loss_est_dB").substr(1) << " with lines lc rgb '#ff7f0e' title 'estimate'\n"
    << "set ylabel 'polarization error (deg)'\nset title 'polarization error at the target'\n"
    << "plot svc every " << every << "::1 using (" << c("t_s") << "/86400):" << c("pol_error_deg").substr(1)
    << " with lines lc rgb '#1f77b4' title 'truth', '' every " << every << "::1 using (" << c("t_s") << "/86400):"
    << c("pol_error_est_deg").substr(1) << " with lines lc rgb '#ff7f0e' title 'estimate'\n"
    << "unset multiplot\nset output\n";
  std::vector<std::string> stations;
  for (const std::string& n : names) {
    const std::string suffix = "_az_deg";
    if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0) {
      stations.push_back(n.substr(0, n.size() - suffix.size()));
    }
  }
  if (!stations.empty()) {
    s << png("service_stations.png") << "set multiplot layout 2,1 title 'Earth stations'\n"
      << "set xlabel 'azimuth (deg)'\nset ylabel 'elevation (deg)'\nset title 'satellite seen from each station'\nplot ";
    for (size_t i = 0; i < stations.size(); ++i) {
      s << (i ? ", " : "") << "svc every " << every << "::1 using " << c(stations[i] + "_az_deg").substr(1) << ":"
        << c(stations[i] + "_el_deg").substr(1) << " with lines title " << Quoted(stations[i]);
    }
    s << "\nset xlabel 'time (days)'\nset ylabel 'pointing loss (dB)'\nset title 'antenna pointing loss in its tracking mode'\nplot ";
    for (size_t i = 0; i < stations.size(); ++i) {
      s << (i ? ", " : "") << "svc every " << every << "::1 using (" << c("t_s") << "/86400):"
        << c(stations[i] + "_loss_dB").substr(1) << " with lines title " << Quoted(stations[i]);
    }
    s << "\nunset multiplot\nset output\n";
  }
  out.script = s.str();
  return out;
}

}  // namespace tiltops::plot
