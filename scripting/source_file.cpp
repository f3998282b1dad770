#include "scripting/source_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "util/input_file.hpp"

namespace tiltops::scripting {

std::string ReadSourceFile(const std::string& path) {
  return util::ReadInputFile(path, util::input::kProcedure);  // issue 26: the one reader
}

}  // namespace tiltops::scripting
