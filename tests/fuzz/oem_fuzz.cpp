// The OEM (sim/oem) and the orbit taken from its first state.
#include <stdexcept>

#include "fuzz_input.hpp"
#include "sim/oem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = tiltops::fuzz::Text(data, size);
  tiltops::fuzz::Refusable([&] {
    const tiltops::sim::Oem oem = tiltops::sim::ParseOem(text, "fuzz.oem");
    (void)tiltops::sim::OemToOrbitParams(oem, "fuzz.oem");
  });
  return 0;
}
