#include "platoon/analyzer/memory.hpp"

#include <malloc.h>

#include <climits>

namespace platoon::analyzer {

void reuse_freed_memory() {
  mallopt(M_MMAP_MAX, 0);              // large blocks from the heap too
  mallopt(M_TRIM_THRESHOLD, INT_MAX);  // and do not give freed ones back
}

}  // namespace platoon::analyzer
