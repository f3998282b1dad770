// A modal box in the middle of the screen: confirmations (a command that could harm the
// spacecraft, quitting with a procedure running, aborting it) and the procedure's
// ask/confirm prompts. The simulation keeps running behind it.
#pragma once

#include <string>
#include <vector>

#include "console/canvas.hpp"

namespace tiltops::console {

struct DialogModel {
  std::string title;
  std::string text;
  bool input = false;          // a text answer (ask) rather than y/n
  std::string answer;          // typed so far
  std::vector<std::string> choices;  // ask's allowed answers, shown above the field (Tab cycles)
  std::string footer;          // "[y] yes  [n] no", "Enter answers, Esc later"
  Style style = Style::kWarn;  // of the frame and the title
};

std::vector<std::string> WrapText(const std::string& text, int width);
// "one of: east | west" (empty without choices).
std::string ChoicesLine(const std::vector<std::string>& choices);
// The choice after (step +1) or before (-1) `answer` in `choices`; the first (last) when
// `answer` is none of them. `answer` when there are no choices.
std::string NextChoice(const std::vector<std::string>& choices, const std::string& answer, int step);
void DrawDialog(Canvas& canvas, const Rect& screen, const DialogModel& d, const Glyphs& g);

}  // namespace tiltops::console
