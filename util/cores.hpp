// Whether a helper thread has a core of its own: the output stages and the work computed
// ahead (docs/design.md, rule 1) run on threads only then, inline otherwise.
#pragma once

#include <pthread.h>
#include <sched.h>

#include <cstddef>
#include <string>
#include <thread>

namespace tiltops::util {

inline bool SecondCoreFree() { return std::thread::hardware_concurrency() >= 2; }

// Called first on a helper thread (an output stage, a lookahead, a block being made ready):
// names it (at most 15 characters shown by top -H and perf) and makes it SCHED_BATCH. A
// batch thread never preempts the thread that woke it: before this, 651 of the session
// thread's 752 context switches in a 4-day run came right after it woke a helper, which
// then ran on its core while the other had room; under perf it ran 82–92 % of the time in
// the first two simulated days (sched:sched_switch, cpu-clock). The helper still gets its
// full share of a core; only who runs first on a wake-up changes. Refused (never for
// SCHED_BATCH at priority 0 on Linux), the thread stays as it was.
inline void BecomeHelperThread(const std::string& name) {
  pthread_setname_np(pthread_self(), name.substr(0, 15).c_str());
#ifdef SCHED_BATCH
  sched_param param{};
  param.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_BATCH, &param);
#endif
}

// Asks for the cache lines of [p, p + bytes) ahead of their use: for what a thread on the
// other core wrote (a lookahead's next frame), or a slot about to be written (`for_write`).
inline void PrefetchLines(const void* p, size_t bytes, bool for_write = false) {
  const char* c = static_cast<const char*>(p);
  for (size_t b = 0; b < bytes; b += 64) {
    if (for_write) {
      __builtin_prefetch(c + b, 1);
    } else {
      __builtin_prefetch(c + b);
    }
  }
}

}  // namespace tiltops::util
