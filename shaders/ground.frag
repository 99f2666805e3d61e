#version 450
#extension GL_GOOGLE_include_directive : require
// The ground's surface: grass and soil varied by value noise on world xz, the forest floor
// under the crowns, lit like the branches by the terrain's normal.
#include "include/frame.glsl"
#include "include/projection.glsl"
#ifdef SYLVA_GT
#include "include/motion.glsl"
#endif
#include "include/lighting.glsl"

layout(set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_GROUND_AO) uniform sampler2D ground_occlusion;

layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec3 v_shadow[SYLVA_MAX_SHADOW_CASCADES];

layout(location = 0) out vec4 out_colour;
#ifdef SYLVA_AUX
layout(location = 1) out float out_depth;
layout(location = 2) out uint out_id;
#ifdef SYLVA_GT
layout(location = 3) out vec4 out_normal;  // world normal of the surface seen (ground truth)
layout(location = 4) out vec2 out_motion;  // pixels moved since the previous frame (ground truth)
#endif
#endif

float value_noise(vec2 p) {
    vec2 i = floor(p), f = fract(p);
    vec2 u = f * f * (3.0 - 2.0 * f);
    uint x = uint(int(i.x) + 65536), y = uint(int(i.y) + 65536);
    float a = hash01(x * 73856093u ^ y * 19349663u);
    float b = hash01((x + 1u) * 73856093u ^ y * 19349663u);
    float c = hash01(x * 73856093u ^ (y + 1u) * 19349663u);
    float d = hash01((x + 1u) * 73856093u ^ (y + 1u) * 19349663u);
    return mix(mix(a, b, u.x), mix(c, d, u.x), u.y);
}

// lighting.glsl's sun_visibility from the lookups the vertices made.
float ground_sun_visibility() {
    uint count = uint(frame.shadow_params.x);
    for (uint i = 0u; i < count; ++i)
        if (in_cascade(v_shadow[i])) return shadow_filter(v_shadow[i], i);
    return 1.0;
}

void main() {
    vec2 p = v_world.xz;
    float n = 0.55 * value_noise(p * 0.35) + 0.3 * value_noise(p * 1.7) + 0.15 * value_noise(p * 7.0);
    vec3 soil = vec3(0.16, 0.12, 0.07);
    vec3 albedo = mix(frame.ground.rgb * 0.75, mix(frame.ground.rgb * 1.25, soil, 0.35), n);
    vec3 map = vec3(1.0);  // the ground map: sky seen, ground not under needle-leaved, broadleaved crowns
    if (frame.ground_ao.z > 0.0) {
        vec2 uv = (p - frame.ground_ao.xy) / frame.ground_ao.zw;
        if (all(greaterThan(uv, vec2(0.0))) && all(lessThan(uv, vec2(1.0)))) map = texture(ground_occlusion, uv).rgb;
    }
    float ao = occlusion_on() ? map.r : 1.0;
    // The forest floor: under the crowns their litter (leaves brown, needles darker and
    // redder) with moss where the noise is high, grass in the gaps, the edge patchy.
    float needles = 1.0 - map.g, leaves = 1.0 - map.b;
    float cover = clamp(needles + leaves, 0.0, 1.0);
    vec3 litter = mix(vec3(0.13, 0.095, 0.06), vec3(0.10, 0.068, 0.045), needles / max(needles + leaves, 1e-3)) * (0.75 + 0.5 * n);
    litter = mix(litter, vec3(0.05, 0.09, 0.025), 0.75 * smoothstep(0.6, 0.75, n));
    float floor_share = smoothstep(0.15, 0.8, cover + 0.35 * (n - 0.5)) * float(frame.floor_params.y);
    albedo = mix(albedo, litter, floor_share);
    vec3 normal = normalize(v_normal);
    vec3 c = shade(albedo, normal, ao, ground_sun_visibility());
    out_colour = frame_colour(vec4(apply_haze(c, v_world), 1.0));
#ifdef SYLVA_AUX
    out_depth = view_distance(v_world);
    out_id = 0u;
#ifdef SYLVA_GT
    out_normal = vec4(normal, 0.0);
    out_motion = motion_pixels(v_world, v_world);  // the ground holds still
#endif
#endif
}
