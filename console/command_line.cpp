#include "console/command_line.hpp"

#include <algorithm>
#include <map>
#include <sstream>

#include "console/keys.hpp"
#include "control/operator_language.hpp"
#include "sim/fault_spec.hpp"

namespace tiltops::console {
namespace {

std::vector<std::string> Words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

std::u32string U32(const std::string& s) { return DecodeUtf8(s); }
std::string U8(const std::u32string& s) {
  std::string out;
  for (char32_t c : s) AppendUtf8(out, c);
  return out;
}

// Keywords by the words before them.
std::vector<std::string> Keywords(const std::vector<std::string>& before, bool instructor) {
  static const std::map<std::string, std::vector<std::string>> kSecond = {
      {"hold", {"pivot", "pitch", "torquer", "all"}},
      {"release", {"pivot", "pitch", "torquer", "all"}},
      {"pivot", {"step", "pair"}},
      {"torquer", {"+", "-", "0", "auto", "manual"}},
      {"pitch", {"bias"}},
      {"schedule", {"pivot"}},
      {"proc", {"pause", "resume", "step", "abort"}},
      {"window", {"1h", "3h", "6h", "12h", "1d", "2d"}},
      {"warp", {"1", "10", "60", "600", "3000", "10000", "next"}},
  };
  if (before.empty()) {
    std::vector<std::string> all = control::OperatorCommandWords();
    for (const std::string& w : ConsoleCommandWords()) all.push_back(w);
    if (instructor) all.emplace_back("fault");  // the instructor language (control/instructor_language.hpp)
    return all;
  }
  if (instructor && before[0] == "fault") {
    if (before.size() == 1) {
      std::vector<std::string> kinds = {"clear", "list"};
      for (const sim::FaultKindInfo& k : sim::FaultKinds()) kinds.emplace_back(k.name);
      return kinds;
    }
    return before[1] == "clear" || before[1] == "list" ? std::vector<std::string>{} : std::vector<std::string>{"at", "for"};
  }
  if (before[0] == "insert") {
    // insert TIME COMMAND...: complete the command after the time.
    if (before.size() == 2) return {"pivot", "torquer", "pitch"};
    if (before.size() >= 3) return Keywords(std::vector<std::string>(before.begin() + 2, before.end()), false);
    return {};
  }
  if (before.size() == 1) {
    auto it = kSecond.find(before[0]);
    return it == kSecond.end() ? std::vector<std::string>{} : it->second;
  }
  if (before[0] == "schedule" && before.size() == 2) return {"auto", "off"};
  if (before[0] == "pivot" && before.size() >= 2 && before[1] == "pair") return {"rate", "tau", "at"};
  if (before[0] == "pivot" && before.size() == 3 && before[1] == "step") return {"at"};
  if (before[0] == "pitch" && before.size() == 3) return {"at"};
  if (before[0] == "torquer" && before.size() == 2 && before[1] != "auto" && before[1] != "manual") return {"at"};
  return {};
}

}  // namespace

std::vector<std::string> ConsoleCommandWords() { return {"help", "quit", "warp", "window", "rewind"}; }

std::vector<std::string> CompletionCandidates(const std::string& before_cursor, bool instructor) {
  std::vector<std::string> words = Words(before_cursor);
  std::string partial;
  if (!before_cursor.empty() && before_cursor.back() != ' ' && !words.empty()) {
    partial = words.back();
    words.pop_back();
  }
  std::vector<std::string> out;
  for (const std::string& k : Keywords(words, instructor)) {
    if (k.rfind(partial, 0) == 0) out.push_back(k);
  }
  return out;
}

void CommandLine::Open(const std::string& initial) {
  open_ = true;
  text_ = U32(initial);
  cursor_ = text_.size();
  history_pos_ = history_.size();
  error_.clear();
  candidates_.clear();
}

void CommandLine::StartReverseSearch() {
  reverse_search_.Start(text());
  candidates_.clear();
}

void CommandLine::OpenReverseSearch() {
  Open();
  StartReverseSearch();
  close_on_cancel_ = true;
}

void CommandLine::Close() {
  open_ = false;
  close_on_cancel_ = false;
  reverse_search_.Stop();
  text_.clear();
  cursor_ = 0;
  error_.clear();
  candidates_.clear();
}

std::string CommandLine::text() const { return U8(text_); }

void CommandLine::SetText(const std::string& text) {
  text_ = U32(text);
  cursor_ = text_.size();
}

void CommandLine::AddHistory(const std::string& line) {
  if (line.empty()) return;
  if (history_.empty() || history_.back() != line) history_.push_back(line);
  history_pos_ = history_.size();
}

void CommandLine::Edited() {
  error_.clear();
  candidates_.clear();
}

void CommandLine::Complete() {
  const std::string before = U8(text_.substr(0, cursor_));
  const std::vector<std::string> c = CompletionCandidates(before, instructor_);
  candidates_.clear();
  if (c.empty()) return;
  std::string partial;
  if (!before.empty() && before.back() != ' ') {
    const size_t sp = before.find_last_of(' ');
    partial = sp == std::string::npos ? before : before.substr(sp + 1);
  }
  std::string insert;
  if (c.size() == 1) {
    insert = c[0].substr(partial.size()) + " ";
  } else {
    // The longest common prefix, and the choices shown.
    std::string common = c[0];
    for (const std::string& s : c) {
      size_t k = 0;
      while (k < common.size() && k < s.size() && common[k] == s[k]) ++k;
      common.resize(k);
    }
    insert = common.substr(std::min(partial.size(), common.size()));
    candidates_ = c;
  }
  const std::u32string ins = U32(insert);
  text_.insert(cursor_, ins);
  cursor_ += ins.size();
  error_.clear();
}

CommandLine::Action CommandLine::HandleKey(int k) {
  if (reverse_search_.active()) {  // issue 11: Ctrl-R owns the keys until taken or cancelled
    const HistorySearch::Result r = reverse_search_.HandleKey(k, history_);
    if (r == HistorySearch::Result::kCancel && close_on_cancel_) return Action::kCancel;  // nothing left behind
    if (r == HistorySearch::Result::kTake) close_on_cancel_ = false;
    if (r != HistorySearch::Result::kNone) {
      SetText(r == HistorySearch::Result::kTake ? reverse_search_.taken() : reverse_search_.saved());
      if (k == key::kHome) cursor_ = 0;
      history_pos_ = history_.size();
      Edited();
    }
    return Action::kNone;
  }
  switch (k) {
    case key::Ctrl('r'): StartReverseSearch(); return Action::kNone;
    case key::kEnter: return Action::kSubmit;
    case key::kEscape:
    case key::Ctrl('c'): return Action::kCancel;
    case key::kTab: Complete(); return Action::kNone;
    case key::kLeft:
    case key::Ctrl('b'):
      if (cursor_ > 0) --cursor_;
      return Action::kNone;
    case key::kRight:
    case key::Ctrl('f'):
      if (cursor_ < text_.size()) ++cursor_;
      return Action::kNone;
    case key::kHome:
    case key::Ctrl('a'): cursor_ = 0; return Action::kNone;
    case key::kEnd:
    case key::Ctrl('e'): cursor_ = text_.size(); return Action::kNone;
    case key::kBackspace:
      if (cursor_ > 0) {
        text_.erase(--cursor_, 1);
        Edited();
      } else if (text_.empty()) {
        return Action::kCancel;  // backspace on an empty line closes it, as in vi
      }
      return Action::kNone;
    case key::kDelete:
    case key::Ctrl('d'):
      if (cursor_ < text_.size()) text_.erase(cursor_, 1);
      Edited();
      return Action::kNone;
    case key::Ctrl('u'):
      text_.erase(0, cursor_);
      cursor_ = 0;
      Edited();
      return Action::kNone;
    case key::Ctrl('k'):
      text_.erase(cursor_);
      Edited();
      return Action::kNone;
    case key::Ctrl('w'): {
      size_t b = cursor_;
      while (b > 0 && text_[b - 1] == U' ') --b;
      while (b > 0 && text_[b - 1] != U' ') --b;
      text_.erase(b, cursor_ - b);
      cursor_ = b;
      Edited();
      return Action::kNone;
    }
    case key::kUp:
    case key::Ctrl('p'): {
      // vim's : history: only the lines that begin with what was typed before browsing.
      if (history_pos_ == history_.size()) typed_ = text_;
      const std::string prefix = U8(typed_);
      for (size_t i = history_pos_; i > 0; --i) {
        if (history_[i - 1].rfind(prefix, 0) != 0) continue;
        history_pos_ = i - 1;
        text_ = U32(history_[history_pos_]);
        cursor_ = text_.size();
        Edited();
        break;
      }
      return Action::kNone;
    }
    case key::kDown:
    case key::Ctrl('n'): {
      if (history_pos_ >= history_.size()) return Action::kNone;
      const std::string prefix = U8(typed_);
      size_t i = history_pos_ + 1;
      while (i < history_.size() && history_[i].rfind(prefix, 0) != 0) ++i;
      history_pos_ = i;
      text_ = i == history_.size() ? typed_ : U32(history_[i]);
      cursor_ = text_.size();
      Edited();
      return Action::kNone;
    }
    default:
      if (k >= 0x20 && k < key::kNamed && k != 0x7f) {
        text_.insert(cursor_++, 1, static_cast<char32_t>(k));
        Edited();
      }
      return Action::kNone;
  }
}

void DrawCommandLine(Canvas& canvas, const Rect& row, const Rect& above, const CommandLine& line, const Glyphs& g) {
  if (row.empty()) return;
  canvas.Fill(row, U' ', Style::kInput);
  if (line.reverse_search().active()) {
    DrawReverseSearch(canvas, row, line.reverse_search());
    return;
  }
  const std::u32string text = DecodeUtf8(line.text());
  const int avail = row.w - 2;  // the prompt and the cursor cell at the end
  const int cur = line.cursor();
  // Scroll horizontally to keep the cursor in view.
  const int first = std::max(0, cur - avail + 1);
  canvas.PutChar(row.x, row.y, line.prompt(), Style::kInput);
  for (int i = 0; i < avail && first + i < static_cast<int>(text.size()); ++i) {
    canvas.PutChar(row.x + 1 + i, row.y, text[static_cast<size_t>(first + i)], Style::kInput);
  }
  const int cx = row.x + 1 + (cur - first);
  const char32_t under = cur < static_cast<int>(text.size()) ? text[static_cast<size_t>(cur)] : U' ';
  canvas.PutChar(cx, row.y, under, Style::kTitleFocus);
  if (above.empty()) return;
  if (!line.error().empty()) {
    canvas.Fill(above, U' ', Style::kError);
    canvas.Put(above.x, above.y, Fit(std::string(" ") + g.fail + " " + line.error(), above.w, g.utf8), Style::kError,
               above.w);
  } else if (!line.candidates().empty()) {
    std::string s = " Tab:";
    for (const std::string& c : line.candidates()) s += "  " + c;
    canvas.Fill(above, U' ', Style::kDim);
    canvas.Put(above.x, above.y, Fit(s, above.w, g.utf8), Style::kDim, above.w);
  }
}

}  // namespace tiltops::console
