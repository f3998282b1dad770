#include "control/run_verdict.hpp"

#include <cctype>
#include <csignal>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "control/session.hpp"
#include "util/time_grammar.hpp"

namespace tiltops::control {

std::string SignalName(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return fmt::format("signal {}", signal);
  }
}

FailOn ParseFailOn(std::string_view text, std::string_view where) {
  FailOn f;
  size_t i = 0;
  while (i <= text.size()) {
    const size_t comma = std::min(text.find(',', i), text.size());
    std::string_view word = text.substr(i, comma - i);
    while (!word.empty() && std::isspace(static_cast<unsigned char>(word.front()))) word.remove_prefix(1);
    while (!word.empty() && std::isspace(static_cast<unsigned char>(word.back()))) word.remove_suffix(1);
    if (word == "red") {
      f.red = true;
    } else if (word == "unverified") {
      f.unverified = true;
    } else if (word == "limits") {
      f.limits = true;
    } else if (!(word.empty() || word == "none")) {
      const std::string shown = word.size() > 40 ? fmt::format("{}... ({} characters)", word.substr(0, 40), word.size())
                                                 : std::string(word);
      throw std::invalid_argument(fmt::format("{}: '{}' is not one of red, unverified, limits, none", where, shown));
    }
    i = comma + 1;
  }
  return f;
}

std::string FailOnText(const FailOn& f) {
  std::string s;
  const auto add = [&s](bool on, const char* word) {
    if (!on) return;
    if (!s.empty()) s += ',';
    s += word;
  };
  add(f.red, "red");
  add(f.unverified, "unverified");
  add(f.limits, "limits");
  return s.empty() ? "none" : s;
}

OperationalRecord OperationalRecordOf(const Session& session) {
  OperationalRecord r;
  const auto& counts = session.alarm_board().counts();
  for (const auto& [key, c] : counts) {
    r.red_alarms += c.red;
    r.yellow_alarms += c.raised - c.red;
  }
  for (const LimitDef& d : LimitDefinitions()) {
    if (const auto it = counts.find(std::string(d.alarm_key)); it != counts.end() && it->second.raised > 0) {
      r.limits_violated.emplace_back(d.name);
    }
  }
  r.commands_unverified = session.VerificationCounts()[3];
  return r;
}

std::string RecordText(const OperationalRecord& r) {
  std::vector<std::string> parts;
  if (r.red_alarms > 0) parts.push_back(fmt::format("{} red alarm{}", r.red_alarms, r.red_alarms == 1 ? "" : "s"));
  if (r.commands_unverified > 0) {
    parts.push_back(fmt::format("{} command{} failed verification", r.commands_unverified,
                                r.commands_unverified == 1 ? "" : "s"));
  }
  if (!r.limits_violated.empty()) parts.push_back("limits violated: " + fmt::format("{}", fmt::join(r.limits_violated, ", ")));
  return fmt::format("{}", fmt::join(parts, ", "));
}

RunVerdict DecideVerdict(RunFacts& facts, const Session& session) {
  facts.record = OperationalRecordOf(session);
  if (!facts.fail_on) facts.fail_on = ParseFailOn(session.scenario().fail_on, "scenario fail_on");
  return DecideVerdict(facts);
}

RunVerdict DecideVerdict(const RunFacts& f) {
  RunVerdict v;
  auto add = [&](const char* result, int code, std::string why) {
    if (v.reasons.empty()) {
      v.result = result;
      v.exit_code = code;
      v.reason = why;
    }
    v.reasons.push_back(std::move(why));
  };
  // Most serious first: the first one sets the result and the exit code.
  if (!f.write_failure.empty()) add("error", 2, "write failed: " + f.write_failure);
  if (!f.simulation_error.empty()) add("error", 2, "simulation failed: " + f.simulation_error);
  if (f.procedure_errored) add("error", 2, "procedure error: " + f.procedure_error);
  if (f.strict_operator && f.operator_rejected > 0) {
    add("error", 2, fmt::format("operator line rejected (--strict-operator): {}", f.first_rejection));
  }
  if (f.signal != 0) {
    v.interrupted = SignalName(f.signal);
    add("interrupted", 128 + f.signal,
        std::isfinite(f.requested_s)
            ? fmt::format("interrupted by {} at {} of the {} requested", v.interrupted, util::FormatClock(f.simulated_s),
                          util::FormatClock(f.requested_s))
            : fmt::format("interrupted by {} at {}", v.interrupted, util::FormatClock(f.simulated_s)));
  }
  if (f.procedure_state == "aborted") add("aborted", 1, "procedure aborted: " + f.procedure_error);
  if (f.checks_failed > 0) add("fail", 1, fmt::format("{} check(s) failed", f.checks_failed));
  if (f.operator_rejected > 0 && !f.strict_operator) {
    add("fail", 1, fmt::format("{} operator line(s) rejected, the first: {}", f.operator_rejected, f.first_rejection));
  }
  const FailOn fail_on = f.fail_on.value_or(FailOn{});
  const OperationalRecord& r = f.record;
  if (fail_on.red && r.red_alarms > 0) add("fail", 1, fmt::format("{} red alarm(s) raised (fail_on red)", r.red_alarms));
  if (fail_on.unverified && r.commands_unverified > 0) {
    add("fail", 1, fmt::format("{} command(s) failed verification (fail_on unverified)", r.commands_unverified));
  }
  if (fail_on.limits && !r.limits_violated.empty()) {
    add("fail", 1, fmt::format("limits violated: {} (fail_on limits)", fmt::join(r.limits_violated, ", ")));
  }
  v.record = RecordText(r);
  std::string upper = v.result;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  v.line = v.record.empty() ? upper : upper + " with " + v.record;
  return v;
}

void AddVerdict(nlohmann::ordered_json& summary, const RunVerdict& verdict, const RunFacts& facts) {
  summary["operator"] = {{"rejected", facts.operator_rejected}, {"rejections", facts.rejections}};
  if (!verdict.interrupted.empty()) {
    summary["interrupted"] = verdict.interrupted;
    summary["requested_duration_s"] = facts.requested_s;
    summary["simulated_duration_s"] = facts.simulated_s;
  }
  const OperationalRecord& r = facts.record;
  summary["operations"] = {{"red_alarms", r.red_alarms},
                           {"yellow_alarms", r.yellow_alarms},
                           {"commands_failed_verification", r.commands_unverified},
                           {"limits_violated", r.limits_violated},
                           {"fail_on", FailOnText(facts.fail_on.value_or(FailOn{}))}};
  summary["verdict"] = verdict.line;
  summary["reasons"] = verdict.reasons;
  summary["exit_code"] = verdict.exit_code;
  summary["result"] = verdict.result;
}

}  // namespace tiltops::control
