// Issue 29: live procedures. The engine the session knows (ProcedureEngine, the host) runs
// the procedure of Start (the daily plan) and, beside it, every procedure the operator
// starts with `proc run NAME [KEY=VALUE...]`: each in an engine of its own (its own Lua
// state, instruction budget, memory and record), driven by the host's clock in the order
// they started, so that a headless replay of the same operator lines gives the same run.
//
//   NextWakeTime = the earliest of all · Wake(t)/OnFrame: the host's own, then each live one
//   proc VERB       the focused procedure: the live one started last that is still active,
//                   else the host's own
//   proc VERB NAME  the procedure called NAME (the last one started of that name)
//   answer KEY ...  the procedure whose prompt KEY is open
#include "scripting/procedure_engine.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "scripting/procedure_api.hpp"
#include "scripting/scenario_loader.hpp"
#include "util/echo_value.hpp"
#include "util/names.hpp"

namespace tiltops::scripting {
namespace {

// NAME: procedures/NAME.lua (a plain name without ".lua"), or a path to a .lua file.
std::string ProcedurePathOf(const std::string& name) {
  util::CheckPathText(name, "proc run");
  const bool path = name.find('/') != std::string::npos || name.ends_with(".lua");
  if (path) return name;
  util::CheckPlainName(name, "proc run");
  return (std::filesystem::path(ProceduresDir()) / (name + ".lua")).string();
}

}  // namespace

double ProcedureEngine::NextWakeTime() const {
  double t = impl_->next_wake;
  for (const auto& l : live_) t = std::min(t, l->NextWakeTime());
  return t;
}

void ProcedureEngine::Wake(double t) {
  WakeOwn(t);
  for (size_t i = 0; i < live_.size(); ++i) live_[i]->Wake(t);
}

void ProcedureEngine::OnFrame(const control::FrameRecord& frame) {
  OnFrameOwn(frame);
  for (size_t i = 0; i < live_.size(); ++i) live_[i]->OnFrame(frame);
}

bool ProcedureEngine::procedure_paused() const {
  if (impl_->paused) return true;
  return std::any_of(live_.begin(), live_.end(), [](const auto& l) { return l->procedure_paused(); });
}

bool ProcedureEngine::any_active() const {
  return active() || std::any_of(live_.begin(), live_.end(), [](const auto& l) { return l->active(); });
}

bool ProcedureEngine::any_started() const { return impl_->started || !live_.empty(); }

control::ProcedureControl* ProcedureEngine::ControlFor(const std::string& line) {
  return any_started() || control::StartsProcedure(line) ? this : nullptr;
}

ProcedureEngine& ProcedureEngine::Focused() {
  for (auto it = live_.rbegin(); it != live_.rend(); ++it) {
    if ((*it)->active()) return **it;
  }
  return *this;
}

ProcedureEngine* ProcedureEngine::Named(const std::string& name) {
  for (auto it = live_.rbegin(); it != live_.rend(); ++it) {
    if ((*it)->name() == name) return it->get();
  }
  return impl_->started && impl_->name == name ? this : nullptr;
}

std::string ProcedureEngine::ControlProcedure(const std::string& verb) { return Focused().ControlOwn(verb); }

std::string ProcedureEngine::ControlNamedProcedure(const std::string& verb, const std::string& name) {
  ProcedureEngine* e = Named(name);
  if (e == nullptr) {
    std::string names;
    for (const ProcedureView& v : Views()) names += (names.empty() ? "" : ", ") + v.name;
    throw std::invalid_argument("no procedure " + util::EchoValue(name) +
                                (names.empty() ? std::string(" (none started)") : " (started: " + names + ")"));
  }
  return e->ControlOwn(verb);
}

std::string ProcedureEngine::RunProcedure(const std::string& name, const std::vector<std::string>& args) {
  Impl& host = *impl_;
  const std::string path = ProcedurePathOf(name);
  const std::string stem = std::filesystem::path(path).stem().string();
  for (const ProcedureView& v : Views()) {
    if (v.name == stem && v.state != ProcedureState::kNone && v.state != ProcedureState::kFinished &&
        v.state != ProcedureState::kFailed && v.state != ProcedureState::kAborted) {
      throw std::invalid_argument("procedure " + stem + " is already " + std::string(ToString(v.state)) +
                                  " (proc abort " + stem + " first)");
    }
  }
  EngineOptions o = host.options;
  o.session_host = false;    // this engine drives it
  o.halt_when_done = false;  // a live procedure's end is not the run's
  for (const std::string& a : args) {  // KEY=VALUE (the operator language checked the form): after --answer's, so they win
    const size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw std::invalid_argument("argument " + util::EchoValue(a) + " must be KEY=VALUE");
    }
    o.answers.emplace_back(a.substr(0, eq), a.substr(eq + 1));
  }
  auto engine = std::make_unique<ProcedureEngine>(host.session, std::move(o));
  try {
    engine->Start(path);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::invalid_argument(e.what());  // the operator's line fails with the reason
  }
  live_.push_back(std::move(engine));
  const ProcedureView v = live_.back()->View();
  return fmt::format("procedure {} started beside the others ({}{})", v.name, v.outcome,
                     v.current_step.empty() ? "" : ", step " + v.current_step);
}

ProcedureView ProcedureEngine::FocusedView() const {
  for (auto it = live_.rbegin(); it != live_.rend(); ++it) {
    if ((*it)->active()) return (*it)->View();
  }
  return View();
}

std::vector<ProcedureView> ProcedureEngine::Views() const {
  std::vector<ProcedureView> out;
  if (impl_->started) out.push_back(View());
  for (const auto& l : live_) out.push_back(l->View());
  return out;
}

bool ProcedureEngine::prompt_open() const {
  const Impl& e = *impl_;
  if (e.started && e.wait == WaitKind::kPrompt && !e.ready && e.active()) return true;
  return std::any_of(live_.begin(), live_.end(), [](const auto& l) { return l->prompt_open(); });
}

std::string ProcedureEngine::ListProcedures() {
  const std::vector<ProcedureView> views = Views();
  if (views.empty()) return "no procedure started (proc run NAME starts one)";
  std::string out;
  for (const ProcedureView& v : views) {
    if (!out.empty()) out += "\n";
    out += fmt::format("{}: {}", v.name, v.state == ProcedureState::kFinished ? v.outcome : v.state_text);
    if (!v.current_step.empty()) out += ", step " + v.current_step;
  }
  return out;
}

std::string ProcedureEngine::live_error() const {
  for (const auto& l : live_) {
    if (l->errored()) return l->name() + ": " + l->error();
  }
  return {};
}

}  // namespace tiltops::scripting
