#include "console/help_view.hpp"

#include <algorithm>
#include <sstream>

#include "console/dialog_view.hpp"
#include "console/key_bindings.hpp"
#include "console/panel_view.hpp"
#include "control/instructor_language.hpp"
#include "control/operator_language.hpp"

namespace tiltops::console {

const std::vector<LineKeyHelp>& CommandLineBindings() {
  static const std::vector<LineKeyHelp> kKeys = {
      {"Enter", "run the command (asks first if it could harm the spacecraft); a mistyped line closes with the error on the status line"},
      {"Esc", "close the line"},
      {"Tab", "complete the command or keyword"},
      {"Up Down", "command history"},
      {"Left Right Home End", "move (also Ctrl-B Ctrl-F Ctrl-A Ctrl-E)"},
      {"Ctrl-U Ctrl-K Ctrl-W", "delete to the start, to the end, the word before"},
  };
  return kKeys;
}

std::vector<std::string> HelpLines(bool instructor) {
  std::vector<std::string> out;
  auto add_key = [&](std::string key, const std::string& what) {
    key.resize(std::max<size_t>(key.size(), 28), ' ');
    out.push_back("  " + key + what);
  };
  out.push_back("tiltops console: inclined-orbit attitude operations rehearsal");
  out.push_back("");
  out.push_back("KEYS");
  for (const KeyBinding& k : KeyBindings()) add_key(k.keys_text, k.help);
  out.push_back("");
  out.push_back("THE : COMMAND LINE AND THE / SEARCH LINE");
  for (const LineKeyHelp& k : CommandLineBindings()) add_key(k.keys, k.action);
  out.push_back("  After a mistyped command (or one the session refuses) the line closes and the status line");
  out.push_back("  says why; : then Up brings the line back to edit. Keys typed after it are keys again.");
  out.push_back("");
  out.push_back("OPERATOR COMMANDS (recorded with their simulated time in operator.txt for replay)");
  std::istringstream help(control::OperatorLanguageHelp());
  for (std::string line; std::getline(help, line);) out.push_back("  " + line);
  out.push_back("  TIME: seconds since the start (5400), 90m, 1.5h, [Nd]HH:MM:SS, or +HH:MM:SS / +90m from now");
  out.push_back("");
  out.push_back("CONSOLE COMMANDS (change the view only, not recorded)");
  out.push_back("  help                             this page");
  out.push_back("  quit                             quit, as q");
  out.push_back("  warp N | next                    set the time warp, or run to the next command");
  out.push_back("  window 1h|3h|6h|12h|1d|2d        strip chart window");
  out.push_back("  rewind TIME|MARK                 back to a time or a :mark, in a new run folder (<out>-b1)");
  out.push_back("");
  out.push_back("EXAMPLES");
  out.push_back("  :hold pivot          the automatic pivot pairs are suspended (schedule: suspended)");
  out.push_back("  :pivot step 0.1      one pulse of +0.1 deg at the rate limit, source operator");
  out.push_back("  :release pivot       the ground loop's pairs run again");
  out.push_back("  :insert +00:30:00 pivot pair rate auto    a closed-loop pair in half an hour");
  out.push_back("  :answer trim yes     answers the procedure's prompt trim (what the r dialog sends)");
  out.push_back("");
  out.push_back("READING THE SCREEN");
  out.push_back("  Header: simulated UTC, T+ the elapsed time, node+HH:MM:SS (the time since the orbit's last");
  out.push_back("  ascending node, Eq. 8) and in brackets the orbit phase ω0·t from that node (0-360 deg),");
  out.push_back("  then the run state and warp (also while paused), the scenario and the procedure.");
  out.push_back("  meas = Earth-sensor telemetry (no yaw sensor), est = EKF estimate (yaw from roll),");
  out.push_back("  ref = the paper's reference attitude, est-ref = the error the operator can see.");
  out.push_back("  Schedule: countdown, command, planned and final values (closed-loop pairs are computed");
  out.push_back("  when armed, Eq. 37), source (plan, procedure, operator, ground_loop) and state.");
  out.push_back("  Alarms (pivot near its limit, wheel momentum near its range, estimator divergence)");
  out.push_back("  stay until acknowledged with a.");
  out.push_back(instructor ? "  Instructor mode: t shows the truth columns and chart traces (never an operator's view)."
                           : "  Truth is never shown to an operator (instructors: tiltops --instructor, then t).");
  if (instructor) {  // issue 11: the instructor's fault lines (control/instructor_language.hpp)
    out.push_back("");
    out.push_back("INSTRUCTOR COMMANDS (: line)");
    std::istringstream in(control::InstructorLanguageHelp());
    for (std::string l; std::getline(in, l);) out.push_back("  " + l);
  }
  return out;
}

namespace {

// Where the description column of a two-column help line starts ("  KEY   what it does"), or
// npos for a line of prose.
size_t DescriptionColumn(const std::string& line) {
  if (line.rfind("  ", 0) != 0 || line.size() < 3 || line[2] == ' ') return std::string::npos;
  const size_t gap = line.find("  ", 2);
  const size_t text = gap == std::string::npos ? std::string::npos : line.find_first_not_of(' ', gap);
  return text != std::string::npos && text <= 40 ? text : std::string::npos;
}

// The help's lines with each item whole: a line indented to the description column of the
// item above continues its description (the operator language's help is laid out for 100
// columns), so that it is folded by words at any width, never mid-phrase.
std::vector<std::string> Unfold(const std::vector<std::string>& lines) {
  std::vector<std::string> out;
  size_t column = std::string::npos;
  for (const std::string& l : lines) {
    const size_t lead = l.find_first_not_of(' ');
    if (column != std::string::npos && !out.empty() && lead != std::string::npos && lead >= column && lead > 8) {
      out.back() += " " + l.substr(lead);
      continue;
    }
    out.push_back(l);
    column = DescriptionColumn(l);
  }
  return out;
}

// A help line folded to `width` (issue 28: laid out per width): a key table keeps its
// description column where 20 columns are left for it, else the key stands on its line
// and the description follows, indented, folded by words.
std::vector<std::string> Fold(const std::string& line, int width) {
  if (Columns(line) <= width) return {line};
  size_t indent = 2;
  if (const size_t text = DescriptionColumn(line); text != std::string::npos) {
    if (static_cast<int>(text) + 20 <= width) {
      indent = text;
    } else {
      std::vector<std::string> out = {line.substr(0, text)};
      for (const std::string& part : WrapText(line.substr(text), width - 6)) out.push_back("      " + part);
      return out;
    }
  }
  std::vector<std::string> out;
  const std::string head = line.substr(0, indent);
  const std::vector<std::string> parts = WrapText(line.substr(indent), width - static_cast<int>(indent));
  for (size_t i = 0; i < parts.size(); ++i) {
    out.push_back((i == 0 ? head : std::string(indent, ' ')) + parts[i]);
  }
  return out;
}

}  // namespace

int DrawHelp(Canvas& canvas, const Rect& r, const std::vector<std::string>& lines, int scroll, const Glyphs& g) {
  if (r.empty()) return 0;
  canvas.Fill(r, U' ', Style::kNormal);
  DrawPanelTitle(canvas, r, "Help", true, g, "Up/Down scroll, Esc closes", Style::kDim);
  std::vector<std::pair<std::string, bool>> folded;  // text, is the first part of a line
  for (const std::string& l : Unfold(lines)) {
    const std::vector<std::string> parts = Fold(l, r.w - 2);
    for (size_t i = 0; i < parts.size(); ++i) folded.emplace_back(parts[i], i == 0);
  }
  const int visible = r.h - 1;
  const int first = ClampScroll(scroll, static_cast<int>(folded.size()), visible);
  for (int i = 0; i < visible && first + i < static_cast<int>(folded.size()); ++i) {
    const auto& [l, first_part] = folded[static_cast<size_t>(first + i)];
    const bool heading = !l.empty() && l[0] != ' ';
    canvas.Put(r.x + 1, r.y + 1 + i, Fit(l, r.w - 2, g.utf8), heading ? Style::kBold : Style::kNormal, r.w - 2);
    if (!heading && first_part && l.rfind("  ", 0) == 0) {
      // Keys in the key style: the first column of the key tables.
      const size_t end = l.find("  ", 2);
      if (end != std::string::npos && end <= 32) {
        canvas.Restyle({r.x + 3, r.y + 1 + i, static_cast<int>(end) - 2, 1}, Style::kKey);
      }
    }
  }
  return first;
}

}  // namespace tiltops::console
