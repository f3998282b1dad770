#include "util/main_heap.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace tiltops::util {
namespace {

#if defined(__GLIBC__) && defined(MADV_HUGEPAGE) && !defined(__SANITIZE_ADDRESS__)
constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;

// The [heap] mapping's start, from /proc/self/maps (0 when there is none).
std::uintptr_t HeapStart() {
  std::FILE* maps = std::fopen("/proc/self/maps", "r");
  if (maps == nullptr) return 0;
  char line[512];
  std::uintptr_t start = 0;
  while (std::fgets(line, sizeof line, maps) != nullptr) {
    if (std::strstr(line, "[heap]") != nullptr) {
      start = static_cast<std::uintptr_t>(std::strtoull(line, nullptr, 16));
      break;
    }
  }
  std::fclose(maps);
  return start;
}
#endif

}  // namespace

bool PrepareMainHeap(size_t reserve_bytes) {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE) && !defined(__SANITIZE_ADDRESS__)
  if (const char* env = std::getenv("TILTOPS_HUGE_HEAP"); env != nullptr && std::strcmp(env, "0") == 0) return false;
  const int reserve = static_cast<int>(reserve_bytes);
  if (mallopt(M_TOP_PAD, reserve) == 0 || mallopt(M_TRIM_THRESHOLD, 2 * reserve) == 0 ||
      mallopt(M_MMAP_THRESHOLD, 4 << 20) == 0) {
    return false;
  }
  // Make the heap grow now: blocks until malloc extends the break (by the block and the
  // pad); then they go back into the heap's free top.
  constexpr int kMaxBlocks = 64;
  void* blocks[kMaxBlocks] = {};
  const void* const brk_before = sbrk(0);
  for (int i = 0; i < kMaxBlocks && sbrk(0) == brk_before; ++i) blocks[i] = std::malloc(64 << 10);
  for (void* b : blocks) std::free(b);
  const std::uintptr_t start = HeapStart();
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t from = (start + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t to = end & ~(kHugePage - 1);
  if (start == 0 || to <= from) return false;
  return madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE) == 0;
#else
  (void)reserve_bytes;
  return false;
#endif
}

}  // namespace tiltops::util
