// Issue 29: live procedures in the console. An alarm that suggests a recovery procedure
// ("... → procedure pivot_anomaly") offers it where the alarm is shown: Enter on its row in
// the Log panel or the Limits view opens "start pivot_anomaly? y/n", and y runs the
// operator line `proc run pivot_anomaly` (recorded like any line: the replay starts it too).
#include "console/console_controller.hpp"

#include <string_view>

namespace tiltops::console {

// The NAME of "→ procedure NAME" in an alarm's text (control/alarms.hpp writes it), or "".
std::string SuggestedProcedureIn(const std::string& text) {
  constexpr std::string_view kMark = "→ procedure ";
  const size_t at = text.rfind(kMark);
  if (at == std::string::npos) return {};
  const size_t b = at + kMark.size();
  size_t e = b;
  while (e < text.size() && text[e] != ' ' && text[e] != '\t' && text[e] != ')' && text[e] != ',') ++e;
  return text.substr(b, e - b);
}

std::optional<scripting::ProcedureView> ConsoleController::PromptingView() const {
  if (!core_->engine()->prompt_open()) return std::nullopt;  // every station asks every frame: no copies
  for (scripting::ProcedureView& v : core_->engine()->Views()) {
    if (v.prompt.active) return std::move(v);
  }
  return std::nullopt;
}

void ConsoleController::OfferProcedure(const std::string& name, const std::string& alarm_text) {
  offered_procedure_ = name;
  dialog_ = DialogKind::kOfferProcedure;
  dialog_model_ = {};
  dialog_model_.title = "Recovery procedure";
  dialog_model_.text = alarm_text + "\n\nstart " + name + "? y/n\n(proc run " + name +
                       ": it runs beside the plan; an axis it takes is the plan's again when it ends)";
  dialog_model_.footer = "[y] start it   [n] not now";
  dialog_model_.style = Style::kWarn;
  dirty_ = true;
}

}  // namespace tiltops::console
