// Whether a helper thread has a core of its own: the output stages and the work computed
// ahead (docs/design.md, rule 1) run on threads only then, inline otherwise.
#pragma once

#include <pthread.h>
#include <sched.h>

#include <string>
#include <thread>

namespace tiltops::util {

inline bool SecondCoreFree() { return std::thread::hardware_concurrency() >= 2; }

// Called first on a helper thread (an output stage, a lookahead, a block being made ready):
// names it (at most 15 characters shown by top -H and perf) and makes it SCHED_BATCH. A
// batch thread never preempts the thread that woke it: before this, the session thread
// handing a helper its batch was preempted by it on its own core in about half of ~700
// hand-overs of a 4-day run, while the other core was idle, and lost 10–18 % of its time
// in the first two days (perf, sched:sched_switch). The helper still gets its full share
// of a core; only who runs first on a wake-up changes. Refused (never for SCHED_BATCH at
// priority 0 on Linux), the thread stays as it was.
inline void BecomeHelperThread(const std::string& name) {
  pthread_setname_np(pthread_self(), name.substr(0, 15).c_str());
#ifdef SCHED_BATCH
  sched_param param{};
  param.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_BATCH, &param);
#endif
}

}  // namespace tiltops::util
