// Peak resident set size of this process, for summary.json, the benchmarks and the
// long-run memory test.
#pragma once

namespace tiltops::control {

// The resident set's high-water mark, MB: since the process started, or since the last
// ResetPeakRss() (Linux's VmHWM; getrusage's maximum where /proc is not there). NaN when
// unavailable.
double PeakRssMegabytes();
// Starts the high-water mark again from the current resident set (Linux's
// /proc/self/clear_refs "5"), so that a benchmark reports its own peak and not an earlier
// one's. False where the kernel does not offer it (the mark then stays the process's).
bool ResetPeakRss();
// Current resident set size (/proc/self/statm), MB; NaN when unavailable.
double CurrentRssMegabytes();

}  // namespace tiltops::control
