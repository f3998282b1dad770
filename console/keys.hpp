// Keys as the console's handlers see them, independent of curses: a Unicode code point
// for a typed character, or one of the named keys below (above the Unicode range).
// terminal.cpp maps curses key codes to these; everything else is testable without a
// terminal.
#pragma once

namespace tiltops::console {

namespace key {
inline constexpr int kNone = -1;  // no key within the timeout
inline constexpr int kNamed = 0x110000;
inline constexpr int kUp = kNamed + 1;
inline constexpr int kDown = kNamed + 2;
inline constexpr int kLeft = kNamed + 3;
inline constexpr int kRight = kNamed + 4;
inline constexpr int kPageUp = kNamed + 5;
inline constexpr int kPageDown = kNamed + 6;
inline constexpr int kHome = kNamed + 7;
inline constexpr int kEnd = kNamed + 8;
inline constexpr int kBackspace = kNamed + 9;
inline constexpr int kDelete = kNamed + 10;
inline constexpr int kEnter = kNamed + 11;
inline constexpr int kEscape = kNamed + 12;
inline constexpr int kTab = kNamed + 13;
inline constexpr int kBackTab = kNamed + 14;
inline constexpr int kResize = kNamed + 15;
inline constexpr int kF1 = kNamed + 16;

// Control characters as typed (Ctrl-A = 1, ...).
constexpr int Ctrl(char c) { return c & 0x1f; }
}  // namespace key

// What a key handler did (htop's HandlerResult).
enum HandlerResult : unsigned {
  kIgnored = 0,
  kHandled = 1u << 0,
  kRedraw = 1u << 1,
  kResize = 1u << 2,
  kQuit = 1u << 3,
};
inline HandlerResult operator|(HandlerResult a, HandlerResult b) {
  return static_cast<HandlerResult>(static_cast<unsigned>(a) | static_cast<unsigned>(b));
}

}  // namespace tiltops::console
