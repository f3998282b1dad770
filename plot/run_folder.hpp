// Reading a run folder for `tiltops plot` without loading it: the header of a CSV, which
// columns hold any number (gnuplot aborts a whole script on a curve with none), its row
// count and time span (decimation, the axis unit), the rows of the first 2 h (Fig. 8),
// and the executed pivot pairs of commands.csv (marked on Fig. 6).
#pragma once

#include <algorithm>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tiltops::plot {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr long kPointsPerCurve = 4000;          // decimation target: plenty for 1200 px
inline constexpr double kEstimationWindow_s = 7200.0;  // Fig. 8 shows the filter's first 2 h
inline constexpr double kDaysAxisAbove_s = 2.0 * 86400.0;

std::string_view Trim(std::string_view s);
// One CSV record (util::ParseCsvLine), each field trimmed; throws std::invalid_argument on an
// unclosed quote.
std::vector<std::string> SplitCsvLine(std::string_view line);
// A number as the CSVs write it ("+1.5" too); nullopt for anything else.
std::optional<double> ParseDouble(std::string_view s);
// The k-th (0-based) comma-separated field of an unquoted numeric row.
std::string_view Field(std::string_view line, size_t k);
// A column name as a gnuplot identifier (anything but [A-Za-z0-9_] becomes _).
std::string Ident(std::string_view name);

// What MakePlots needs to know about one CSV without loading it: the header, which
// columns hold any number (gnuplot aborts the whole script on a curve with none), the
// row count and time span (decimation, axis unit) and the rows in the first 2 h (Fig. 8).
struct CsvInfo {
  std::string file;  // "telemetry.csv"
  std::string var;   // gnuplot variable holding its path: "tel", "ref"
  std::vector<std::string> columns;
  std::vector<char> finite_any, finite_window;  // per column: some finite value (in the first 2 h)
  long rows = 0;
  double t_first = kNaN, t_last = kNaN;
  long window_rows = 0;  // leading rows with t_s <= t_first + kEstimationWindow_s

  std::optional<size_t> Index(std::string_view name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) return std::nullopt;
    return static_cast<size_t>(it - columns.begin());
  }
  // The column exists and has something to plot (in the first 2 h).
  bool Has(std::string_view name) const {
    const std::optional<size_t> i = Index(name);
    return i && finite_any[*i];
  }
  bool HasInWindow(std::string_view name) const {
    const std::optional<size_t> i = Index(name);
    return i && finite_window[*i];
  }
  bool HasAll(std::initializer_list<std::string_view> names) const {
    return std::all_of(names.begin(), names.end(), [this](std::string_view n) { return Has(n); });
  }
  std::string Why(std::string_view name) const {
    const std::optional<size_t> i = Index(name);
    if (!i) return std::string(name) + " (no such column)";
    return std::string(name) + (finite_any[*i] ? " (no finite value in the first 2 h)" : " (no finite value)");
  }
  // gnuplot expression for the column's value in the current row.
  std::string Col(std::string_view name) const { return "column(" + var + "_" + Ident(name) + ")"; }
  bool timed() const { return Has("t_s") && rows >= 2 && t_last > t_first; }
  double span_s() const { return t_last - t_first; }
  bool days() const { return span_s() > kDaysAxisAbove_s; }
  long decimation() const { return std::max(1L, rows / kPointsPerCurve); }
  // Plot-command fragments: x in hours (days for long runs) and the decimation.
  std::string X() const { return "(" + Col("t_s") + "/ts_" + var + ")"; }
  std::string Every() const { return "every ev_" + var; }
  std::string TimeLabel() const { return days() ? "time t [days]" : "time t [h]"; }
};

// Throws std::invalid_argument for an unreadable or empty file.
CsvInfo ScanCsv(const std::filesystem::path& path, const std::string& var);
// Times of executed pivot pairs in commands.csv; empty (with a warning) if it has none.
std::vector<double> ExecutedPivotPairs(const std::filesystem::path& path, std::vector<std::string>& warnings);

}  // namespace tiltops::plot
