// Reading a procedure or test file's text (the checker and the test runner share it).
#pragma once

#include <string>

namespace tiltops::scripting {

// The whole file, bytes as they are. Throws std::invalid_argument
//   "procedures/x.lua: cannot open (no such file?)"
std::string ReadSourceFile(const std::string& path);

}  // namespace tiltops::scripting
