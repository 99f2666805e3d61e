#include "shared.h"
// Fragment stages with SYLVA_GT: per-tree coverage — which trees are drawn at a pixel,
// whether the depth test keeps them or not (the shader runs before the test: it writes
// memory, so no early test is allowed to skip it). Enabled by frame.viewport.z. Exact as a
// bit set of frame.viewport.w words a pixel (a bit a tree) when the frame's trees fit;
// else SYLVA_COVERAGE_SLOTS tree ids a pixel, and the fragments that found them all taken
// counted.
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_COVERAGE) buffer Coverage {
    uint coverage_overflow;
    uint coverage[];
};

void record_coverage(uint tree) {
    if (frame.viewport.z == 0.0 || tree == 0u) return;
    uint pixel = uint(gl_FragCoord.y) * uint(frame.viewport.x) + uint(gl_FragCoord.x);
    uint words = uint(frame.viewport.w);
    if (words > 0u) {
        atomicOr(coverage[pixel * words + (tree - 1u) / 32u], 1u << ((tree - 1u) % 32u));
        return;
    }
    uint base = pixel * SYLVA_COVERAGE_SLOTS;
    for (uint k = 0u; k < SYLVA_COVERAGE_SLOTS; ++k) {
        uint prev = atomicCompSwap(coverage[base + k], 0u, tree);
        if (prev == 0u || prev == tree) return;
    }
    atomicAdd(coverage_overflow, 1u);
}
