#include "console/replay_line.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "control/session.hpp"
#include "scripting/branch_point.hpp"

namespace tiltops::console {
namespace {

// A word the shell takes as it is: letters, digits and the punctuation no shell expands.
bool PlainWord(const std::string& w) {
  if (w.empty()) return false;
  for (const char c : w) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
    if (!plain) return false;
  }
  return true;
}

std::string ShellWord(const std::string& w) {
  if (PlainWord(w)) return w;
  std::string q = "'";
  for (const char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

double ReplayDuration(double t_s) { return std::ceil(t_s * 1000.0 + 1.0) / 1000.0; }

std::vector<std::string> ReplayArguments(const ConsoleOptions& options, const control::Session& s) {
  std::vector<std::string> a = {"tiltops", "run"};
  if (!options.no_procedure && !options.procedure_path.empty()) a.push_back(options.procedure_path);
  a.insert(a.end(), {"--scenario", options.scenario_path, "--seed", std::to_string(s.scenario().seed)});
  const scripting::BranchPoint* branch = options.branch.get();
  // What a branch took from its parent's run besides the lines (console_controller.cpp).
  if (options.instructor || (branch != nullptr && branch->parent.instructor)) a.push_back("--instructor");
  if (branch != nullptr) {
    if (!branch->parent.opm_path.empty()) a.insert(a.end(), {"--opm", branch->parent.opm_path});
    for (const auto& [key, value] : branch->parent.answers) a.insert(a.end(), {"--answer", key + "=" + value});
  }
  a.insert(a.end(), {"--inputs", options.out_dir + "/inputs.txt", "--duration", fmt::format("{:.3f}", ReplayDuration(s.time()))});
  return a;
}

std::string ShellLine(const std::vector<std::string>& args) {
  std::string line;
  for (const std::string& w : args) line += (line.empty() ? "" : " ") + ShellWord(w);
  return line;
}

}  // namespace tiltops::console
