#pragma once
// The process's heap, set for rendering (called first thing in main).

namespace sylva::app {

// Large blocks from the heap, kept once freed: glibc otherwise maps every block over its
// mmap threshold afresh and unmaps it when freed, and lavapipe allocates and frees blocks
// of tens of MiB every frame. The threshold starts at 128 KiB and rises only as large
// blocks are freed, so whether a frame page-faults through them depended on which frames
// came before it: a 100-tree frame after 10-tree frames took 370 ms against 220 ms fresh
// (about 20 000 page faults a frame, docs/benchmark.md "History"). Fixed thresholds: mmap
// only above kMmapThreshold, heap top returned only above kTrimThreshold free.
inline constexpr int kMmapThreshold = 32 << 20;   // glibc's largest
inline constexpr int kTrimThreshold = 512 << 20;  // what the process keeps free at most
void tune_allocator();

}  // namespace sylva::app
