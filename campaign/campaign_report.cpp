// The campaign report: results.csv, summary.json, report.md (see campaign_report.hpp).
#include "campaign/campaign_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "campaign/campaign_json.hpp"
#include "campaign/campaign_runner.hpp"
#include "util/input_file.hpp"

namespace tiltops::campaign {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string Fmt(double v, int digits = 6) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{:.{}g}", v, digits);
}

// A CSV cell: numbers in round-trip form, strings quoted when needed.
std::string Cell(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_number()) return Fmt(v.get<double>(), 17);
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

// A table cell for report.md: numbers with 4 significant digits.
std::string Shown(const Json& v) {
  if (v.is_null()) return "–";
  if (v.is_number()) return Fmt(v.get<double>(), 4);
  return v.is_string() ? v.get<std::string>() : v.dump();
}

void Write(const std::string& path, const std::string& text, std::vector<std::string>& files) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
  files.push_back(path);
}

std::string MarkdownTable(const std::vector<std::string>& head, const std::vector<std::vector<std::string>>& rows) {
  std::string out = "|";
  for (const std::string& h : head) out += " " + h + " |";
  out += "\n|";
  for (std::size_t i = 0; i < head.size(); ++i) out += i == 0 ? " --- |" : " ---: |";
  out += "\n";
  for (const auto& r : rows) {
    out += "|";
    for (const std::string& c : r) out += " " + c + " |";
    out += "\n";
  }
  return out;
}

Json StatsJson(const Stats& s, int failures) {
  if (s.n == 0) return {{"n", 0}, {"failures", failures}};
  return {{"n", s.n},     {"mean", s.mean}, {"std", s.std}, {"min", s.min},          {"max", s.max},
          {"p5", s.p5},   {"p50", s.p50},   {"p95", s.p95}, {"failures", failures}};
}

bool Less(const Json& a, const Json& b) {
  if (a.is_number() && b.is_number()) return a.get<double>() < b.get<double>();
  return a.dump() < b.dump();
}

}  // namespace

double Percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Stats ComputeStats(std::vector<double> v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  s.min = v.front();
  s.max = v.back();
  s.p5 = Percentile(v, 0.05);
  s.p50 = Percentile(v, 0.50);
  s.p95 = Percentile(v, 0.95);
  return s;
}

std::optional<Json> JsonAtPath(const Json& doc, const std::string& path) {
  const Json* j = &doc;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!j->is_object() || !j->contains(key)) return std::nullopt;
    j = &(*j)[key];
    if (dot == std::string::npos) return *j;
    start = dot + 1;
  }
}

ReportFiles WriteCampaignReport(const std::string& dir_in, bool figures) {
  const std::string dir = CampaignDir(dir_in);
  const Json m = ReadManifest(dir);
  const std::vector<std::string> params = m.at("parameters").get<std::vector<std::string>>();
  const std::vector<std::string> metrics = m.at("metrics").get<std::vector<std::string>>();
  ReportFiles out;

  // One row per run.
  Json rows = Json::array();
  int done = 0, failed = 0, unreadable = 0, missing = 0;
  Json unreadable_runs = Json::array();
  double first_start = 0, last_end = 0, sum_wall = 0, sum_cpu = 0, sum_inside = 0, sum_sim_days = 0, sum_loop = 0;
  int timed = 0;
  for (const Json& r : m.at("runs")) {
    const std::string id = r.at("id").get<std::string>();
    CampaignRunState s = ReadRunState(dir, id);
    // A done run's summary.json, every field read through the one accessor: a file that is
    // missing, half-written or of the wrong shape makes the run unreadable, never a pass.
    std::optional<Json> summary;
    double inside_s = 0, loop_s = 0, duration_s = 0;
    if (s.state == "done") {
      const std::string path = RunDir(dir, id) + "/summary.json";
      try {
        Json j = ReadJsonObject(path);
        const JsonFields f(j, path);
        if (f.String("result") != s.result) {
          f.Fail("result", "\"" + s.result + "\" as run.json recorded", &j.at("result"));
        }
        duration_s = f.Number("duration_s", 0.0);
        if (f.Has("performance")) {
          const JsonFields perf = f.Object("performance");
          inside_s = perf.Number("wall_s", 0.0);
          for (const char* part : {"sim_s", "ekf_s", "control_s", "record_s", "procedure_s"}) loop_s += perf.Number(part, 0.0);
        }
        summary = std::move(j);
      } catch (const std::invalid_argument& e) {
        s.state = "unreadable";
        s.problem = e.what();
      }
    }
    if (s.state == "unreadable") s.result.clear();  // what it said is not known: not a pass
    Json row = {{"id", id}, {"seed", r.at("seed")}, {"state", s.state}, {"exit_code", s.exit_code},
                {"result", s.result}, {"params", r.at("params")}, {"metrics", Json::object()}};
    if (s.state == "done") {
      ++done;
    } else if (s.state == "missing") {
      ++missing;
    } else if (s.state == "unreadable") {
      ++unreadable;
      unreadable_runs.push_back({{"id", id}, {"problem", s.problem}});
    } else {
      ++failed;
    }
    for (const std::string& k : metrics) row["metrics"][k] = summary ? JsonAtPath(*summary, k).value_or(Json()) : Json();
    for (const auto& k : m.at("consistency")) {
      for (const char* part : {"error", "sigma"}) {
        const std::string p = k.at(part).get<std::string>();
        if (!row["metrics"].contains(p)) row["extra"][p] = summary ? JsonAtPath(*summary, p).value_or(Json()) : Json();
      }
    }
    if (summary && s.started_unix > 0) {
      first_start = timed == 0 ? s.started_unix : std::min(first_start, s.started_unix);
      last_end = std::max(last_end, s.ended_unix);
      sum_wall += s.wall_s;
      sum_cpu += s.cpu_s;
      sum_inside += inside_s;
      sum_loop += loop_s;
      sum_sim_days += duration_s / 86400.0;
      ++timed;
    }
    rows.push_back(std::move(row));
  }

  // results.csv
  std::string csv = "id,seed,state,exit_code";
  for (const std::string& p : params) csv += "," + Cell(p);
  for (const std::string& k : metrics) csv += "," + Cell(k);
  const bool result_column = std::find(metrics.begin(), metrics.end(), "result") == metrics.end();
  csv += result_column ? ",result\n" : "\n";
  for (const Json& row : rows) {
    csv += Cell(row["id"]) + "," + Cell(row["seed"]) + "," + Cell(row["state"]) + "," +
           (row["exit_code"].get<int>() >= 0 ? std::to_string(row["exit_code"].get<int>()) : "");
    for (const std::string& p : params) csv += "," + Cell(row["params"].value(p, Json()));
    for (const std::string& k : metrics) csv += "," + Cell(row["metrics"][k]);
    csv += result_column ? "," + Cell(row["result"]) + "\n" : "\n";
  }
  Write(dir + "/results.csv", csv, out.files);

  // Statistics per metric.
  Json summary = {{"campaign", m.at("name")}, {"kind", m.at("kind")}, {"runs", rows.size()},
                  {"done", done}, {"failed", failed}, {"unreadable", unreadable}, {"missing", missing},
                  {"unreadable_runs", unreadable_runs}, {"metrics", Json::object()}};
  std::string md = "## Campaign " + m.at("name").get<std::string>() + "\n\n";
  if (!m.value("description", "").empty()) md += m.at("description").get<std::string>() + "\n\n";
  md += std::to_string(rows.size()) + " runs: " + std::to_string(done) + " done, " + std::to_string(failed) +
        " failed (error, crash or timeout), " + std::to_string(unreadable) + " unreadable, " + std::to_string(missing) +
        " not run.\n\n";
  for (const Json& u : unreadable_runs) {
    md += "- run " + u.at("id").get<std::string>() + " unreadable: " + u.at("problem").get<std::string>() + "\n";
  }
  if (unreadable > 0) md += "\n";
  std::vector<std::vector<std::string>> stat_rows;
  for (const std::string& k : metrics) {
    std::vector<double> v;
    std::map<std::string, int> counts;
    int failures = 0;
    for (const Json& row : rows) {
      const Json& x = row["metrics"][k];
      if (x.is_number()) {
        v.push_back(x.get<double>());
      } else if (x.is_null()) {
        ++failures;
      } else {
        ++counts[Shown(x)];
      }
    }
    if (!counts.empty()) {
      summary["metrics"][k] = {{"counts", counts}, {"failures", failures}};
      std::string c;
      for (const auto& [name, n] : counts) c += (c.empty() ? "" : ", ") + name + " " + std::to_string(n);
      stat_rows.push_back({k, c, "", "", "", "", "", "", std::to_string(failures)});
      continue;
    }
    const Stats s = ComputeStats(v);
    summary["metrics"][k] = StatsJson(s, failures);
    if (s.n == 0) {
      stat_rows.push_back({k, "–", "", "", "", "", "", "", std::to_string(failures)});
    } else {
      stat_rows.push_back({k, Fmt(s.mean, 4), Fmt(s.std, 3), Fmt(s.min, 4), Fmt(s.p5, 4), Fmt(s.p50, 4), Fmt(s.p95, 4),
                           Fmt(s.max, 4), std::to_string(failures)});
    }
  }

  const bool sweep = m.at("kind") == "sweep";
  if (sweep) {
    // One row per run: the parameters, then the metrics.
    std::vector<std::string> head{"run"};
    for (const std::string& p : params) head.push_back(p);
    for (const std::string& k : metrics) head.push_back(k);
    std::vector<std::vector<std::string>> table;
    for (const Json& row : rows) {
      std::vector<std::string> cells{row["id"].get<std::string>()};
      for (const std::string& p : params) cells.push_back(Shown(row["params"].value(p, Json())));
      for (const std::string& k : metrics) {
        cells.push_back(row["state"] == "done" ? Shown(row["metrics"][k]) : row["state"].get<std::string>());
      }
      table.push_back(std::move(cells));
    }
    md += MarkdownTable(head, table) + "\n";
    // The largest value of each parameter up to which every run passed (for a limit study).
    Json largest = Json::object();
    for (const std::string& p : params) {
      std::vector<Json> values;
      bool numeric = true;
      for (const Json& row : rows) {
        values.push_back(row["params"].value(p, Json()));  // a case may not set p
        numeric = numeric && values.back().is_number();
      }
      if (!numeric) continue;
      std::sort(values.begin(), values.end(), Less);
      values.erase(std::unique(values.begin(), values.end()), values.end());
      Json best;
      for (const Json& v : values) {
        bool all_pass = true;
        for (const Json& row : rows) {
          if (row["params"].value(p, Json()) == v && row["result"] != "pass") all_pass = false;
        }
        if (!all_pass) break;
        best = v;
      }
      largest[p] = best;
      bool any_fail = false;
      for (const Json& row : rows) any_fail = any_fail || row["result"] != "pass";
      if (values.size() > 1 && any_fail) {
        md += "Largest " + p + " with every run passing at it and below: " +
              (best.is_null() ? std::string("none (the smallest already fails)") : Shown(best)) + ".\n";
      }
    }
    summary["largest_passing"] = largest;
    md += "\n";
  }
  md += MarkdownTable({"metric", "mean", "std", "min", "p5", "p50", "p95", "max", "failures"}, stat_rows) + "\n";

  // Consistency of an error with its own σ: |e|/σ < 1 in ≈ 68.3 % and < 2 in ≈ 95.4 % of runs.
  if (!m.at("consistency").empty()) {
    std::vector<std::vector<std::string>> ct;
    Json cj = Json::array();
    for (const auto& k : m.at("consistency")) {
      const std::string e = k.at("error").get<std::string>(), sg = k.at("sigma").get<std::string>();
      std::vector<double> abs_e, sig, z;
      for (const Json& row : rows) {
        const auto get = [&](const std::string& p) {
          if (row["metrics"].contains(p)) return row["metrics"][p];
          return row.contains("extra") ? row["extra"].value(p, Json()) : Json();
        };
        const Json ev = get(e), sv = get(sg);
        if (!ev.is_number() || !sv.is_number() || !(sv.get<double>() > 0)) continue;
        abs_e.push_back(std::abs(ev.get<double>()));
        sig.push_back(sv.get<double>());
        z.push_back(ev.get<double>() / sv.get<double>());
      }
      const Stats se = ComputeStats(abs_e), ss = ComputeStats(sig);
      double within1 = 0, within2 = 0, sz = 0;
      for (double x : z) {
        within1 += std::abs(x) < 1 ? 1 : 0;
        within2 += std::abs(x) < 2 ? 1 : 0;
        sz += x * x;
      }
      const double n = static_cast<double>(z.size());
      const double rms_z = n > 0 ? std::sqrt(sz / n) : NAN;
      cj.push_back({{"error", e}, {"sigma", sg}, {"n", z.size()}, {"abs_error_p50", se.p50}, {"abs_error_p95", se.p95},
                    {"sigma_mean", ss.mean}, {"within_1sigma", n > 0 ? within1 / n : NAN},
                    {"within_2sigma", n > 0 ? within2 / n : NAN}, {"rms_error_over_sigma", rms_z}});
      ct.push_back({e, std::to_string(z.size()), Fmt(se.p50, 3), Fmt(se.p95, 3), Fmt(ss.mean, 3),
                    n > 0 ? Fmt(100 * within1 / n, 3) + " %" : "–", n > 0 ? Fmt(100 * within2 / n, 3) + " %" : "–", Fmt(rms_z, 3)});
    }
    summary["consistency"] = cj;
    md += "Filter consistency (a consistent filter: 68 % within 1σ, 95 % within 2σ, RMS(e/σ) ≈ 1):\n\n" +
          MarkdownTable({"error", "n", "p50 abs", "p95 abs", "mean σ", "within 1σ", "within 2σ", "RMS e/σ"}, ct) + "\n";
  }

  // Throughput: from the runs' own start and end times.
  if (timed > 0) {
    const double span = last_end - first_start;
    const double overhead = (sum_wall - sum_loop) / timed;
    summary["throughput"] = {{"runs", timed},
                             {"simulated_days", sum_sim_days},
                             {"span_s", span},
                             {"runs_per_s", span > 0 ? timed / span : NAN},
                             {"mean_run_process_s", sum_wall / timed},
                             {"mean_run_inside_s", sum_inside / timed},
                             {"mean_overhead_s", overhead},
                             {"mean_run_cpu_s", sum_cpu / timed},
                             {"cpu_s_per_simulated_day", sum_sim_days > 0 ? sum_cpu / sum_sim_days : NAN}};
    md += fmt::format("Throughput: {} runs, {:.1f} simulated days, from the first start to the last end {:.1f} s "
                  "({:.2f} runs/s, {:.0f} simulated days per wall hour). Per run: {:.3f} s in its process, of which {:.3f} s "
                  "inside `tiltops run` and {:.3f} s in its simulation loop; overhead outside the loop (process start, "
                  "scenario load, run folder, summary) {:.3f} s = {:.1f} %.\n",
                  timed, sum_sim_days, span, span > 0 ? timed / span : 0.0, span > 0 ? sum_sim_days * 3600 / span : 0.0,
                  sum_wall / timed, sum_inside / timed, sum_loop / timed, overhead, 100 * overhead / (sum_wall / timed));
    md += fmt::format("CPU: {:.3f} s per run (user + system of its process), {:.3f} s per simulated day: on idle cores, "
                  "100 runs of 3 days would take {:.1f} s on 2 cores.\n",
                  sum_cpu / timed, sum_sim_days > 0 ? sum_cpu / sum_sim_days : 0.0,
                  sum_sim_days > 0 ? 100 * 3 * (sum_cpu / sum_sim_days) / 2 : 0.0);
  }
  Write(dir + "/summary.json", summary.dump(2) + "\n", out.files);

  if (figures) {
    const FigureInput in{dir, m, rows};
    for (const std::string& f : WriteCampaignFigures(in, out.warnings)) out.files.push_back(f);
  }
  out.text = md;
  out.runs = static_cast<int>(rows.size());
  out.done = done;
  out.failed = failed;
  out.unreadable = unreadable;
  out.missing = missing;
  Write(dir + "/report.md", md, out.files);
  return out;
}

}  // namespace tiltops::campaign
