// The OPM in its KVN form (sim/opm), and the orbit taken from it.
#include <stdexcept>

#include "fuzz_input.hpp"
#include "sim/opm.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = tiltops::fuzz::Text(data, size);
  tiltops::fuzz::Refusable([&] {
    const tiltops::sim::Opm opm = tiltops::sim::ParseOpm(text, "fuzz.opm");
    (void)tiltops::sim::OpmToOrbitParams(opm);
    if (opm.has_keplerian) (void)tiltops::sim::OpmElementsFromKeplerian(opm);
  });
  return 0;
}
