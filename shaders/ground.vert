#version 450
#extension GL_GOOGLE_include_directive : require
// A ground quad at y = 0 around the camera, reaching toward the horizon; under a fisheye a
// grid of SYLVA_FISHEYE_GROUND_CELLS² cells, finest near the camera (its edges at u³ of
// the half size, u even steps over −1 … 1), so that the lens bends it.
#include "include/frame.glsl"
#include "include/projection.glsl"
#include "include/lighting.glsl"

layout(location = 0) out vec3 v_world;
// Each cascade's shadow lookup (lighting.glsl's shadow_lookup: affine, so it interpolates).
layout(location = 1) out vec3 v_shadow[SYLVA_MAX_SHADOW_CASCADES];

void main() {
    const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
    const int n = SYLVA_FISHEYE_GROUND_CELLS;
    int cell = gl_VertexIndex / 6;
    vec2 corner = corners[gl_VertexIndex % 6];
    vec2 u = (vec2(cell % n, cell / n) + corner * 0.5 + 0.5) * (2.0 / float(n)) - 1.0;
    vec2 k = kFisheyeLens ? u * u * u : corner;  // a specialization constant (projection.glsl)
    vec2 c = k * frame.ground.w + frame.camera_pos.xz;
    v_world = vec3(c.x, 0.0, c.y);
    for (uint i = 0u; i < SYLVA_MAX_SHADOW_CASCADES; ++i) v_shadow[i] = shadow_lookup(i, v_world, vec3(0.0, 1.0, 0.0), 0.0);
    gl_Position = project_clip(v_world);
    gl_ClipDistance[0] = view_clip_distance(v_world);
}
