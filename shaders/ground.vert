#version 450
#extension GL_GOOGLE_include_directive : require
// The ground: the view's terrain patches (model::TerrainLod), each a grid of
// SYLVA_TERRAIN_PATCH_CELLS² cells of 2^level lattice cells, an instance a patch, drawn
// indexed (a vertex a grid point, (n + 1)² of them). On an edge
// toward a patch one level larger, the odd vertices drop onto that patch's edge (the mean of
// their neighbours' heights), so the surface has no cracks. Lattice points are integers, so
// neighbouring patches compute a shared vertex alike.
#include "include/frame.glsl"
#include "include/projection.glsl"
#include "include/lighting.glsl"
#include "include/terrain.glsl"

layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_TERRAIN_PATCHES) readonly buffer Patches { ivec4 patches[]; };

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
// Each cascade's shadow lookup (lighting.glsl's shadow_lookup: affine, so it interpolates).
layout(location = 2) out vec3 v_shadow[SYLVA_MAX_SHADOW_CASCADES];

void main() {
    const int n = SYLVA_TERRAIN_PATCH_CELLS;
    ivec4 p = patches[gl_InstanceIndex];
    ivec2 v = ivec2(gl_VertexIndex % (n + 1), gl_VertexIndex / (n + 1));  // 0 … n each way
    int step = 1 << p.z;
    ivec2 g = p.xy + v * step;
    vec3 world = terrain_point(g);
    // The edges toward a larger neighbour (bits −x, +x, −z, +z): odd vertices onto its edge.
    bool drop = ((p.w & 1) != 0 && v.x == 0 && (v.y & 1) != 0) || ((p.w & 2) != 0 && v.x == n && (v.y & 1) != 0);
    bool drop_z = ((p.w & 4) != 0 && v.y == 0 && (v.x & 1) != 0) || ((p.w & 8) != 0 && v.y == n && (v.x & 1) != 0);
    if (drop) world.y = 0.5 * (terrain_height_at(g - ivec2(0, step)) + terrain_height_at(g + ivec2(0, step)));
    if (drop_z) world.y = 0.5 * (terrain_height_at(g - ivec2(step, 0)) + terrain_height_at(g + ivec2(step, 0)));
    v_world = world;
    v_normal = terrain_normal_at(g, step);
    for (uint i = 0u; i < SYLVA_MAX_SHADOW_CASCADES; ++i) v_shadow[i] = shadow_lookup(i, v_world, v_normal, 0.0);
    gl_Position = project_clip(v_world);
    gl_ClipDistance[0] = view_clip_distance(v_world);
}
