#include "scripting/headless_run.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "control/operator_language.hpp"
#include "control/recorder.hpp"
#include "control/session.hpp"
#include "scripting/scenario_loader.hpp"

namespace tiltops::scripting {

RunOutcome RunHeadless(const RunOptions& o, std::ostream& log) {
  RunOutcome out;
  const auto wall0 = std::chrono::steady_clock::now();
  std::unique_ptr<control::Session> session;
  std::vector<control::TimedOperatorLine> operator_lines;
  double duration = 0.0;
  try {
    sim::Scenario scenario = LoadScenarioFile(o.scenario_path.empty() ? DefaultScenarioPath() : o.scenario_path);
    if (o.seed) scenario.seed = *o.seed;
    duration = std::isnan(o.duration_s) ? scenario.default_duration_s : o.duration_s;
    if (!(duration > 0.0)) throw std::invalid_argument("duration must be > 0");
    if (!o.operator_path.empty()) operator_lines = control::LoadOperatorFile(o.operator_path);
    session = std::make_unique<control::Session>(std::move(scenario));
    if (!o.out_dir.empty()) session->AttachRecorder(std::make_unique<control::Recorder>(o.out_dir));
  } catch (const std::invalid_argument& e) {
    out.exit_code = 2;
    out.message = e.what();
    log << "tiltops run: " << e.what() << "\n";
    return out;
  }
  if (!o.procedure_path.empty()) {
    out.exit_code = 2;
    out.message = "procedures are not supported yet";
    log << "tiltops run: " << out.message << "\n";
    return out;
  }

  const bool progress = o.progress && isatty(fileno(stderr));
  size_t next_line = 0;
  control::AdvanceResult result;
  const double chunk = 3600.0;
  while (session->time() < duration) {
    double target = std::min(duration, session->time() + chunk);
    if (next_line < operator_lines.size()) target = std::min(target, operator_lines[next_line].t_s);
    result = session->AdvanceTo(target);
    if (!result.ok()) break;
    while (next_line < operator_lines.size() && operator_lines[next_line].t_s <= session->time()) {
      const control::OperatorResult r = control::ExecuteOperatorLine(*session, operator_lines[next_line].line, nullptr);
      if (!r.ok) session->Log(control::EventKind::kError, "operator", operator_lines[next_line].line + ": " + r.message);
      ++next_line;
    }
    if (progress) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      std::fprintf(stderr, "\r  t = %6.2f d of %.2f d  (%.0fx real time)   ", session->time() / 86400.0,
                   duration / 86400.0, wall > 0 ? session->time() / wall : 0.0);
    }
  }
  if (progress) std::fprintf(stderr, "\n");
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  out.sim_s = session->time();
  try {
    session->Finish(out.wall_s);
  } catch (const std::exception& e) {
    log << "tiltops run: " << e.what() << "\n";
    out.exit_code = 2;
  }
  out.checks_failed = session->failed_checks();
  out.checks_passed = static_cast<int>(session->checks().size()) - out.checks_failed;
  if (!result.ok() && result.status == control::AdvanceResult::Status::kFailed) {
    out.exit_code = 2;
    out.message = "simulation failed: " + result.message;
  } else if (out.checks_failed > 0) {
    out.exit_code = 1;
    out.message = std::to_string(out.checks_failed) + " check(s) failed";
  } else if (out.exit_code == 0) {
    out.message = "ok";
  }
  return out;
}

}  // namespace tiltops::scripting
