#include "base/ProcessMemory.hpp"

#include <malloc.h>

namespace flexdie {

void retainFreedMemory() {
  // Allocations up to 32 MB (glibc's largest mmap threshold on 64-bit) come from the heap, which
  // is trimmed only beyond 512 MB of free top and grows in 64 MB steps. Best effort: mallopt
  // returns 0 where a value is refused, and the defaults then stay.
  (void)mallopt(M_MMAP_THRESHOLD, 32 << 20);
  (void)mallopt(M_TRIM_THRESHOLD, 512 << 20);
  (void)mallopt(M_TOP_PAD, 64 << 20);
}

}  // namespace flexdie
