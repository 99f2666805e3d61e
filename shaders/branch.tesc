#version 450
#extension GL_GOOGLE_include_directive : require
// Edge levels from the distance of each edge's midpoint to the camera (method §4): the level
// depends on the edge's two end points only, symmetrically, so the two patches that share an
// edge (inside an element or across a join) agree. Mirrors model::edge_level.
#include "include/frame.glsl"
#include "include/tessellation.glsl"

layout(vertices = 4) out;

layout(location = 0) in vec3 c_world[];
layout(location = 1) in vec3 c_normal[];
layout(location = 2) in vec2 c_uv[];
layout(location = 3) flat in uvec3 c_meta[];
#ifdef SYLVA_GT
layout(location = 4) in vec3 c_prev_world[];
layout(location = 5) in vec3 c_prev_normal[];
layout(location = 4) out vec3 e_prev_world[];
layout(location = 5) out vec3 e_prev_normal[];
#endif

layout(location = 0) out vec3 e_world[];
layout(location = 1) out vec3 e_normal[];
layout(location = 2) out vec2 e_uv[];
layout(location = 3) flat out uvec3 e_meta[];

float edge_level(vec3 a, vec3 b) {
    precise vec3 mid = (a + b) * 0.5;
    precise float d = length(mid - frame.camera_pos.xyz);
    if (d >= tess.lod_distance) return 1.0;
    float level = tess.max_level * exp2(-max(0.0, d - tess.full_detail_distance) / tess.half_distance);
    return clamp(level, 1.0, tess.max_level);
}

void main() {
    e_world[gl_InvocationID] = c_world[gl_InvocationID];
    e_normal[gl_InvocationID] = c_normal[gl_InvocationID];
    e_uv[gl_InvocationID] = c_uv[gl_InvocationID];
    e_meta[gl_InvocationID] = c_meta[gl_InvocationID];
#ifdef SYLVA_GT
    e_prev_world[gl_InvocationID] = c_prev_world[gl_InvocationID];
    e_prev_normal[gl_InvocationID] = c_prev_normal[gl_InvocationID];
#endif
    if (gl_InvocationID == 0) {
        // Quad domain: outer[0] is the edge u = 0 (corners 0–3), outer[1] v = 0 (0–1),
        // outer[2] u = 1 (1–2), outer[3] v = 1 (3–2).
        float l0 = edge_level(c_world[0], c_world[3]);
        float l1 = edge_level(c_world[0], c_world[1]);
        float l2 = edge_level(c_world[1], c_world[2]);
        float l3 = edge_level(c_world[3], c_world[2]);
        gl_TessLevelOuter[0] = l0;
        gl_TessLevelOuter[1] = l1;
        gl_TessLevelOuter[2] = l2;
        gl_TessLevelOuter[3] = l3;
        gl_TessLevelInner[0] = max(l1, l3);
        gl_TessLevelInner[1] = max(l0, l2);
    }
}
