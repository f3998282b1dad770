#include "console/history_search.hpp"

#include <algorithm>
#include <cctype>

#include "console/canvas.hpp"
#include "console/keys.hpp"
#include "console/search.hpp"

namespace tiltops::console {

void HistorySearch::Start(std::string saved) {
  active_ = true;
  saved_ = std::move(saved);
  pattern_.clear();
  match_.clear();
  index_ = -1;
  failing_ = false;
}

long HistorySearch::Find(const std::vector<std::string>& history, long from, const std::string& skip_text) const {
  for (long i = std::min(from, static_cast<long>(history.size()) - 1); i >= 0; --i) {
    const std::string& h = history[static_cast<size_t>(i)];
    if (h != skip_text && ContainsIgnoringCase(h, pattern_)) return i;
  }
  return -1;
}

void HistorySearch::Research(const std::vector<std::string>& history, long from, const std::string& skip_text) {
  const long found = Find(history, from, skip_text);
  if (found < 0) {
    failing_ = true;  // the last match stays on the line, as readline's
    return;
  }
  failing_ = false;
  index_ = found;
  match_ = history[static_cast<size_t>(found)];
}

HistorySearch::Result HistorySearch::HandleKey(int k, const std::vector<std::string>& history) {
  if (!active_) return Result::kNone;
  const long newest = static_cast<long>(history.size()) - 1;
  switch (k) {
    case key::kEnter:
    case key::kLeft:
    case key::kRight:
    case key::kHome:
    case key::kEnd:
      active_ = false;
      if (!pattern_.empty()) last_pattern_ = pattern_;
      return Result::kTake;
    case key::kEscape:
    case key::Ctrl('g'):
    case key::Ctrl('c'):
      active_ = false;
      return Result::kCancel;
    case key::Ctrl('r'):
      if (pattern_.empty()) {
        if (last_pattern_.empty()) return Result::kNone;
        pattern_ = last_pattern_;
        Research(history, newest, {});
      } else {
        // Older than the match shown; a line equal to it is no new match.
        Research(history, index_ < 0 ? newest : index_ - 1, index_ < 0 ? std::string() : match_);
      }
      return Result::kNone;
    case key::kBackspace:
      if (!pattern_.empty()) {
        // Remove one UTF-8 character, then search again from the newest line.
        size_t n = pattern_.size() - 1;
        while (n > 0 && (static_cast<unsigned char>(pattern_[n]) & 0xC0) == 0x80) --n;
        pattern_.resize(n);
        if (pattern_.empty()) {
          index_ = -1;
          match_.clear();
          failing_ = false;
        } else {
          Research(history, newest, {});
        }
      }
      return Result::kNone;
    default:
      if (k >= 0x20 && k < key::kNamed && k != 0x7f) {
        AppendUtf8(pattern_, static_cast<char32_t>(k));
        // Narrowing: the match shown still counts if it contains the longer pattern.
        Research(history, index_ < 0 ? newest : index_, {});
      }
      return Result::kNone;
  }
}

size_t HistorySearch::match_offset() const {
  if (index_ < 0 || pattern_.empty()) return std::string::npos;
  const std::string& s = match_;
  for (size_t i = 0; i + pattern_.size() <= s.size(); ++i) {
    bool same = true;
    for (size_t j = 0; j < pattern_.size() && same; ++j) {
      same = std::tolower(static_cast<unsigned char>(s[i + j])) == std::tolower(static_cast<unsigned char>(pattern_[j]));
    }
    if (same) return i;
  }
  return std::string::npos;
}

std::string HistorySearch::Prompt() const {
  return std::string(failing_ ? "(failing reverse-i-search)'" : "(reverse-i-search)'") + pattern_ + "': ";
}

void DrawReverseSearch(Canvas& canvas, const Rect& row, const HistorySearch& search) {
  const std::u32string prompt = DecodeUtf8(search.Prompt());
  const std::u32string text = DecodeUtf8(search.shown());
  const size_t at_byte = search.match_offset();
  const int cur = static_cast<int>(at_byte == std::string::npos ? text.size()
                                                                 : DecodeUtf8(search.shown().substr(0, at_byte)).size());
  const int plen = static_cast<int>(prompt.size());
  const Style prompt_style = search.failing() ? Style::kError : Style::kInput;
  for (int i = 0; i < plen && i < row.w; ++i) canvas.PutChar(row.x + i, row.y, prompt[static_cast<size_t>(i)], prompt_style);
  const int avail = row.w - plen - 1;
  if (avail <= 0) return;
  const int first = std::max(0, cur - avail + 1);  // keep the cursor in view
  for (int i = 0; i < avail && first + i < static_cast<int>(text.size()); ++i) {
    canvas.PutChar(row.x + plen + i, row.y, text[static_cast<size_t>(first + i)], Style::kInput);
  }
  const char32_t under = cur < static_cast<int>(text.size()) ? text[static_cast<size_t>(cur)] : U' ';
  canvas.PutChar(row.x + plen + (cur - first), row.y, under, Style::kTitleFocus);
}

}  // namespace tiltops::console
