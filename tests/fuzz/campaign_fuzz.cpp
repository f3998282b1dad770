// The campaign manifest (scripting/campaign_file): the file read, its runs expanded.
#include <stdexcept>

#include "fuzz_input.hpp"
#include "campaign/campaign_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = tiltops::fuzz::Text(data, size);
  tiltops::fuzz::Refusable([&] {
    const tiltops::campaign::Campaign c = tiltops::campaign::LoadCampaignString(text, "fuzz.lua");
    (void)tiltops::campaign::ExpandRuns(c);
  });
  return 0;
}
