// The only code that talks to curses (htop's CRT): an RAII guard that sets the terminal
// up (locale, cbreak, noecho, keypad, ESC delay 25 ms, hidden cursor, colours) and
// restores it on every exit path, key input with a timeout (never blocking the
// simulation), and drawing a Canvas. Everything it shows comes from a Canvas.
#pragma once

#include "console/canvas.hpp"
#include "console/keys.hpp"

namespace tiltops::console {

class Terminal {
 public:
  // Throws std::invalid_argument when stdin/stdout is not a terminal.
  static void CheckAvailable();
  // Throws std::runtime_error when curses cannot start (and as CheckAvailable).
  Terminal();
  ~Terminal();  // endwin(): the terminal is restored however the console ends
  Terminal(const Terminal&) = delete;
  Terminal& operator=(const Terminal&) = delete;

  // True when the locale is UTF-8 (braille charts, box drawing); ASCII otherwise.
  bool utf8() const { return utf8_; }
  int width() const;
  int height() const;
  // A key, or key::kNone after timeout_ms (0: poll, <0: wait). key::kResize after a
  // terminal resize (the size is updated).
  int ReadKey(int timeout_ms);
  void Draw(const Canvas& canvas);
  // The next Draw repaints everything (after a resize or Ctrl-L).
  void Invalidate();
  // Restores the terminal now (idempotent; the destructor calls it).
  void Restore();

 private:
  bool utf8_ = false;
  bool active_ = false;
  bool colors_ = false;
  bool repaint_ = true;
  void* screen_ = nullptr;  // SCREEN*
};

// True when the C library's locale (after setlocale(LC_ALL, "")) is UTF-8.
bool LocaleIsUtf8();

}  // namespace tiltops::console
