#version 450
#extension GL_GOOGLE_include_directive : require
// Undergrowth: the card's art cut at half coverage, lit by the sun (through the shadow
// lookups its vertices made) and the sky the ground sees at its foot (the ground occlusion
// map), darker toward the foot. Its id is the undergrowth bit alone (no tree: the class
// channel's undergrowth).
#include "include/frame.glsl"
#include "include/projection.glsl"
#ifdef SYLVA_GT
#include "include/motion.glsl"
#endif
#include "include/lighting.glsl"

layout(set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_GROUND_AO) uniform sampler2D ground_occlusion;
layout(set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_UNDERGROWTH_ART) uniform sampler2DArray undergrowth_art;

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_uv;
layout(location = 2) in vec3 v_normal;
layout(location = 3) in vec4 v_foot;
layout(location = 4) in vec3 v_prev_world;
layout(location = 5) in vec3 v_shadow[SYLVA_MAX_SHADOW_CASCADES];

layout(location = 0) out vec4 out_colour;
#ifdef SYLVA_AUX
layout(location = 1) out float out_depth;
layout(location = 2) out uint out_id;
#ifdef SYLVA_GT
layout(location = 3) out vec4 out_normal;
layout(location = 4) out vec2 out_motion;
#endif
#endif

float card_sun_visibility() {
    uint count = uint(frame.shadow_params.x);
    for (uint i = 0u; i < count; ++i)
        if (in_cascade(v_shadow[i])) return shadow_filter(v_shadow[i], i);
    return 1.0;
}

void main() {
    vec4 t = texture(undergrowth_art, v_uv);
    t.a *= 1.0 + 0.8 * max(textureQueryLod(undergrowth_art, v_uv.xy).x, 0.0);
    if (t.a < 0.5) discard;
    float ao = 1.0;
    if (frame.ground_ao.z > 0.0 && occlusion_on()) {
        vec2 uv = (v_foot.xz - frame.ground_ao.xy) / frame.ground_ao.zw;
        if (all(greaterThan(uv, vec2(0.0))) && all(lessThan(uv, vec2(1.0)))) ao = texture(ground_occlusion, uv).r;
    }
    ao *= mix(0.55, 1.0, v_foot.y);  // the tuft's own shade toward its foot
    vec3 albedo = t.rgb * v_foot.w;
    vec3 n = normalize(v_normal);
    vec3 c = shade(albedo, n, ao, card_sun_visibility() * mix(0.6, 1.0, v_foot.y));
    out_colour = vec4(apply_haze(c, v_world), 1.0);
    if (frame.bake.x != 0.0) out_colour = vec4(albedo, 1.0);
    out_colour = frame_colour(out_colour);
#ifdef SYLVA_AUX
    out_depth = view_distance(v_world);
    out_id = 0x20000000u;  // frame::kIdUndergrowthBit
#ifdef SYLVA_GT
    out_normal = vec4(n, 0.0);
    out_motion = motion_pixels(v_world, v_prev_world);
#endif
#endif
}
