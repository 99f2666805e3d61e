#pragma once
// The process's heap, set for rendering and serving (called first thing in main, for every
// command).

namespace sylva::app {

// One malloc arena for every thread, every block from its heap and kept once freed (no
// mapping of a block's own; the heap's top returned only above kTrimThreshold free).
// - Frames: lavapipe allocates and frees blocks of tens of MiB every frame on its threads.
//   glibc maps a block over its mmap threshold afresh and unmaps it when freed, and a
//   thread arena's heap when it empties, so a frame page-faulted through them (20 000-30 000
//   faults a frame); the threshold rises only as large blocks are freed, so whether a frame
//   paid depended on the frames before it: `sylva bench --counts 1,10,50,100` had its
//   100-tree row at 364-372 ms against 191-222 ms without the faults (docs/benchmark.md
//   "History").
// - Requests: they are planned and encoded on the HTTP threads and their plans freed on the
//   render worker. An arena a thread (glibc's default, up to 8 a core) measured +80 MiB
//   resident and a climb of 12 MiB in the load test's soak as connections landed on threads
//   not used before; a frame's readback (3.7 MB at 1280×720) and the PNG's buffers mapped
//   afresh each request cost 11-46 ms of readback and doubled the PNG encode.
// The soak (tools/load/load-test.sh) holds the resident memory flat. glibc's own
// environment variables, when set, win: MALLOC_ARENA_MAX, MALLOC_MMAP_MAX_ (or
// MALLOC_MMAP_THRESHOLD_), MALLOC_TRIM_THRESHOLD_.
inline constexpr int kTrimThreshold = 512 << 20;  // what the process keeps free at most
void tune_allocator();

}  // namespace sylva::app
