#pragma once
// The process's heap, set for rendering (called first thing in main).

namespace sylva::app {

// One heap for every thread, every block from it and kept once freed (no mmap per block;
// the heap's top returned only above kTrimThreshold free). glibc otherwise maps a block over
// its mmap threshold afresh and unmaps it when freed, and a thread's own heap (arena) when
// it empties, and lavapipe allocates and frees blocks of tens of MiB every frame on its
// threads: a frame then page-faults through them (20 000-30 000 faults a frame). The
// dynamic threshold rises only as large blocks are freed, so whether a frame paid depended
// on the frames before it: `sylva bench --counts 1,10,50,100` had its 100-tree row at
// 364-372 ms against 191-222 ms without the faults (docs/benchmark.md "History").
inline constexpr int kTrimThreshold = 512 << 20;  // what the process keeps free at most
void tune_allocator();

}  // namespace sylva::app
