// Ctrl-R on the command line (issue 11): readline's reverse incremental search of the line's
// history. Typing narrows the match (the newest line that contains the text, case ignored);
// Ctrl-R again steps to an older one; Backspace widens it again; Enter (or an arrow, Home,
// End) takes the match onto the line to edit or send; Esc (Ctrl-G, Ctrl-C) cancels and gives
// back the line as it was. Without a match the prompt says "failing", as readline's does, and
// the last match stays shown. The model knows no curses: command_line.cpp draws it.
#pragma once

#include <string>
#include <vector>

#include "console/canvas.hpp"

namespace tiltops::console {

class HistorySearch {
 public:
  enum class Result { kNone, kTake, kCancel };

  bool active() const { return active_; }
  // Begins a search over a history (oldest first); `saved` is the line's text now.
  void Start(std::string saved);
  void Stop() { active_ = false; }
  // One key while active. kTake: the line becomes taken(); kCancel: it becomes saved().
  Result HandleKey(int key, const std::vector<std::string>& history);

  const std::string& pattern() const { return pattern_; }
  bool failing() const { return failing_; }
  // The line shown: the match, or the saved text before any match.
  const std::string& shown() const { return index_ >= 0 ? match_ : saved_; }
  // Where the pattern sits in shown() (bytes), for the cursor; npos without a match.
  size_t match_offset() const;
  const std::string& taken() const { return shown(); }
  const std::string& saved() const { return saved_; }
  // What the prompt shows: "(reverse-i-search)'pat': " or "(failing reverse-i-search)'pat': ".
  std::string Prompt() const;

 private:
  // The newest line at or before `from` (towards older) containing the pattern, other than
  // `skip_text`; -1 when none.
  long Find(const std::vector<std::string>& history, long from, const std::string& skip_text) const;
  void Research(const std::vector<std::string>& history, long from, const std::string& skip_text);

  bool active_ = false;
  std::string saved_;
  std::string pattern_;
  std::string last_pattern_;  // Ctrl-R on an empty pattern searches the previous one again
  std::string match_;
  long index_ = -1;
  bool failing_ = false;
};

// The prompt and the match in `row`, the cursor on the matched text.
void DrawReverseSearch(Canvas& canvas, const Rect& row, const HistorySearch& search);

}  // namespace tiltops::console
