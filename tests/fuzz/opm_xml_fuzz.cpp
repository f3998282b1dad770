// The OPM in its XML form: the XML reader (sim/xml_lite, expat) and the OPM built on it.
#include <stdexcept>

#include "fuzz_input.hpp"
#include "sim/opm.hpp"
#include "sim/xml_lite.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = tiltops::fuzz::Text(data, size);
  tiltops::fuzz::Refusable([&] { (void)tiltops::sim::ParseXml(text, "fuzz.xml"); });
  // ParseOpm takes a message starting with "<" as XML (the seeds do).
  tiltops::fuzz::Refusable([&] {
    const tiltops::sim::Opm opm = tiltops::sim::ParseOpm(text, "fuzz.xml");
    (void)tiltops::sim::OpmToOrbitParams(opm);
  });
  return 0;
}
