// The process's heap (see allocator.h).
#include "allocator.h"

#include <malloc.h>

namespace sylva::app {

void tune_allocator() {
    mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
    mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
}

}  // namespace sylva::app
