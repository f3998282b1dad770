// The operator command line (`:`): the same language as --operator files (control/
// operator_language.hpp), with history (Up/Down), completion of command names and their
// keywords (Tab), line editing, and an error shown in place after a bad command, which
// leaves the line open to be corrected. A few console-only words (help, quit, warp,
// window) change the view, never the session.
#pragma once

#include <string>
#include <vector>

#include "console/canvas.hpp"
#include "console/history_search.hpp"

namespace tiltops::console {

// Console-only words of the : line (not recorded; they do not change the session).
std::vector<std::string> ConsoleCommandWords();
// What Tab may complete the last (partial) word of `before_cursor` to: every command of the
// station's role (an instructor's `fault` lines too).
std::vector<std::string> CompletionCandidates(const std::string& before_cursor, bool instructor = false);

class CommandLine {
 public:
  enum class Action { kNone, kSubmit, kCancel };

  explicit CommandLine(char32_t prompt = U':') : prompt_(prompt) {}
  bool open() const { return open_; }
  char32_t prompt() const { return prompt_; }
  void Open(const std::string& initial = {});
  void Close();
  // Edits the line; kSubmit on Enter (the text stays until Close), kCancel on Esc.
  Action HandleKey(int key);

  std::string text() const;
  void SetText(const std::string& text);
  int cursor() const { return static_cast<int>(cursor_); }
  // Shown in place until the next edit.
  void SetError(const std::string& error) { error_ = error; }
  const std::string& error() const { return error_; }
  const std::vector<std::string>& candidates() const { return candidates_; }
  void AddHistory(const std::string& line);
  const std::vector<std::string>& history() const { return history_; }
  // Ctrl-R (issue 11): the reverse incremental search of the history (history_search.hpp).
  void StartReverseSearch();
  // Ctrl-R from normal mode: the line opens for the search alone, and Esc closes it again
  // (no empty : line left behind).
  void OpenReverseSearch();
  // Tab completes the instructor's commands too.
  void set_instructor(bool on) { instructor_ = on; }
  const HistorySearch& reverse_search() const { return reverse_search_; }

 private:
  void Complete();
  void Edited();

  char32_t prompt_;
  bool open_ = false;
  std::u32string text_;
  size_t cursor_ = 0;
  std::vector<std::string> history_;
  size_t history_pos_ = 0;  // == history_.size(): the line being typed
  std::u32string typed_;    // the line being typed while browsing the history
  std::string error_;
  std::vector<std::string> candidates_;
  HistorySearch reverse_search_;
  bool close_on_cancel_ = false;  // OpenReverseSearch: a cancelled search closes the line
  bool instructor_ = false;
};

// The line in `row` (":" text, the cursor as a highlighted cell), its error or the
// completion candidates in `above` (the row above, drawn over the panel there).
void DrawCommandLine(Canvas& canvas, const Rect& row, const Rect& above, const CommandLine& line, const Glyphs& g);

}  // namespace tiltops::console
