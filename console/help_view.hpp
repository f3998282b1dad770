// `?`: every key of the console and every command of the operator language, in one
// scrollable page. The key map here is the one console_app.cpp dispatches (a test checks
// that every binding is listed and every operator command is explained).
#pragma once

#include <string>
#include <vector>

#include "console/canvas.hpp"

namespace tiltops::console {

struct KeyBinding {
  std::string keys;    // as shown, e.g. "Space", "+ =", "Tab Shift-Tab"
  std::string action;
};
const std::vector<KeyBinding>& KeyBindings();
const std::vector<KeyBinding>& CommandLineBindings();

std::vector<std::string> HelpLines(bool instructor);
// Returns the first line shown (the scroll, clamped to the page).
int DrawHelp(Canvas& canvas, const Rect& r, const std::vector<std::string>& lines, int scroll, const Glyphs& g);

}  // namespace tiltops::console
