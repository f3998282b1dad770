#include "plot/run_folder.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "util/csv.hpp"
#include "util/input_file.hpp"

namespace tiltops::plot {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string> SplitCsvLine(std::string_view line) {
  std::vector<std::string> fields = util::ParseCsvLine(line);  // the one CSV grammar (util/csv.hpp)
  for (std::string& f : fields) f = std::string(Trim(f));
  return fields;
}

std::optional<double> ParseDouble(std::string_view s) {
  s = Trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

std::string_view Field(std::string_view line, size_t k) {
  for (size_t i = 0; i < k; ++i) {
    const size_t comma = line.find(',');
    if (comma == std::string_view::npos) return {};
    line.remove_prefix(comma + 1);
  }
  return line.substr(0, line.find(','));
}

std::string Ident(std::string_view name) {
  std::string id;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    id += ok ? c : '_';
  }
  return id;
}

CsvInfo ScanCsv(const std::filesystem::path& path, const std::string& var) {
  CsvInfo info;
  info.file = path.filename().string();
  info.var = var;
  util::CheckInputFile(path.string(), util::input::kTelemetry.what, util::input::kTelemetry.max_bytes);  // issue 26
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("plot: cannot read " + path.string());
  std::string line;
  bool have_header = false;
  std::optional<size_t> t_index;
  size_t unknown_any = 0, unknown_window = 0;  // columns not yet seen finite
  while (std::getline(in, line)) {
    const std::string_view l = Trim(line);
    if (l.empty() || l.front() == '#') continue;  // gnuplot skips these too
    if (!have_header) {
      try {
        info.columns = SplitCsvLine(l);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("plot " + path.string() + ": header row: " + e.what());
      }
      have_header = true;
      t_index = info.Index("t_s");
      info.finite_any.assign(info.columns.size(), 0);
      info.finite_window.assign(info.columns.size(), 0);
      unknown_any = unknown_window = info.columns.size();
      continue;
    }
    ++info.rows;
    bool in_window = false;
    if (t_index) {
      const std::optional<double> t = ParseDouble(Field(l, *t_index));
      if (t && std::isfinite(*t)) {
        if (!std::isfinite(info.t_first)) info.t_first = *t;
        info.t_last = *t;
        in_window = *t <= info.t_first + kEstimationWindow_s + 1e-6;
        if (in_window) info.window_rows = info.rows;
      }
    }
    if (in_window ? unknown_window == 0 : unknown_any == 0) continue;
    std::string_view rest = l;
    for (size_t i = 0; i < info.columns.size(); ++i) {
      const size_t comma = rest.find(',');
      const std::string_view field = rest.substr(0, comma);
      if (!info.finite_any[i] || (in_window && !info.finite_window[i])) {
        const std::optional<double> v = ParseDouble(field);
        if (v && std::isfinite(*v)) {
          if (!info.finite_any[i]) --unknown_any;
          info.finite_any[i] = 1;
          if (in_window && !info.finite_window[i]) {
            --unknown_window;
            info.finite_window[i] = 1;
          }
        }
      }
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  if (!have_header) {
    throw std::invalid_argument("plot " + path.string() + ": empty file, expected a header row of column names");
  }
  return info;
}

std::vector<double> ExecutedPivotPairs(const std::filesystem::path& path, std::vector<std::string>& warnings) {
  std::vector<double> times;
  util::CheckInputFile(path.string(), util::input::kResultCsv.what, util::input::kResultCsv.max_bytes);  // issue 26
  std::ifstream in(path, std::ios::binary);
  if (!in) return times;
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    const std::string_view l = Trim(line);
    if (l.empty() || l.front() == '#') continue;
    try {
      header = SplitCsvLine(l);
    } catch (const std::invalid_argument&) {
    }
    break;
  }
  const auto index = [&header](std::string_view name) -> std::optional<size_t> {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return std::nullopt;
    return static_cast<size_t>(it - header.begin());
  };
  const std::optional<size_t> kind = index("kind"), t_exec = index("t_executed_s");
  if (!kind || !t_exec) {
    warnings.push_back("commands.csv has no kind/t_executed_s columns: pivot pairs not marked on fig6_pivot.png");
    return times;
  }
  while (std::getline(in, line)) {
    const std::string_view l = Trim(line);
    if (l.empty() || l.front() == '#') continue;
    std::vector<std::string> f;
    try {
      f = SplitCsvLine(l);
    } catch (const std::invalid_argument&) {
      continue;  // a row torn by a killed run: nothing to mark
    }
    if (f.size() <= std::max(*kind, *t_exec) || f[*kind] != "pivot_pair") continue;
    const std::optional<double> t = ParseDouble(f[*t_exec]);
    if (t && std::isfinite(*t)) times.push_back(*t);
  }
  return times;
}

}  // namespace tiltops::plot
