// The one check for every string that becomes a file name or a path (issue 26).
//
// A plain name (a campaign run id, a scenario or station name in a file name) is one path
// component: not empty, at most 255 bytes, not "." or "..", no '/', no NUL, no control
// character. A path (an input file, an output folder) has no NUL (a C API would stop there
// and open another file than the one shown) and no control character. An output folder is
// never an input of the same command: not one of its input files, holding none of them under
// a name the command writes, and (a branch) never its parent run folder or inside it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tiltops::util {

inline constexpr std::size_t kMaxNameBytes = 255;

// Throws std::invalid_argument "WHAT: ...: got 'VALUE'" (EchoValue) unless `name` is plain.
void CheckPlainName(std::string_view name, std::string_view what);
// Whether `name` is plain (no throw).
bool IsPlainName(std::string_view name);

// Throws std::invalid_argument "WHAT: ..." when `path` is empty or holds NUL or a control character.
void CheckPathText(std::string_view path, std::string_view what);

struct NamedInput {
  std::string what;  // "--operator", "scenario", ...
  std::string path;  // empty: not given
};

// The output folder `out` of a command (given as `option`, "--out") against its inputs:
// refused when `out` is one of the input files, or when an input lies at out/NAME for a
// NAME in `written` (a file the command writes there). `parent_run`, when not empty, is a
// run folder the command reads (a branch's parent): `out` may be neither it nor inside it.
void CheckOutputFolder(const std::string& out, std::string_view option, const std::vector<NamedInput>& inputs,
                       const std::vector<std::string>& written, const std::string& parent_run = {});

// An output file `out` (a CSV, a figure) is none of the command's input files.
void CheckOutputFile(const std::string& out, std::string_view option, const std::vector<NamedInput>& inputs);

}  // namespace tiltops::util
