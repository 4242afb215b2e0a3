#include "common/allocator.h"

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace ftlab {

void KeepLargeAllocationsInHeap() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
}

}  // namespace ftlab
