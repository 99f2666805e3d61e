#version 450
#extension GL_GOOGLE_include_directive : require
// 2.5D impostors (method §6): one camera-facing quad per leaf cloud, all in one draw (six
// vertices a quad: quads.glsl). Each cloud takes the bake direction nearest to the direction from
// the eye to it (beyond the method: a wide view sees clouds from different directions), and
// its quad lies across that direction. SYLVA_SHADOW: the clouds of a cascade's caster list,
// each a quad across the sun's direction with the layers baked along it, into the
// cascade's clip space.
#include "include/frame.glsl"
#include "include/quads.glsl"
#include "include/projection.glsl"
#include "include/lighting.glsl"
#include "include/foliage.glsl"
#ifdef SYLVA_SHADOW
#include "include/shadow_caster.glsl"
#else
// The view's clouds in drawing order (frame::CloudOrder): those drawn with their baked depth,
// then the flat ones nearest first.
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_CLOUD_ORDER) readonly buffer CloudOrder { uint cloud_order[]; };
#endif

layout(location = 0) out vec3 v_world;       // on the billboard plane
layout(location = 1) out vec2 v_uv;
layout(location = 2) flat out uvec3 v_meta;  // tree, seed, species
layout(location = 3) flat out float v_tint;
layout(location = 4) flat out uint v_layer;
layout(location = 5) flat out vec4 v_dir;    // xyz bake direction, w metres per offset unit
layout(location = 6) flat out vec3 v_centre; // the cloud's centre
#if defined(SYLVA_GT) && !defined(SYLVA_SHADOW)
layout(location = 7) flat out vec3 v_prev_shift;  // how far the cloud moved since the previous frame (motion)
#endif

void main() {
#ifdef SYLVA_SHADOW
    Cloud c = clouds[casters[quad_index()]];
    vec3 d = -frame.sun_dir.xyz;
    uint layer_base = frame.impostor_params.w;
#else
    uint index = cloud_order[quad_index()];
    Cloud c = clouds[index];
    vec3 to_cloud = normalize(c.centre_radius.xyz - frame.camera_pos.xyz);
    uint best = 0u;
    float best_dot = -2.0;
    for (uint i = 0u; i < frame.impostor_params.x; ++i) {
        float k = dot(frame.impostor_dirs[i].xyz, to_cloud);
        if (k > best_dot) { best_dot = k; best = i; }
    }
    vec3 d = frame.impostor_dirs[best].xyz;
    uint layer_base = best * frame.impostor_params.y;
#endif
    vec3 right, up;
    impostor_basis(d, right, up);
    vec2 k = quad_corner();
    float half_size = c.centre_radius.w * frame.cloud.x;
    v_world = c.centre_radius.xyz + (k.x * right + k.y * up) * half_size;
#ifdef SYLVA_SHADOW
    // The caster's plane: two texels and 0.35 of the cloud's half size beyond its centre,
    // away from the sun (it casts at its plane's depth, not its baked depth: so placed, a
    // cloud's own far side falls in its shadow about as much as with the baked depth — the
    // 100-tree benchmark view's mean colour within 1 % of the baked casters').
    v_world += d * (2.0 * frame.shadow_cascade[shadow.cascade].x + 0.35 * half_size);
#endif
    v_uv = k * 0.5 + 0.5;
    v_uv.y = 1.0 - v_uv.y;  // texture row 0 is the top (bake y up → framebuffer row 0)
    v_meta = uvec3(c.meta.x & 0x7fffffu, c.meta.y, c.meta.x >> 24);
    v_tint = uintBitsToFloat(c.meta.w);
    // Each leaf kind of the frame has its slot: a block of (directions + sun) × variants layers.
    uint slot = uint(frame.leaf[min(c.meta.x >> 24, 15u)].w) >> 8;
    v_layer = slot * (SYLVA_MAX_IMPOSTOR_DIRECTIONS + 1u) * frame.impostor_params.y + layer_base + c.meta.z;
    v_dir = vec4(d, half_size);
    v_centre = c.centre_radius.xyz;
#if defined(SYLVA_GT) && !defined(SYLVA_SHADOW)
    v_prev_shift = prev_clouds[index].centre_radius.xyz - c.centre_radius.xyz;
#endif
#ifdef SYLVA_SHADOW
    gl_Position = frame.shadow_vp[shadow.cascade] * vec4(v_world, 1.0);
#else
    gl_Position = project_clip(v_world);
    gl_ClipDistance[0] = view_clip_distance(v_world);
#endif
}
