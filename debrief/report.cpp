#include "debrief/report.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "debrief/fault_debrief.hpp"
#include "debrief/figures.hpp"
#include "debrief/markdown.hpp"
#include "debrief/session_record.hpp"
#include "util/gnuplot.hpp"
#include "util/names.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::debrief {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kListed = 200;  // rows of a list (alarms, inputs) before "N more"

std::string RunKey(const SessionRecord& r, const char* key) {
  const auto it = r.run.find(key);
  return it == r.run.end() || it->second.empty() ? std::string("—") : Md(it->second, 200);
}

std::string ExtentText(const Extent& e, const char* unit, int decimals) {
  if (std::isnan(e.max_abs)) return "—";
  return fmt::format("{} {} at {}", Num(e.max_abs, decimals), unit, Clock(e.at_s));
}

void WriteFault(std::ostream& md, const FaultDebrief& d, const SessionRecord& r, const std::string& png, bool figures) {
  const FaultRecord& f = d.fault;
  md << "\n### Fault #" << f.id << ": " << Md(f.text) << "\n\n";
  const std::string origin = f.origin == "scenario" ? "scheduled by the scenario" : "injected by the " + Md(f.origin);
  md << "- **Injected** " << Clock(d.injected_s) << " (" << origin << ")";
  if (!d.injected_line.empty()) md << ": `" << MdCode(d.injected_line) << "`";
  md << "\n- **Active** " << Clock(f.start_s) << " to " << Clock(d.end_s) << " ("
     << Span(d.end_s - f.start_s) << (f.cleared ? ", cleared by the instructor" : "")
     << (d.open ? ", still active when the journal ends" : "") << ")\n";
  md << "- **Axes** " << fmt::format("{}", fmt::join(d.axes, ", ")) << "\n";
  if (d.alarm != nullptr) {
    md << "- **Detection** first alarm " << Clock(d.alarm->t_s) << ", **" << Span(d.detection_s)
       << "** after the onset: " << Md(d.alarm->text) << "\n";
  } else {
    md << "- **Detection** no alarm after the onset\n";
  }
  if (d.response != nullptr) {
    md << "- **Operator response** `" << MdCode(d.response->text) << "` at " << Clock(d.response->t_s) << ", **"
       << Span(d.response_s) << "** after the onset"
       << (std::isfinite(d.response_after_alarm_s) ? ", " + Span(d.response_after_alarm_s) + " after the alarm" : "")
       << "\n";
  } else {
    md << "- **Operator response** no operator input on its axes, and no start of its recovery, after the onset\n";
  }
  if (!d.procedure.empty() && std::isfinite(d.recovery_start_s)) {
    md << "- **Recovery** procedure " << Md(d.procedure) << " from " << Clock(d.recovery_start_s) << " to "
       << Clock(d.recovery_end_s) << " (" << Span(d.recovery_end_s - d.recovery_start_s) << "): "
       << Md(d.recovery_end_text) << "\n";
  } else if (!d.procedure.empty()) {
    md << "- **Recovery** the alarm names procedure " << Md(d.procedure) << ", which logged nothing after it\n";
  } else {
    md << "- **Recovery** no alarm named a recovery procedure\n";
  }
  if (!d.checks.empty()) {
    md << "- **Checks of the recovery**\n";
    for (const CheckRecord* c : d.checks) {
      md << "  - " << (c->passed ? "PASS" : "**FAIL**") << " " << Clock(c->t_s) << " " << Md(c->text) << "\n";
    }
  }
  md << "\n**Impact** over the journal's minute rows from the onset to the end (" << d.during.rows
     << " rows), and over as long a time before the onset (" << d.before.rows << " rows):\n\n"
     << "| | during the fault | before it |\n|---|---|---|\n"
     << "| max \\|roll error\\| | " << ExtentText(d.during.roll, "deg", 4) << " | " << ExtentText(d.before.roll, "deg", 4) << " |\n"
     << "| max \\|pitch error\\| | " << ExtentText(d.during.pitch, "deg", 4) << " | " << ExtentText(d.before.pitch, "deg", 4) << " |\n"
     << "| max \\|yaw error\\| | " << ExtentText(d.during.yaw, "deg", 4) << " | " << ExtentText(d.before.yaw, "deg", 4) << " |\n";
  if (r.has_service) {
    md << "| max EIRP loss at the target | " << ExtentText(d.during.eirp_loss, "dB", 3) << " | "
       << ExtentText(d.before.eirp_loss, "dB", 3) << " |\n"
       << "| stations without link (most at once; minutes with one down) | " << Num(d.during.stations_down_max, 0)
       << "; " << d.during.station_rows_down << " | " << Num(d.before.stations_down_max, 0) << "; "
       << d.before.station_rows_down << " |\n";
  } else {
    md << "| EIRP loss, stations | not in this journal (schema " << r.schema_version << ") | |\n";
  }
  md << "\nErrors are the estimate's (estimate − reference), as the operator saw them.\n";
  if (figures && !png.empty()) md << "\n![Attitude through fault #" << f.id << "](" << png << ")\n";
  if (figures && png.empty()) {
    md << "\nNo figure: the journal has no attitude row through this fault (or it is past the 100th).\n";
  }
}

template <typename T, typename F>
void List(std::ostream& md, const std::vector<T>& rows, const char* header, F row) {
  if (rows.empty()) {
    md << "None.\n";
    return;
  }
  md << header;
  for (std::size_t i = 0; i < rows.size() && i < kListed; ++i) row(rows[i]);
  if (rows.size() > kListed) md << "\n(" << rows.size() - kListed << " more in the journal.)\n";
}

}  // namespace

DebriefResult WriteDebrief(const std::string& run_dir, const std::string& out_given) {
  const SessionRecord r = ReadSessionRecord(run_dir);  // refuses a missing or hostile folder first
  const std::string out = out_given.empty() ? (fs::path(run_dir) / "debrief" / "report.md").string() : out_given;
  util::CheckPathText(out, "debrief: --out");
  const fs::path out_path(out);
  if (out_path.extension() != ".md" || out_path.stem().empty()) {
    throw std::invalid_argument("debrief: --out must name a Markdown file (FILE.md), got " + util::QuoteForMessage(out));
  }
  util::CheckOutputFile(out, "--out", {{"session journal", r.db_path}});
  std::error_code ec;
  const fs::path folder = out_path.has_parent_path() ? out_path.parent_path() : fs::path(".");
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder, ec)) {
    throw std::runtime_error("debrief: cannot create the report's folder " + util::QuoteForMessage(folder.string()));
  }
  const std::string stem = out_path.stem().string();
  const std::string abs_folder = fs::absolute(folder, ec).lexically_normal().string();
  const std::vector<FaultDebrief> faults = DebriefFaults(r);

  DebriefResult result;
  result.report = out;
  result.files.push_back(out);
  // The figures first: the report says whether it has them.
  bool figures = false;
  const FigureFiles fig = BuildFigures(r, faults, abs_folder, stem);
  auto write = [&](const fs::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) throw std::runtime_error("debrief: cannot write " + p.string());
  };
  for (const auto& [name, text] : fig.data) {
    write(folder / name, text);
    result.files.push_back((folder / name).string());
  }
  const fs::path script = folder / (stem + ".gp");
  write(script, fig.script);
  result.files.push_back(script.string());
  std::vector<std::string> pngs = {fig.timeline_png};
  for (const std::string& p : fig.fault_pngs) {
    if (!p.empty()) pngs.push_back(p);
  }
  for (const std::string& p : pngs) fs::remove(folder / p, ec);  // no stale figure passes the check below
  const util::ChildResult g = util::RunGnuplot(script.string());
  if (!g.started) {
    result.warnings.push_back("figures not made: gnuplot not found (install it, e.g. apt-get install gnuplot-nox; "
                              "then gnuplot " + script.string() + ")");
  } else if (g.exit_code != 0) {
    throw std::runtime_error(fmt::format("debrief: gnuplot failed ({}) on {}:\n{}",
                                         g.signal == 0 ? "exit status " + std::to_string(g.exit_code)
                                                       : "killed by signal " + std::to_string(g.signal),
                                         script.string(), g.output));
  } else {
    for (const std::string& p : pngs) {
      if (!fs::is_regular_file(folder / p, ec) || fs::file_size(folder / p, ec) == 0) {
        throw std::runtime_error("debrief: gnuplot did not write " + (folder / p).string() + "\n" + g.output);
      }
      result.files.push_back((folder / p).string());
    }
    figures = true;
  }

  std::ostringstream md;
  md << "# Debrief: " << RunKey(r, "scenario") << "\n\n"
     << "From the session journal `" << Md(r.db_path, 300) << "` alone (schema " << r.schema_version << ").\n\n"
     << "| run | |\n|---|---|\n"
     << "| scenario | " << RunKey(r, "scenario") << " (" << RunKey(r, "scenario_path") << ") |\n"
     << "| seed | " << RunKey(r, "seed") << " |\n"
     << "| procedure | " << RunKey(r, "procedure") << " |\n"
     << "| mode | " << RunKey(r, "mode") << " |\n"
     << "| journal ends at | " << Clock(r.end_s) << " (" << Span(r.end_s) << " simulated) |\n"
     << "| faults | " << r.faults.size() << " |\n"
     << "| alarms raised | " << r.alarms.size() << " |\n"
     << "| operator inputs | " << r.operator_inputs.size() << " |\n"
     << "| instructor lines | " << r.instructor_inputs.size() << " |\n"
     << "| checks | " << std::count_if(r.checks.begin(), r.checks.end(), [](const CheckRecord& c) { return c.passed; })
     << " passed, " << std::count_if(r.checks.begin(), r.checks.end(), [](const CheckRecord& c) { return !c.passed; })
     << " failed |\n";
  if (r.run.count("parent")) md << "| branch of | " << RunKey(r, "parent") << " at " << RunKey(r, "branch_t_s") << " s |\n";

  md << "\n## Timeline\n\n";
  if (figures) {
    md << "![Session timeline](" << fig.timeline_png << ")\n\n"
       << "Faults (red bars, onset to end), recovery procedures (green bars), and as marks: alarms, operator "
          "inputs, instructor lines, checks (a failed one as a red square). Time in hours from the run's start.\n";
  } else {
    md << "No figures: " << Md(result.warnings.back()) << "\n";
  }

  md << "\n## Faults\n\n";
  if (faults.empty()) {
    md << "No fault in this session.\n";
  } else {
    md << "| # | fault | origin | injected | onset | end | detection | operator response | recovery |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    for (const FaultDebrief& d : faults) {
      md << "| " << d.fault.id << " | " << Md(d.fault.text, 120) << " | " << Md(d.fault.origin, 60) << " | "
         << Clock(d.injected_s) << " | " << Clock(d.fault.start_s) << " | " << Clock(d.end_s) << (d.open ? " (open)" : "")
         << " | " << (d.alarm ? Span(d.detection_s) : std::string("none")) << " | "
         << (d.response ? Span(d.response_s) : std::string("none")) << " | "
         << (std::isfinite(d.recovery_start_s)
                 ? Md(d.procedure, 60) + " " + Clock(d.recovery_start_s) + "–" + Clock(d.recovery_end_s)
                 : std::string("none"))
         << " |\n";
    }
    md << "\nDetection: the first alarm at or after the onset. Operator response: the operator's first input at or "
          "after the onset on the fault's axes (pivot, torquer, pitch; `hold all` and a link fault: any), or "
          "starting the recovery procedure the alarm called for (`proc run NAME`). "
          "Times from the onset.\n";
    for (std::size_t i = 0; i < faults.size(); ++i) WriteFault(md, faults[i], r, fig.fault_pngs[i], figures);
  }

  md << "\n## Operator inputs\n\n";
  List(md, r.operator_inputs, "| time | line | axes |\n|---|---|---|\n", [&](const TimedLine& l) {
    md << "| " << Clock(l.t_s) << " | " << Md(l.text, 200) << " | "
       << fmt::format("{}", fmt::join(InputAxes(l.text, r.commands), ", ")) << " |\n";
  });
  md << "\n## Instructor lines\n\n";
  List(md, r.instructor_inputs, "| time | line |\n|---|---|\n",
       [&](const TimedLine& l) { md << "| " << Clock(l.t_s) << " | " << Md(l.text, 200) << " |\n"; });
  md << "\n## Alarms\n\n";
  List(md, r.alarms, "| raised | alarm |\n|---|---|\n",
       [&](const TimedLine& l) { md << "| " << Clock(l.t_s) << " | " << Md(l.text, 300) << " |\n"; });
  md << "\n## Checks\n\n";
  List(md, r.checks, "| time | procedure | result | check |\n|---|---|---|---|\n", [&](const CheckRecord& c) {
    md << "| " << Clock(c.t_s) << " | " << Md(c.procedure, 60) << " | " << (c.passed ? "PASS" : "**FAIL**") << " | "
       << Md(c.text, 300) << " |\n";
  });
  write(out_path, md.str());
  return result;
}

}  // namespace tiltops::debrief
