// The console's one action table (htop's Action.c): each row binds keys to an action
// with its help text and, for the most used ones, a status-bar hint. The dispatch
// (ConsoleController::HandleKey), the `?` page and the status line are all generated
// from this table, so what a key does and what the help says it does cannot drift apart.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace tiltops::console {

enum class Action {
  kPauseResume,
  kFaster,
  kSlower,
  kRunToNext,
  kCommandLine,
  kSearch,
  kHistorySearch,
  kLimits,          // issue 28: the Limits view (console/limits_view.hpp)   // Ctrl-R: the : line's reverse search of its history (issue 11)
  kSearchOlder,
  kSearchNewer,
  kFocusNext,
  kFocusPrevious,
  kFocusPanel,      // the digit keys: the panel is key - '1'
  kScroll,          // arrows, pages, Home, End on the focused panel
  kShowRecord,
  kWindowShorter,
  kWindowLonger,
  kAcknowledge,
  kProcedurePause,
  kProcedureStep,
  kProcedureAbort,
  kAnswerPrompt,
  kToggleTruth,
  kToggleInstructor,  // issue 11
  kHelp,
  kRepaint,
  kQuit,
  kQuitNow,
  kDismiss,
};

// Where a row applies: always, or only while a `/` search is active (it then takes the
// key before the main rows do: n and N step through the matches as in less).
enum class KeyContext { kMain, kSearch };

struct KeyBinding {
  std::vector<int> keys;   // key codes (console/keys.hpp)
  std::string keys_text;   // as shown: "Space", "+ ="
  Action action;
  std::string help;
  KeyContext context = KeyContext::kMain;
  std::string hint_keys;   // the status line's key text ("+/-"); empty: not on the status line
  std::string hint;        // the status line's word ("warp")
  int hint_rank = 0;       // status-line order, most important first (what does not fit is in ?)
};

const std::vector<KeyBinding>& KeyBindings();
// The row that handles `key` (the search rows first while a search is active).
const KeyBinding* FindBinding(int key, bool search_active);
std::optional<Action> ActionFor(int key, bool search_active);

struct KeyHint {
  std::string keys, what;
};
// The status line's hints, from the table in hint_rank order.
std::vector<KeyHint> StatusHints();

}  // namespace tiltops::console
