// The whole screen for one frame: every panel at its place in the layout, then the
// status line or the : command line, then the help page or a dialog over it. The console
// calls it once per frame; tests call it to see the screen as text without a terminal.
#pragma once

#include <array>
#include <string>

#include "console/canvas.hpp"
#include "console/command_line.hpp"
#include "console/dialog_view.hpp"
#include "console/layout.hpp"
#include "console/view_model.hpp"

namespace tiltops::console {

struct ScreenOverlay {
  const CommandLine* line = nullptr;    // drawn when open
  bool help = false;
  int help_scroll = 0;
  bool limits = false;                  // issue 28: the Limits view
  int limits_selected = 0;
  const DialogModel* dialog = nullptr;  // drawn when set
  std::string message;                  // the status line's message (else the key hints)
  bool message_error = false;
};

// Rows per panel and how many fit, for the operator's scroll limits.
struct PanelMetrics {
  std::array<int, kPanelCount> rows{}, visible{};
  std::array<int, kPanelCount> selected{-1, -1, -1, -1, -1};  // the row Enter shows (index into the view model's rows)
  int help_scroll = 0;  // clamped
};

PanelMetrics DrawScreen(Canvas& canvas, const Layout& layout, const ViewModel& vm, const UiState& ui,
                        const ScreenOverlay& overlay);
void DrawStatusLine(Canvas& canvas, const Rect& r, const std::string& message, bool error, const Glyphs& g);

}  // namespace tiltops::console
