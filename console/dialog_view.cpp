#include "console/dialog_view.hpp"

#include <algorithm>
#include <sstream>

namespace tiltops::console {

std::vector<std::string> WrapText(const std::string& text, int width) {
  std::vector<std::string> lines;
  std::istringstream paragraphs(text);
  for (std::string para; std::getline(paragraphs, para);) {
    std::istringstream words(para);
    std::string line;
    for (std::string w; words >> w;) {
      while (Columns(w) > width) {  // a word longer than the line: cut it
        if (!line.empty()) {
          lines.push_back(line);
          line.clear();
        }
        lines.push_back(Clip(w, width));
        w = w.substr(Clip(w, width).size());
      }
      if (line.empty()) {
        line = w;
      } else if (Columns(line) + 1 + Columns(w) <= width) {
        line += " " + w;
      } else {
        lines.push_back(line);
        line = w;
      }
    }
    lines.push_back(line);
  }
  return lines;
}

std::string ChoicesLine(const std::vector<std::string>& choices) {
  std::string line;
  for (const std::string& c : choices) line += (line.empty() ? "one of: " : " | ") + c;
  return line;
}

std::string NextChoice(const std::vector<std::string>& choices, const std::string& answer, int step) {
  if (choices.empty()) return answer;
  const auto it = std::find(choices.begin(), choices.end(), answer);
  const int n = static_cast<int>(choices.size());
  if (it == choices.end()) return step >= 0 ? choices.front() : choices.back();
  const int i = static_cast<int>(it - choices.begin());
  return choices[static_cast<size_t>(((i + step) % n + n) % n)];
}

void DrawDialog(Canvas& canvas, const Rect& screen, const DialogModel& d, const Glyphs& g) {
  const int w = std::min(screen.w - 2, 72);
  if (w < 20) return;
  std::vector<std::string> lines = WrapText(d.text, w - 4);
  if (!d.choices.empty()) {
    lines.emplace_back();
    for (const std::string& l : WrapText(ChoicesLine(d.choices), w - 4)) lines.push_back(l);
  }
  const int h = std::min(screen.h, static_cast<int>(lines.size()) + 4 + (d.input ? 2 : 0));
  const Rect box{screen.x + (screen.w - w) / 2, screen.y + std::max(0, (screen.h - h) / 2), w, h};
  canvas.Fill(box, U' ', Style::kNormal);
  const char* h_line = g.hline;
  const char* v_line = g.vline;
  for (int x = box.x; x < box.right(); ++x) {
    canvas.Put(x, box.y, h_line, d.style, 1);
    canvas.Put(x, box.bottom() - 1, h_line, d.style, 1);
  }
  for (int y = box.y; y < box.bottom(); ++y) {
    canvas.Put(box.x, y, v_line, d.style, 1);
    canvas.Put(box.right() - 1, y, v_line, d.style, 1);
  }
  if (g.utf8) {
    canvas.PutChar(box.x, box.y, U'┌', d.style);
    canvas.PutChar(box.right() - 1, box.y, U'┐', d.style);
    canvas.PutChar(box.x, box.bottom() - 1, U'└', d.style);
    canvas.PutChar(box.right() - 1, box.bottom() - 1, U'┘', d.style);
  }
  canvas.Put(box.x + 2, box.y, " " + d.title + " ", d.style, w - 4);
  int y = box.y + 1;
  for (const std::string& l : lines) {
    if (y >= box.bottom() - 3) break;
    canvas.Put(box.x + 2, y++, l, Style::kNormal, w - 4);
  }
  if (d.input && y + 1 < box.bottom() - 2) {
    ++y;
    const std::string field = "> " + d.answer;
    canvas.Fill({box.x + 2, y, w - 4, 1}, U' ', Style::kInput);
    canvas.Put(box.x + 2, y, Clip(field, w - 5), Style::kInput, w - 5);
    canvas.PutChar(box.x + 2 + std::min(Columns(field), w - 5), y, U' ', Style::kTitleFocus);
  }
  canvas.Put(box.x + 2, box.bottom() - 2, Fit(d.footer, w - 4, g.utf8), Style::kKey, w - 4);
}

}  // namespace tiltops::console
