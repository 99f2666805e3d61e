#version 450
#extension GL_GOOGLE_include_directive : require
// Alpha-tested leaves, lit two-sided. SYLVA_BAKE: the impostor texel — lit colour of the
// neutral leaf (the billboard multiplies in the species' leaf colour and the cloud's tint)
// and, in alpha, the depth offset along the bake direction. SYLVA_AUX: depth and id.
#include "include/frame.glsl"
#include "include/lighting.glsl"
#include "include/foliage.glsl"

layout(set = SYLVA_SET_FOLIAGE, binding = SYLVA_BINDING_LEAF_TEXTURE) uniform sampler2D leaf_texture;

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec2 v_uv;
layout(location = 3) flat in uvec3 v_meta;
layout(location = 4) flat in float v_tint;
layout(location = 5) in float v_offset;
layout(location = 6) flat in vec3 v_dir;

layout(location = 0) out vec4 out_colour;
#ifdef SYLVA_AUX
layout(location = 1) out float out_depth;
layout(location = 2) out uint out_id;
#endif

void main() {
    vec4 t = texture(leaf_texture, v_uv);
    if (t.a < 0.5) discard;
    vec3 n = normalize(v_normal);
#ifdef SYLVA_BAKE
    // The eye looks along the bake direction.
    out_colour = vec4(shade_leaf(t.rgb * 2.0, n, v_dir), v_offset);
#else
    vec3 albedo = t.rgb * 2.0 * frame.leaf[min(v_meta.z, 15u)].rgb * v_tint;
    vec3 view_dir = normalize(v_world - frame.camera_pos.xyz);
    out_colour = vec4(apply_haze(shade_leaf(albedo, n, view_dir), v_world), 1.0);
#ifdef SYLVA_AUX
    out_depth = length(v_world - frame.camera_pos.xyz);
    out_id = v_meta.x | 0x80000000u;
#endif
#endif
}
