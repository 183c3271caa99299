#include "app/process_heap.hpp"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

namespace helmcal::app {

void use_one_heap_of_huge_pages() {
  constexpr int kPadBytes = 64 << 20;
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, kPadBytes);
  // One allocation that cannot fit the heap as it is makes glibc grow it by the pad; freed, it
  // stays there (above the trim threshold it is never given back).
  // (volatile: a malloc/free pair whose block is never used may be elided by the compiler.)
  // Only what this growth added is advised, never a mapping below the heap.
  const auto old_top = reinterpret_cast<std::uintptr_t>(::sbrk(0));
  void* volatile grow = std::malloc(1 << 20);
  std::free(grow);
  const auto top = reinterpret_cast<std::uintptr_t>(::sbrk(0));
  const auto page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  const std::uintptr_t from = (old_top + page - 1) / page * page;
  if (top > from) ::madvise(reinterpret_cast<void*>(from), top - from, MADV_HUGEPAGE);  // best effort
}

}  // namespace helmcal::app
