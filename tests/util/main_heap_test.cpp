#include "util/main_heap.hpp"

#include <gtest/gtest.h>

#include <malloc.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

namespace tiltops::util {
namespace {

// The VmFlags of every [heap]-adjacent mapping that covers `address`, from /proc/self/smaps.
std::string VmFlagsAt(std::uintptr_t address) {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    const auto dash = line.find('-');
    const auto space = line.find(' ');
    if (dash != std::string::npos && space != std::string::npos && dash < space &&
        line.find_first_not_of("0123456789abcdef") == dash) {
      const std::uintptr_t from = std::stoull(line.substr(0, dash), nullptr, 16);
      const std::uintptr_t to = std::stoull(line.substr(dash + 1, space - dash - 1), nullptr, 16);
      inside = address >= from && address < to;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return line;
    }
  }
  return {};
}

TEST(MainHeap, ReservesTheHeapOnHugePagesAndServesMegabyteBlocksFromIt) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer has its own allocator";
#endif
  if (!PrepareMainHeap(size_t{16} << 20)) GTEST_SKIP() << "madvise(MADV_HUGEPAGE) refused here";
  EXPECT_GE(mallinfo2().arena, size_t{16} << 20);  // the heap grew by the reserve at once
  // The reserve's middle is memory the kernel was asked to back with huge pages ("hg").
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t middle = end - (size_t{8} << 20);
  EXPECT_NE(VmFlagsAt(middle).find(" hg"), std::string::npos) << VmFlagsAt(middle);
  // A 1-MiB block (below the 4-MiB threshold) comes from the heap, not a mapping of its own.
  void* block = std::malloc(size_t{1} << 20);
  ASSERT_NE(block, nullptr);
  EXPECT_LT(reinterpret_cast<std::uintptr_t>(block), end);
  EXPECT_GE(reinterpret_cast<std::uintptr_t>(block), end - mallinfo2().arena);
  std::free(block);
}

TEST(MainHeap, TiltopsHugeHeapZeroLeavesTheHeapAlone) {
  ::setenv("TILTOPS_HUGE_HEAP", "0", 1);
  const size_t arena = mallinfo2().arena;
  EXPECT_FALSE(PrepareMainHeap(size_t{16} << 20));
  EXPECT_EQ(mallinfo2().arena, arena);
  ::unsetenv("TILTOPS_HUGE_HEAP");
}

}  // namespace
}  // namespace tiltops::util
