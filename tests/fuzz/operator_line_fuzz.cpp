// The operator language (control/operator_language): a typed line, an answer line, a time tag.
#include <stdexcept>

#include "control/operator_language.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string line = tiltops::fuzz::Text(data, size);
  tiltops::fuzz::Refusable([&] { tiltops::control::ValidateOperatorLine(line); });
  tiltops::fuzz::Refusable([&] { (void)tiltops::control::ParseAnswerLine(line); });
  tiltops::fuzz::Refusable([&] { (void)tiltops::control::ParseTimeTag(line, 100.0); });
  return 0;
}
