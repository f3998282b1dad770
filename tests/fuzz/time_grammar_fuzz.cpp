// The one time grammar (util/time_grammar): durations, time tags, UTC dates.
#include <stdexcept>

#include "fuzz_input.hpp"
#include "util/time_grammar.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = tiltops::fuzz::Text(data, size);
  std::string why;
  (void)tiltops::util::TryParseDuration(text, why);
  (void)tiltops::util::TryParseUtc(text, why);
  tiltops::fuzz::Refusable([&] { (void)tiltops::util::ParseTimeTag(text, 3600.0); });
  (void)tiltops::util::QuoteForMessage(text);
  return 0;
}
