#version 450
#extension GL_GOOGLE_include_directive : require
// Undergrowth (model::UndergrowthCard): an instance a plant, two cards crossed at right
// angles about its foot (12 vertices), their tops bent by the wind's sway (quadratic in the
// height, so the foot stays put). SYLVA_GT also places each vertex a frame before (motion).
#include "include/frame.glsl"
#include "include/projection.glsl"
#include "include/lighting.glsl"

struct Card {
    vec4 base_height;  // xyz the foot on the ground, w height
    vec4 shape;        // x yaw, y kind, z width, w brightness
    vec4 sway;         // xy the top's offset (x, z) now, zw a frame before
};
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_UNDERGROWTH) readonly buffer Cards { Card cards[]; };

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_uv;  // u, v and the kind (the card layer)
layout(location = 2) out vec3 v_normal;
layout(location = 3) out vec4 v_foot;  // xz the foot, y height above it (0 … 1), w brightness
layout(location = 4) out vec3 v_prev_world;
layout(location = 5) out vec3 v_shadow[SYLVA_MAX_SHADOW_CASCADES];

void main() {
    const vec2 corners[6] = vec2[](vec2(-1, 0), vec2(1, 0), vec2(1, 1), vec2(-1, 0), vec2(1, 1), vec2(-1, 1));
    Card c = cards[gl_InstanceIndex];
    vec2 k = corners[gl_VertexIndex % 6];
    float yaw = c.shape.x + (gl_VertexIndex >= 6 ? 1.5707963 : 0.0);
    vec3 across = vec3(cos(yaw), 0.0, sin(yaw));
    float bend = k.y * k.y;
    vec3 local = across * (0.5 * c.shape.z * k.x) + vec3(0.0, c.base_height.w * k.y, 0.0);
    vec3 foot = c.base_height.xyz;
    v_world = foot + local + vec3(c.sway.x, 0.0, c.sway.y) * bend;
    v_prev_world = foot + local + vec3(c.sway.z, 0.0, c.sway.w) * bend;
    v_uv = vec3(k.x * 0.5 + 0.5, 1.0 - k.y, c.shape.y);
    // Lit as a tuft: mostly up, a little toward the card's face.
    v_normal = normalize(vec3(0.0, 1.0, 0.0) + 0.5 * vec3(-across.z, 0.0, across.x));
    v_foot = vec4(foot.x, k.y, foot.z, c.shape.w);
    for (uint i = 0u; i < SYLVA_MAX_SHADOW_CASCADES; ++i) v_shadow[i] = shadow_lookup(i, v_world, vec3(0.0, 1.0, 0.0), 0.05);
    gl_Position = project_clip(v_world);
    gl_ClipDistance[0] = view_clip_distance(v_world);
}
