// Text that tiltops writes into a gnuplot script, quoted by gnuplot's own rules. Every
// generator of a .gp file (plot/, the campaign figures, forecast) goes through these.
//
// gnuplot runs `...` as a shell command inside double-quoted strings and on bare command
// lines, expands @name macros, cuts a line at '#', and a newline ends a command; it scans
// a line for these before it parses it, and that scanner can lose track of quotes (around
// a doubled '' next to a closing quote, or a "'"). So:
//   GnuplotString: any text (a title, a label, a name from a file) as a string expression
//                  of single-quoted pieces joined by '.'; each of ' " ` @ # \ and each
//                  control character (newline, tab, ...) is a piece of its own, an octal
//                  escape in double quotes such as "\047": no quote, backquote, @ or # is
//                  ever written as itself. A NUL byte is refused.
//   GnuplotPath:   a file name (set output, plot, cd, load and set print all take a string
//                  expression) the same way; a control character is refused: a file name
//                  with a newline is not one gnuplot, the shell or a user can be expected
//                  to handle.
//   GnuplotComment: text after '#': control characters shown as '?', and never a trailing
//                  backslash (which would continue the comment onto the next command).
#pragma once

#include <string>
#include <string_view>

#include "util/child_process.hpp"

namespace tiltops::util {

// Throws std::invalid_argument for a NUL byte.
std::string GnuplotString(std::string_view text);
// Throws std::invalid_argument "<what> <path>: ..." for a control character or a NUL byte.
std::string GnuplotPath(std::string_view path, std::string_view what);
std::string GnuplotComment(std::string_view text);

// `gnuplot script` as a child without a shell (util::RunCaptured), in `cwd` if given.
ChildResult RunGnuplot(const std::string& script, const std::string& cwd = "");

}  // namespace tiltops::util
