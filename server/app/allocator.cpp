// The process's heap (see allocator.h).
#include "allocator.h"

#include <cstdlib>

#include <malloc.h>

namespace sylva::app {

void tune_allocator() {
    if (!std::getenv("MALLOC_ARENA_MAX")) mallopt(M_ARENA_MAX, 1);
    if (!std::getenv("MALLOC_MMAP_MAX_") && !std::getenv("MALLOC_MMAP_THRESHOLD_")) mallopt(M_MMAP_MAX, 0);
    if (!std::getenv("MALLOC_TRIM_THRESHOLD_")) mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
}

}  // namespace sylva::app
