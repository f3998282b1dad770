// The scenario reader (scripting/scenario_value, scenario_reader, the schema): a scenario
// file's text evaluated in the sandbox and read field by field.
#include <stdexcept>

#include "fuzz_input.hpp"
#include "scripting/scenario_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = tiltops::fuzz::Text(data, size);
  tiltops::fuzz::Refusable([&] { (void)tiltops::scripting::LoadScenarioString(text, "fuzz.lua"); });
  return 0;
}
