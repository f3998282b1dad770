// The instructor language (control/instructor_language): a fault line.
#include <stdexcept>

#include "control/instructor_language.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string line = tiltops::fuzz::Text(data, size);
  (void)tiltops::control::IsInstructorLine(line);
  tiltops::fuzz::Refusable([&] { (void)tiltops::control::ParseFaultLine(line, 600.0); });
  return 0;
}
