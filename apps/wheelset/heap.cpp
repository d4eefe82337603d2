#include "heap.hpp"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

namespace wheelset::cli {

namespace {
void* volatile reserved_below = nullptr;  // the heap below the huge pages, held for the process (never touched)
}

void prepare_heap() {
  constexpr std::size_t kPad = std::size_t{32} << 20;
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;  // x86-64's transparent huge page
  ::mallopt(M_MMAP_THRESHOLD, static_cast<int>(kPad));       // larger blocks still get their own mapping
  ::mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * kPad));   // free memory kept up to 64 MB
  ::mallopt(M_TOP_PAD, static_cast<int>(kPad));              // the heap grows by 32 MB at a time
  const auto lo = reinterpret_cast<std::uintptr_t>(::sbrk(0));
  void* volatile block = std::malloc(kHuge);  // more than the heap holds: it grows by this and the pad (volatile:
  std::free(block);                           // a malloc freed unused may be left out by the compiler)
  const auto hi = reinterpret_cast<std::uintptr_t>(::sbrk(0));
  // Growing, malloc wrote the free top's header after the block: a 2 MB region with one 4 kB page in it no longer
  // takes a huge page. The huge pages start at the next boundary after it.
  const std::uintptr_t a = (lo + kHuge + 4096 + kHuge - 1) & ~(kHuge - 1), b = hi & ~(kHuge - 1);
  if (b <= a + kHuge) return;  // not the brk heap (a sanitizer's allocator): nothing to align
  ::madvise(reinterpret_cast<void*>(a), b - a, MADV_HUGEPAGE);  // a hint: failure changes nothing
  // A block from the heap's free top up to there, kept and never touched, makes the allocations start at it.
  void* probe = std::malloc(16);
  const auto top = reinterpret_cast<std::uintptr_t>(probe);
  std::free(probe);
  if (top + 4096 < a) reserved_below = std::malloc(a - top - 64);
}

}  // namespace wheelset::cli
