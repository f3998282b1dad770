#include "console/key_bindings.hpp"

#include <algorithm>
#include <utility>

#include "console/keys.hpp"

namespace tiltops::console {

const std::vector<KeyBinding>& KeyBindings() {
  using enum Action;
  // A row; on the status line when it has a hint (its rank orders the hints).
  const auto row = [](std::vector<int> keys, std::string text, Action action, std::string help,
                      std::string hint_keys = {}, std::string hint = {}, int rank = 0) {
    return KeyBinding{std::move(keys), std::move(text), action, std::move(help), KeyContext::kMain,
                      std::move(hint_keys), std::move(hint), rank};
  };
  // A row that applies only while a / search is active.
  const auto search_row = [](std::vector<int> keys, std::string text, Action action, std::string help) {
    return KeyBinding{std::move(keys), std::move(text), action, std::move(help), KeyContext::kSearch, {}, {}, 0};
  };
  static const std::vector<KeyBinding> kTable = {
      row({' '}, "Space", kPauseResume, "pause / resume the simulation clock", "Space", "pause", 2),
      row({'+', '='}, "+ =", kFaster, "faster: time warp 1x ... 30000x, then run to the next command", "+/-", "warp", 3),
      row({'-', '_'}, "-", kSlower, "slower (from run-to-next-command back to 30000x)"),
      row({'n'}, "n", kRunToNext, "run to the next command (not the routine pitch updates), then pause", "n", "next cmd",
       5),
      row({':'}, ":", kCommandLine, "operator command line: the language of --operator files (below)", ":", "command", 4),
      row({'/'}, "/", kSearch,
       "search the log (or the history when it has the focus) for a text, as less does; Esc ends the search", "/",
       "search", 8),
      row({key::Ctrl('r')}, "Ctrl-R", kHistorySearch,
       "search the command history backwards (also on the : line): type to narrow, Ctrl-R older, Enter takes, Esc "
       "cancels"),
      search_row({'n'}, "n (after /)", kSearchOlder, "the next match, older"),
      search_row({'N'}, "N (after /)", kSearchNewer, "the previous match, newer"),
      row({key::kTab}, "Tab", kFocusNext, "focus the next panel: schedule, history, log, procedure, service", "Tab", "focus", 6),
      row({key::kBackTab}, "Shift-Tab", kFocusPrevious, "focus the previous panel"),
      row({'1', '2', '3', '4', '5'}, "1-5", kFocusPanel, "focus the schedule, history, log, procedure, service panel"),
      row({key::kUp, key::kDown, key::kPageUp, key::kPageDown, key::kHome, key::kEnd, 'g', 'G'},
       "Up Down PgUp PgDn Home End g G", kScroll,
       "scroll the focused panel; scrolled back, it stays on its rows while new ones come, until End or G"),
      row({key::kEnter}, "Enter", kShowRecord,
       "the full record of the focused panel's highlighted row (every field, nothing cut)"),
      row({'['}, "[", kWindowShorter, "strip chart window shorter (1 h, 3 h, 6 h, 12 h, 1 d, 2 d)", "[ ]", "window", 10),
      row({']'}, "]", kWindowLonger, "strip chart window longer"),
      row({'a'}, "a", kAcknowledge, "acknowledge every alarm (= :ack; one alarm: Enter on it in the Limits view, :ack ID)", "a",
       "ack", 9),
      row({'L'}, "L", kLimits,
       "the Limits view: every limit, its levels, from when it is watched, its value and alarm (= :limit); Enter "
       "acknowledges the selected row's alarm, a every alarm, Esc closes", "L", "limits", 11),
      row({'p'}, "p", kProcedurePause, "pause / resume the procedure (= :proc pause, :proc resume)"),
      row({'s'}, "s", kProcedureStep, "step the paused procedure to its next wait (= :proc step)"),
      row({'x'}, "x", kProcedureAbort, "abort the procedure, after confirming (= :proc abort)"),
      row({'r'}, "r", kAnswerPrompt, "answer the procedure's question (ask / confirm dialog; sent as :answer KEY VALUE)"),
      row({'t'}, "t", kToggleTruth, "truth columns on / off (instructor mode: tiltops --instructor)"),
      row({'i'}, "i", kToggleInstructor,
       "Instructor panel (faults, truth beside the ground's values) or the strip charts (instructor mode)"),
      row({'?', key::kF1}, "? F1", kHelp, "this help (Esc, q or ? closes it)", "?", "help", 1),
      row({key::Ctrl('l')}, "Ctrl-L", kRepaint, "repaint the whole screen"),
      row({'q', 'Q'}, "q", kQuit, "quit (asks first while a procedure runs); the run folder is written", "q", "quit", 7),
      row({key::Ctrl('c')}, "Ctrl-C", kQuitNow, "quit now, however long the session; the run folder is written"),
      row({key::kEscape}, "Esc", kDismiss, "clear the status message; end a / search"),
  };
  return kTable;
}

const KeyBinding* FindBinding(int key, bool search_active) {
  const std::vector<KeyBinding>& table = KeyBindings();
  for (const KeyContext context : {KeyContext::kSearch, KeyContext::kMain}) {
    if (context == KeyContext::kSearch && !search_active) continue;
    for (const KeyBinding& b : table) {
      if (b.context == context && std::find(b.keys.begin(), b.keys.end(), key) != b.keys.end()) return &b;
    }
  }
  return nullptr;
}

std::optional<Action> ActionFor(int key, bool search_active) {
  const KeyBinding* b = FindBinding(key, search_active);
  if (b == nullptr) return std::nullopt;
  return b->action;
}

std::vector<KeyHint> StatusHints() {
  std::vector<const KeyBinding*> rows;
  for (const KeyBinding& b : KeyBindings()) {
    if (!b.hint_keys.empty()) rows.push_back(&b);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const KeyBinding* a, const KeyBinding* b) { return a->hint_rank < b->hint_rank; });
  std::vector<KeyHint> out;
  for (const KeyBinding* b : rows) out.push_back({b->hint_keys, b->hint});
  return out;
}

}  // namespace tiltops::console
