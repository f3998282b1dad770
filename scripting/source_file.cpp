#include "scripting/source_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tiltops::scripting {

std::string ReadSourceFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open (no such file?)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace tiltops::scripting
