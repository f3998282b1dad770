#include "console/terminal.hpp"

#include <langinfo.h>
#include <unistd.h>

#include <algorithm>
#include <clocale>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <cwchar>

#ifndef _XOPEN_SOURCE_EXTENDED
#define _XOPEN_SOURCE_EXTENDED 1
#endif
#ifndef NCURSES_WIDECHAR
#define NCURSES_WIDECHAR 1
#endif
#include <ncursesw/ncurses.h>

namespace tiltops::console {
namespace {

// One colour pair per style; attributes for terminals without colour.
struct StyleAttr {
  short fg, bg;
  attr_t attr;       // with colours
  attr_t mono;       // without
};

constexpr short kDefault = -1;

StyleAttr AttrOf(Style s) {
  switch (s) {
    case Style::kNormal: return {kDefault, kDefault, A_NORMAL, A_NORMAL};
    case Style::kDim: return {COLOR_CYAN, kDefault, A_DIM, A_DIM};
    case Style::kBold: return {kDefault, kDefault, A_BOLD, A_BOLD};
    case Style::kTitle: return {COLOR_BLUE, kDefault, A_BOLD, A_BOLD};
    case Style::kTitleFocus: return {COLOR_BLACK, COLOR_CYAN, A_BOLD, A_REVERSE | A_BOLD};
    case Style::kHeader: return {COLOR_WHITE, COLOR_BLUE, A_BOLD, A_REVERSE};
    case Style::kGood: return {COLOR_GREEN, kDefault, A_NORMAL, A_NORMAL};
    case Style::kWarn: return {COLOR_YELLOW, kDefault, A_BOLD, A_BOLD};
    case Style::kAlarm: return {COLOR_WHITE, COLOR_RED, A_BOLD, A_REVERSE | A_BOLD};
    case Style::kCaution: return {COLOR_BLACK, COLOR_YELLOW, A_BOLD, A_BOLD | A_UNDERLINE};
    case Style::kEst: return {COLOR_YELLOW, kDefault, A_BOLD, A_BOLD};
    case Style::kRef: return {COLOR_CYAN, kDefault, A_NORMAL, A_NORMAL};
    case Style::kTruth: return {COLOR_MAGENTA, kDefault, A_NORMAL, A_UNDERLINE};
    case Style::kOperator: return {COLOR_MAGENTA, kDefault, A_BOLD, A_BOLD};
    case Style::kSelected: return {COLOR_BLACK, COLOR_YELLOW, A_BOLD, A_REVERSE | A_BOLD};
    case Style::kInput: return {kDefault, kDefault, A_NORMAL, A_NORMAL};
    case Style::kError: return {COLOR_RED, kDefault, A_BOLD, A_BOLD};
    case Style::kKey: return {COLOR_GREEN, kDefault, A_BOLD, A_BOLD};
    case Style::kCount: break;
  }
  return {kDefault, kDefault, A_NORMAL, A_NORMAL};
}

int MapKey(int status, wint_t ch) {
  if (status == KEY_CODE_YES) {
    switch (ch) {
      case KEY_UP: return key::kUp;
      case KEY_DOWN: return key::kDown;
      case KEY_LEFT: return key::kLeft;
      case KEY_RIGHT: return key::kRight;
      case KEY_PPAGE: return key::kPageUp;
      case KEY_NPAGE: return key::kPageDown;
      case KEY_HOME: return key::kHome;
      case KEY_END: return key::kEnd;
      case KEY_BACKSPACE: return key::kBackspace;
      case KEY_DC: return key::kDelete;
      case KEY_ENTER: return key::kEnter;
      case KEY_BTAB: return key::kBackTab;
      case KEY_RESIZE: return key::kResize;
      case KEY_F(1): return key::kF1;
      default: return key::kNone;
    }
  }
  switch (ch) {
    case '\n':
    case '\r': return key::kEnter;
    case '\t': return key::kTab;
    case 27: return key::kEscape;
    case 127:
    case 8: return key::kBackspace;
    default: return static_cast<int>(ch);
  }
}

}  // namespace

bool LocaleIsUtf8() {
  const char* cs = nl_langinfo(CODESET);
  return cs != nullptr && (std::strcmp(cs, "UTF-8") == 0 || std::strcmp(cs, "utf8") == 0);
}

void Terminal::CheckAvailable() {
  if (isatty(STDIN_FILENO) == 0 || isatty(STDOUT_FILENO) == 0) {
    throw std::invalid_argument("console: needs a terminal (without one: tiltops run, see tiltops --help)");
  }
}

Terminal::Terminal() {
  CheckAvailable();
  std::setlocale(LC_ALL, "");
  utf8_ = LocaleIsUtf8();
  SCREEN* s = newterm(nullptr, stdout, stdin);
  if (s == nullptr) {
    const char* term = std::getenv("TERM");
    throw std::runtime_error(std::string("cannot start the terminal (TERM=") + (term ? term : "unset") + ")");
  }
  screen_ = s;
  set_term(s);
  active_ = true;
  cbreak();
  noecho();
  nonl();
  keypad(stdscr, TRUE);
  set_escdelay(25);
  curs_set(0);
  leaveok(stdscr, TRUE);
  scrollok(stdscr, FALSE);
  if (has_colors()) {
    start_color();
    use_default_colors();
    colors_ = true;
    for (int i = 0; i < static_cast<int>(Style::kCount); ++i) {
      const StyleAttr a = AttrOf(static_cast<Style>(i));
      init_pair(static_cast<short>(i + 1), a.fg, a.bg);
    }
  }
}

Terminal::~Terminal() { Restore(); }

void Terminal::Restore() {
  if (!active_) return;
  active_ = false;
  curs_set(1);
  endwin();
  delscreen(static_cast<SCREEN*>(screen_));
  screen_ = nullptr;
  std::fflush(stdout);
}

int Terminal::width() const { return active_ ? COLS : 0; }
int Terminal::height() const { return active_ ? LINES : 0; }

int Terminal::ReadKey(int timeout_ms) {
  if (!active_) return key::kNone;
  timeout(timeout_ms);
  wint_t ch = 0;
  const int status = get_wch(&ch);
  if (status == ERR) return key::kNone;
  const int k = MapKey(status, ch);
  if (k == key::kResize) repaint_ = true;
  return k;
}

void Terminal::Invalidate() { repaint_ = true; }

void Terminal::Draw(const Canvas& canvas) {
  if (!active_) return;
  if (repaint_) {
    // After a resize stdscr keeps what the old size had: start from blanks, and have
    // the terminal cleared too.
    erase();
    clearok(curscr, TRUE);
    repaint_ = false;
  }
  const int h = std::min(canvas.height(), LINES), w = std::min(canvas.width(), COLS);
  std::wstring run;
  for (int y = 0; y < h; ++y) {
    int x = 0;
    while (x < w) {
      const Style style = canvas.at(x, y).style;
      const int x0 = x;
      run.clear();
      while (x < w && canvas.at(x, y).style == style) {
        char32_t c = canvas.at(x, y).ch;
        if (!utf8_ && c > 0x7e) c = U'?';
        run += static_cast<wchar_t>(c);
        ++x;
      }
      const StyleAttr a = AttrOf(style);
      attr_set(colors_ ? a.attr : a.mono, colors_ ? static_cast<short>(static_cast<int>(style) + 1) : 0, nullptr);
      // At the bottom-right cell curses cannot advance the cursor and returns ERR, but
      // the cell is written (scrollok is off: nothing scrolls).
      mvaddnwstr(y, x0, run.c_str(), static_cast<int>(run.size()));
    }
  }
  attr_set(A_NORMAL, 0, nullptr);
  wnoutrefresh(stdscr);
  doupdate();
}

}  // namespace tiltops::console
