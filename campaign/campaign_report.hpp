// `tiltops campaign report DIR`: what a campaign found.
//
//   DIR/results.csv    one row per run: id, seed, state, exit code, parameters, metrics, result
//   DIR/summary.json   per metric: n, mean, std, min, max, p5, p50, p95 and failures (runs
//                      without a value); the consistency checks; the largest passing value of
//                      each swept parameter; the throughput of the runs
//   DIR/report.md      the same as tables (what `report` prints)
//   DIR/figures/*.png  gnuplot: each metric against the swept parameter (one curve per value
//                      of a second one), Monte-Carlo histograms, percentile bands over time
//                      of telemetry.csv columns (`bands` in the campaign); report.gp beside
//
// Percentiles interpolate linearly between order statistics (Hyndman & Fan type 7, what
// numpy and R use by default).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tiltops::campaign {

struct Stats {
  int n = 0;
  double mean = 0, std = 0, min = 0, max = 0, p5 = 0, p50 = 0, p95 = 0;
};
// Sample statistics (std with n − 1); n = 0 for an empty input.
Stats ComputeStats(std::vector<double> values);
// Type-7 percentile (q in [0, 1]) of sorted values; NaN for an empty input.
double Percentile(const std::vector<double>& sorted, double q);

// The value at a dotted path ("tracking.yaw.max_deg") of a JSON document, if present.
std::optional<nlohmann::json> JsonAtPath(const nlohmann::json& doc, const std::string& path);

struct ReportFiles {
  std::vector<std::string> files;     // written
  std::vector<std::string> warnings;  // e.g. gnuplot missing
  std::string text;                   // report.md
  int runs = 0, done = 0, failed = 0, unreadable = 0, missing = 0;  // the verdict's counts
};

// Writes the report files; throws std::invalid_argument when DIR is not a campaign folder.
ReportFiles WriteCampaignReport(const std::string& dir, bool figures);

// Figures (campaign_figures.cpp): gnuplot over the report's data files.
struct FigureInput {
  std::string dir;
  nlohmann::json manifest;
  nlohmann::json rows;  // per run: {"id", "state", "params": {...}, "metrics": {...}}
};
std::vector<std::string> WriteCampaignFigures(const FigureInput& in, std::vector<std::string>& warnings);

}  // namespace tiltops::campaign
