// What every fuzz target shares: the input as text, and the one outcome a parser may have
// besides success, std::invalid_argument (bad input, named). Anything else (another
// exception, a crash, a leak, a hang, an allocation over -rss_limit_mb) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace tiltops::fuzz {

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs f; a std::invalid_argument is an accepted outcome (its message must name something).
template <typename F>
void Refusable(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    if (e.what()[0] == '\0') __builtin_trap();  // a refusal that says nothing
  }
}

}  // namespace tiltops::fuzz
