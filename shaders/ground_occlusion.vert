#version 450
#extension GL_GOOGLE_include_directive : require
// The ground occlusion pass: one square a tree, top-down over the map's rectangle
// (frame.ground_ao), around its trunk base, reaching past its crown.
#include "include/frame.glsl"
#include "include/quads.glsl"
#include "include/lighting.glsl"

layout(location = 0) out vec2 v_xz;             // world x, z
layout(location = 1) flat out vec4 v_crown;     // the tree's crown
layout(location = 2) flat out vec4 v_base;      // its trunk base
layout(location = 3) flat out uint v_needles;   // 1: its litter is needles (frame.floor_params.x)
layout(location = 4) flat out float v_litter;   // the reach of its litter about its base: its crown's radius at rest

void main() {
    TreeData T = trees[quad_index()];
    float reach = max(max(length(T.crown.xz - T.base.xz) + 1.2 * T.crown.w, 1.2 * T.lod.z), 10.0 * T.base.w);
    v_xz = T.base.xz + quad_corner() * reach;
    v_crown = T.crown;
    v_base = T.base;
    v_needles = (frame.floor_params.x >> min(uint(T.lod.y), 31u)) & 1u;
    v_litter = max(T.lod.z, 1e-3);
    vec2 ndc = (v_xz - frame.ground_ao.xy) / frame.ground_ao.zw * 2.0 - 1.0;
    gl_Position = vec4(ndc, 0.0, 1.0);
}
