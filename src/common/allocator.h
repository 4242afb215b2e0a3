// Allocator tuning for ftlab's workloads (glibc only; a no-op elsewhere).
#pragma once

namespace ftlab {

/// Serve megabyte-sized blocks from the heap and keep freed memory mapped. glibc otherwise maps
/// fresh pages for each such block and unmaps them on free; every run (mjData, model copies,
/// plans) and every rendered frame (llvmpipe's scene bins) then pays page faults, which also
/// serialise parallel runs on the process's memory-map lock. Measured on this machine: sweeps on
/// 2 threads 1.5-1.7x -> 1.9x; the first video of a process 59 -> 158 fps. Idempotent.
void KeepLargeAllocationsInHeap();

}  // namespace ftlab
