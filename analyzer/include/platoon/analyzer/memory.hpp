#pragma once
// Process-wide allocator policy for the analyzer's executables.

namespace platoon::analyzer {

// Serve large blocks from the heap and keep freed ones there, instead of a
// fresh mmap per allocation. The Krylov solver allocates and frees tuples of
// 10^7 doubles (bounds, residuals, restarts); every fresh mapping costs a
// page fault per 4 KiB on first touch, which on a 2-core VM was a quarter of
// an N = 24 APLF solve (bench/mjls). Call once, at the start of main; the
// price is that the process keeps its peak heap until it exits.
void reuse_freed_memory();

}  // namespace platoon::analyzer
