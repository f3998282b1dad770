#include "control/instructor_language.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/units.hpp"
#include "util/number.hpp"
#include "util/time_grammar.hpp"
#include "util/echo_value.hpp"

namespace tiltops::control {
namespace {

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The instructor's numbers, by the one parse-and-bound path (util/number.hpp); the fault's
// own range (sim::ValidateFault, the scenario schema's) is checked on the whole fault.
double Number(const std::string& s, const std::string& what, double lo = -1e6, double hi = 1e6) {
  return util::ParseNumber(s, util::Field{what, "", lo, hi});
}

std::string KindList() {
  std::string out;
  for (const sim::FaultKindInfo& k : sim::FaultKinds()) out += (out.empty() ? "" : ", ") + std::string(k.name);
  return out;
}

std::string Clock(double t) { return std::isfinite(t) ? util::FormatClock(t) : "cleared"; }

}  // namespace

bool IsInstructorLine(const std::string& line) {
  const std::vector<std::string> w = Words(line);
  return !w.empty() && w[0] == "fault";
}

sim::FaultSpec ParseFaultLine(const std::string& line, double now) {
  const std::vector<std::string> w = Words(line);
  if (w.empty() || w[0] != "fault") throw std::invalid_argument("not a fault line");
  // The kind: the longest run of words that, joined by '_', names one.
  std::size_t next = 0;
  std::optional<sim::FaultKind> kind;
  std::string joined;
  for (std::size_t i = 1; i < w.size(); ++i) {
    joined += (i == 1 ? "" : "_") + w[i];
    if (const auto k = sim::FaultKindFromName(joined)) {
      kind = k;
      next = i + 1;
    }
  }
  if (!kind) throw std::invalid_argument("fault: unknown kind (known: " + KindList() + ")");
  sim::FaultSpec f;
  f.kind = *kind;
  f.at_s = now;
  const std::string name = "fault " + std::string(sim::ToString(f.kind));
  auto take = [&](const char* what) -> const std::string& {
    if (next >= w.size() || w[next] == "at" || w[next] == "for") {
      throw std::invalid_argument(fmt::format("{}: {} is missing ({})", name, what, sim::InfoOf(f.kind).help));
    }
    return w[next++];
  };
  switch (sim::InfoOf(f.kind).param) {
    case sim::FaultParam::kNone: break;
    case sim::FaultParam::kAxisValueDeg: {
      const std::string& axis = take("the axis (roll or pitch)");
      if (axis != "roll" && axis != "pitch") throw std::invalid_argument(name + ": axis must be roll or pitch, got " + util::EchoValue(axis));
      f.axis = axis == "roll" ? sim::FaultAxis::kRoll : sim::FaultAxis::kPitch;
      f.value = rad(Number(take("the bias in deg"), name + ": the bias (deg)"));
      break;
    }
    case sim::FaultParam::kFactor: f.value = Number(take("the factor"), name + ": the factor"); break;
    case sim::FaultParam::kBody: {
      const std::string& body = take("the body (sun or moon)");
      if (body != "sun" && body != "moon") throw std::invalid_argument(name + ": body must be sun or moon, got " + util::EchoValue(body));
      f.body = body == "sun" ? sim::FaultBody::kSun : sim::FaultBody::kMoon;
      f.value = rad(f.body == sim::FaultBody::kSun ? sim::kSunIntrusionPeak_deg : sim::kMoonIntrusionPeak_deg);
      if (next < w.size() && w[next] != "at" && w[next] != "for") f.value = rad(Number(w[next++], name + ": the peak (deg)"));
      break;
    }
    case sim::FaultParam::kDelay_s: f.value = util::ParseDuration(take("the delay")); break;
    case sim::FaultParam::kRate_deg_s: f.value = rad(Number(take("the rate in deg/s"), name + ": the rate (deg/s)")); break;
  }
  while (next < w.size()) {
    const std::string& key = w[next++];
    if (next >= w.size() || (key != "at" && key != "for")) {
      throw std::invalid_argument(fmt::format("{}: unexpected '{}' (after the parameters: at TIME, for DURATION)", name, key));
    }
    if (key == "at") f.at_s = util::ParseTimeTag(w[next++], now);
    else f.duration_s = util::ParseDuration(w[next++]);
  }
  if (const std::string why = sim::ValidateFault(f); !why.empty()) throw std::invalid_argument(name + ": " + why);
  if (f.at_s < now) throw std::invalid_argument(fmt::format("{}: at {} is in the past (now {})", name, util::FormatClock(f.at_s), util::FormatClock(now)));
  return f;
}

std::vector<std::string> DescribeFaults(const Session& session) {
  std::vector<std::string> lines;
  for (const sim::FaultStatus& f : session.faults()) {
    const std::string state = f.active ? "ACTIVE" : f.cleared ? "cleared" : f.start > session.time() ? "scheduled" : "over";
    lines.push_back(fmt::format("#{} {}  {} to {}  {} ({})", f.id, f.text, util::FormatClock(f.start),
                                std::isfinite(f.end) ? Clock(f.end) : std::string("open"), state, f.origin));
  }
  return lines;
}

OperatorResult ExecuteInstructorLine(Session& session, const std::string& line) {
  const std::vector<std::string> w = Words(line);
  try {
    if (w.size() >= 2 && w[1] == "list") {
      if (w.size() > 2) throw std::invalid_argument("fault list takes nothing more");
      const std::vector<std::string> lines = DescribeFaults(session);
      if (lines.empty()) return {true, "no faults"};
      std::string text;
      for (const std::string& l : lines) text += (text.empty() ? "" : "; ") + l;
      return {true, text};
    }
    if (w.size() >= 2 && w[1] == "clear") {
      if (w.size() != 3) throw std::invalid_argument("fault clear takes a fault number (fault list shows them)");
      const auto id = util::ParseInteger(w[2], util::Field{"fault clear: the fault number", "", 1.0, 1e6});
      if (!session.ClearFault(static_cast<int>(id))) {
        return {false, fmt::format("fault #{} is not active or scheduled (fault list shows them)", static_cast<int>(id))};
      }
      session.RecordInstructorInput(line);  // journalled with the next flush (<= 1 s)
      return {true, fmt::format("fault #{} cleared", static_cast<int>(id))};
    }
    const sim::FaultSpec f = ParseFaultLine(line, session.time());
    if (const std::string conflict = FaultConflict(session, f); !conflict.empty()) return {false, conflict};  // issue 28
    session.RecordInstructorInput(line);  // first: InjectFault flushes the journal
    const int id = session.InjectFault(f, "instructor");
    const sim::FaultStatus& st = session.faults()[static_cast<std::size_t>(id - 1)];
    return {true, fmt::format("fault #{} {} from {} {}", id, st.text, util::FormatClock(st.start),
                              std::isfinite(st.end) ? "to " + util::FormatClock(st.end) : std::string("until cleared"))};
  } catch (const std::invalid_argument& e) {
    return {false, e.what()};
  }
}

namespace {

constexpr InstructorSyntax kInstructorSyntax[] = {
    {"fault KIND [PARAMETER...] [at TIME] [for DURATION]", "inject a fault (instructor only; now, until cleared)",
     "fault earth_sensor bias roll 0.1 at +00:10:00 for 2h"},
    {"fault clear ID", "end fault ID now", "fault clear 1"},
    {"fault list", "every fault and its state", "fault list"},
};

}  // namespace

std::span<const InstructorSyntax> InstructorSyntaxTable() { return kInstructorSyntax; }

std::string InstructorLanguageHelp() {
  std::string text;
  for (const InstructorSyntax& s : kInstructorSyntax) {
    const std::string syntax = s.syntax;
    text += syntax.size() < 33 ? fmt::format("{:<33}{}\n", syntax, s.doc) : fmt::format("{}   {}\n", syntax, s.doc);
  }
  for (const sim::FaultKindInfo& k : sim::FaultKinds()) text += fmt::format("  {:<26} {}\n", k.name, k.help);
  return text;
}

}  // namespace tiltops::control
