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

void main() {
    TreeData T = trees[quad_index()];
    float reach = max(length(T.crown.xz - T.base.xz) + 1.2 * T.crown.w, 10.0 * T.base.w);
    v_xz = T.base.xz + quad_corner() * reach;
    v_crown = T.crown;
    v_base = T.base;
    vec2 ndc = (v_xz - frame.ground_ao.xy) / frame.ground_ao.zw * 2.0 - 1.0;
    gl_Position = vec4(ndc, 0.0, 1.0);
}
