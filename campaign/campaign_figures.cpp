// The campaign report's figures: data files and one gnuplot script in DIR/figures/.
//   sweep:        <metric>.png, the metric against the swept parameter with the most numeric
//                 values, one curve per combination of the others
//   cases:        cases_<metric>.png, one bar per run when no parameter is numeric in all
//   monte_carlo:  hist_<metric>.png, a histogram per numeric metric (√n bins, at most 30)
//   bands:        band_<column>.png, the 5/50/95 % percentiles across runs over time of a
//                 telemetry.csv column (every run shares the telemetry time grid)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "campaign/campaign_report.hpp"
#include "campaign/campaign_runner.hpp"
#include "util/gnuplot.hpp"
#include "util/input_file.hpp"

namespace tiltops::campaign {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr std::size_t kMaxBandSamples = 1500;

std::string FileName(const std::string& s) {
  std::string out;
  for (char ch : s) out += std::isalnum(static_cast<unsigned char>(ch)) != 0 ? ch : '_';
  return out;
}

// Titles and labels (any text) and file names, by gnuplot's rules (util/gnuplot.hpp).
std::string GpString(const std::string& s) { return util::GnuplotString(s); }
std::string GpPath(const std::string& s) { return util::GnuplotPath(s, "campaign figures: file name"); }

// A string column of a data file: "..." with no quote or control character inside (a
// newline would start a row of its own).
std::string DataLabel(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? '\'' : (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f ? '?' : ch);
  return out + "\"";
}

std::string Num(double v) {
  return std::isfinite(v) ? fmt::format("{:.10g}", v) : "NaN";  // gnuplot's NaN, never "inf" (a name)
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string Label(const Json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// The column of a telemetry.csv, decimated by `stride` rows (t_s and the column).
bool ReadColumn(const std::string& path, const std::string& column, std::size_t stride, std::vector<double>& t,
                std::vector<double>& v) {
  if (std::filesystem::exists(path)) util::CheckInputFile(path, util::input::kTelemetry.what, util::input::kTelemetry.max_bytes);  // issue 26
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return false;
  std::size_t col = std::string::npos, k = 0;
  std::stringstream head(line);
  for (std::string name; std::getline(head, name, ','); ++k) {
    if (name == column) col = k;
  }
  if (col == std::string::npos) return false;
  for (std::size_t row = 0; std::getline(in, line); ++row) {
    if (row % stride != 0) continue;
    std::size_t start = 0;
    for (std::size_t c = 0; c < col && start != std::string::npos; ++c) start = line.find(',', start) + 1;
    if (start == std::string::npos || start == 0) continue;
    t.push_back(std::strtod(line.c_str(), nullptr));
    v.push_back(std::strtod(line.c_str() + start, nullptr));
  }
  return true;
}

std::size_t CountLines(const std::string& path) {
  if (std::filesystem::exists(path)) util::CheckInputFile(path, util::input::kTelemetry.what, util::input::kTelemetry.max_bytes);  // issue 26
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n > 0 ? n - 1 : 0;
}

}  // namespace

std::vector<std::string> WriteCampaignFigures(const FigureInput& in, std::vector<std::string>& warnings) {
  const std::string fig = in.dir + "/figures";
  std::error_code ec;
  fs::create_directories(fig, ec);
  if (ec) throw std::runtime_error("cannot create " + fig + ": " + ec.message());
  const std::vector<std::string> params = in.manifest.at("parameters").get<std::vector<std::string>>();
  const std::vector<std::string> metrics = in.manifest.at("metrics").get<std::vector<std::string>>();
  std::vector<std::string> pngs;
  std::string gp = "# tiltops campaign figures; rerun with: gnuplot " + util::GnuplotComment(fig) + "/report.gp\n"
                   "cd " + util::GnuplotPath(fig, "campaign figures: folder") + "\n"
                   "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) { set terminal pngcairo size 1000,700 noenhanced } "
                   "else { set terminal png size 1000,700 noenhanced }\nset grid\nset key below\n";
  const auto numeric_metric = [&](const std::string& k) {
    bool any = false;
    for (const Json& row : in.rows) {
      const Json& v = row["metrics"][k];
      if (v.is_number()) any = true;
      if (!v.is_null() && !v.is_number()) return false;
    }
    return any;
  };

  bool by_parameter = false;  // a sweep drawn against a numeric parameter
  if (in.manifest.at("kind") == "sweep" && !params.empty()) {
    // x: the numeric parameter with the most distinct values; the others make the curves.
    std::string x;
    std::size_t most = 0;
    for (const std::string& p : params) {
      std::vector<double> vals;
      bool numeric = true;
      for (const Json& row : in.rows) {
        const Json v = row["params"].value(p, Json());  // a case may not set p
        if (!v.is_number()) numeric = false;
        else vals.push_back(v.get<double>());
      }
      std::sort(vals.begin(), vals.end());
      vals.erase(std::unique(vals.begin(), vals.end()), vals.end());
      if (numeric && vals.size() > most) {
        most = vals.size();
        x = p;
      }
    }
    if (!x.empty()) {
      by_parameter = true;
      std::map<std::string, std::vector<const Json*>> groups;
      for (const Json& row : in.rows) {
        std::string key;
        for (const std::string& p : params) {
          if (p != x) key += (key.empty() ? "" : ", ") + p + " = " + Label(row["params"].value(p, Json()));
        }
        groups[key].push_back(&row);
      }
      for (const std::string& k : metrics) {
        if (!numeric_metric(k)) continue;
        std::string dat, plot;
        int block = 0;
        for (auto& [label, members] : groups) {
          std::sort(members.begin(), members.end(),
                    [&](const Json* a, const Json* b) { return (*a)["params"][x].get<double>() < (*b)["params"][x].get<double>(); });
          dat += "# " + util::GnuplotComment(label) + "\n";
          for (const Json* r : members) {
            const Json& v = (*r)["metrics"][k];
            dat += Num((*r)["params"][x].get<double>()) + " " + (v.is_number() ? Num(v.get<double>()) : "NaN") + "\n";
          }
          dat += "\n\n";
          plot += std::string(block == 0 ? "plot " : ", ") + GpPath(FileName(k) + ".dat") + " index " +
                  std::to_string(block) + " using 1:2 with linespoints pointtype 7 title " +
                  GpString(label.empty() ? k : label);
          ++block;
        }
        WriteFile(fig + "/" + FileName(k) + ".dat", dat);
        gp += "\nset output " + GpPath(FileName(k) + ".png") + "\nset title " + GpString(k + " against " + x) +
              "\nset xlabel " + GpString(x) + "\nset ylabel " + GpString(k) + "\n" + plot + "\n";
        pngs.push_back(fig + "/" + FileName(k) + ".png");
      }
    }
  }

  if (in.manifest.at("kind") == "sweep" && !by_parameter) {
    // Cases with no parameter numeric in every run (strategies): one bar per run, labelled
    // with its parameters.
    for (const std::string& k : metrics) {
      if (!numeric_metric(k)) continue;
      std::string dat = "# run, " + util::GnuplotComment(k) + ", label\n";
      for (std::size_t i = 0; i < in.rows.size(); ++i) {
        const Json& row = in.rows[i];
        std::string label;
        for (const std::string& p : params) {
          const Json v = row["params"].value(p, Json());  // (a const lookup of a missing key is undefined)
          if (v.is_null()) continue;  // not set by this case
          label += (label.empty() ? "" : " ") + p.substr(p.rfind('.') + 1) + "=" + (v.is_number() ? Num(v.get<double>()) : Label(v));
        }
        const Json& v = row["metrics"][k];
        dat += std::to_string(i) + " " + (v.is_number() ? Num(v.get<double>()) : "NaN") + " " + DataLabel(label) + "\n";
      }
      const std::string name = "cases_" + FileName(k);
      WriteFile(fig + "/" + name + ".dat", dat);
      gp += "\nset output " + GpPath(name + ".png") + "\nset title " + GpString(k + " by run") +
            "\nset xlabel ''\nset ylabel " + GpString(k) + "\nset xtics rotate by -20\nset bmargin 8\nset style fill solid 0.5\n"
            "set boxwidth 0.7\nplot " + GpPath(name + ".dat") + " using 1:2:xticlabels(3) with boxes notitle\n"
            "set style fill empty\nset xtics norotate\nset bmargin\n";
      pngs.push_back(fig + "/" + name + ".png");
    }
  }

  if (in.manifest.at("kind") == "monte_carlo") {
    for (const std::string& k : metrics) {
      if (!numeric_metric(k)) continue;
      std::vector<double> v;
      for (const Json& row : in.rows) {
        if (row["metrics"][k].is_number()) v.push_back(row["metrics"][k].get<double>());
      }
      const auto [lo_it, hi_it] = std::minmax_element(v.begin(), v.end());
      const double lo = *lo_it, hi = *hi_it;
      const std::size_t bins = std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(v.size())))), 1, 30);
      const double w = hi > lo ? (hi - lo) / static_cast<double>(bins) : 1.0;
      std::vector<int> count(bins, 0);
      for (double x : v) ++count[std::min(bins - 1, static_cast<std::size_t>((x - lo) / w))];
      std::string dat = "# bin centre, runs\n";
      for (std::size_t b = 0; b < bins; ++b) dat += Num(lo + (static_cast<double>(b) + 0.5) * w) + " " + std::to_string(count[b]) + "\n";
      WriteFile(fig + "/hist_" + FileName(k) + ".dat", dat);
      gp += "\nset output " + GpPath("hist_" + FileName(k) + ".png") + "\nset title " +
            GpString(k + ": " + std::to_string(v.size()) + " runs") + "\nset xlabel " + GpString(k) +
            "\nset ylabel 'runs'\nset style fill solid 0.5\nset boxwidth " + Num(0.9 * w) + "\nplot " +
            GpPath("hist_" + FileName(k) + ".dat") + " using 1:2 with boxes notitle\nset style fill empty\n";
      pngs.push_back(fig + "/hist_" + FileName(k) + ".png");
    }
  }

  for (const Json& b : in.manifest.at("bands")) {
    const std::string column = b.get<std::string>();
    std::vector<std::vector<double>> series;
    std::vector<double> t_ref;
    std::size_t stride = 0;
    for (const Json& row : in.rows) {
      if (row["state"] != "done") continue;
      const std::string path = RunDir(in.dir, row["id"].get<std::string>()) + "/telemetry.csv";
      if (stride == 0) stride = std::max<std::size_t>(1, CountLines(path) / kMaxBandSamples + 1);
      std::vector<double> t, v;
      if (!ReadColumn(path, column, stride, t, v)) {
        warnings.push_back("bands: " + path + " has no column " + column);
        break;
      }
      if (t_ref.empty()) t_ref = t;
      series.push_back(std::move(v));
    }
    if (series.empty()) continue;
    std::string dat = "# t_h p5 p50 p95 of " + util::GnuplotComment(column) + " across " + std::to_string(series.size()) + " runs\n";
    for (std::size_t i = 0; i < t_ref.size(); ++i) {
      std::vector<double> at;
      for (const auto& s : series) {
        if (i < s.size()) at.push_back(s[i]);
      }
      std::sort(at.begin(), at.end());
      dat += Num(t_ref[i] / 3600.0) + " " + Num(Percentile(at, 0.05)) + " " + Num(Percentile(at, 0.5)) + " " +
             Num(Percentile(at, 0.95)) + "\n";
    }
    const std::string name = "band_" + FileName(column);
    WriteFile(fig + "/" + name + ".dat", dat);
    gp += "\nset output " + GpPath(name + ".png") + "\nset title " +
          GpString(column + ": 5-95 % band and median over " + std::to_string(series.size()) + " runs") +
          "\nset xlabel 'time (h)'\nset ylabel " + GpString(column) + "\nset style fill transparent solid 0.3\nplot " +
          GpPath(name + ".dat") + " using 1:2:4 with filledcurves title '5-95 %', '' using 1:3 with lines linewidth 2 title 'median'\nset style fill empty\n";
    pngs.push_back(fig + "/" + name + ".png");
  }

  const std::string script = fig + "/report.gp";
  WriteFile(script, gp);
  if (pngs.empty()) return {script};
  const util::ChildResult r = util::RunGnuplot(script);  // no shell: the folder's name is never a command
  if (!r.started) {
    warnings.push_back("cannot start gnuplot (" + r.output + "); the script is " + script);
    return {script};
  }
  if (r.exit_code != 0) {
    warnings.push_back("gnuplot failed on " + script + (r.output.empty() ? "" : ":\n" + r.output));
    return {script};
  }
  pngs.insert(pngs.begin(), script);
  return pngs;
}

}  // namespace tiltops::campaign
