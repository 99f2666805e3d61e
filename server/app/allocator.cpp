// The process's heap (see allocator.h).
#include "allocator.h"

#include <malloc.h>

namespace sylva::app {

void tune_allocator() {
    mallopt(M_ARENA_MAX, 1);  // one heap for every thread (a thread's own heap is unmapped when it empties)
    mallopt(M_MMAP_MAX, 0);   // no block of its own mapping: every block from the heap
    mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
}

}  // namespace sylva::app
