// Whether a helper thread has a core of its own: the output stages and the work computed
// ahead (docs/design.md, rule 1) run on threads only then, inline otherwise.
#pragma once

#include <thread>

namespace tiltops::util {

inline bool SecondCoreFree() { return std::thread::hardware_concurrency() >= 2; }

}  // namespace tiltops::util
