// The main thread's heap on transparent huge pages (docs/design.md, "The per-frame hot path").
//
// On the project machine (a virtual machine) the first touch of a 4-KiB page costs about
// 10–17 µs, and of a 2-MiB huge page about 0.1 ms: 50 times less per byte. A 4-day headless
// run touched ~2,300 new heap pages on the session's thread (malloc's chunk headers, commands,
// strings, vectors growing), 25–40 ms of a 0.6-s run. Transparent huge pages are "madvise"
// there: only memory that asks gets them, and glibc's heap does not ask unless told to by an
// environment variable read before main.
#pragma once

#include <cstddef>

namespace tiltops::util {

// Call first in main(), before any thread starts. Grows the main arena's heap by
// `reserve_bytes` now (M_TOP_PAD), asks for huge pages over it (MADV_HUGEPAGE), keeps glibc
// from trimming it away again (M_TRIM_THRESHOLD) and takes blocks up to 4 MiB from it rather
// than from fresh mmap()s (M_MMAP_THRESHOLD). Memory that is never touched costs nothing;
// what is touched is resident in 2-MiB pages. Returns whether the advice was taken; does
// nothing without glibc, under AddressSanitizer, or with TILTOPS_HUGE_HEAP=0 in the
// environment (for measuring the difference).
// 32 MiB: a 4-day headless run's session heap with room (peak RSS +1.7 MB for 30 days of Fig. 9).
inline constexpr size_t kMainHeapReserveBytes = size_t{32} << 20;
bool PrepareMainHeap(size_t reserve_bytes = kMainHeapReserveBytes);

}  // namespace tiltops::util
