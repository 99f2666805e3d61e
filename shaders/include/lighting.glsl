// Daylight: a sun with its shadow, a sky hemisphere occluded by the trees, a ground
// bounce, and aerial perspective (haze).

// Per tree (model::TreeData): the crown's sphere and the trunk base.
struct TreeData {
    vec4 crown;  // world centre, radius in metres
    vec4 base;   // world trunk base, trunk radius in metres
    vec4 lod;    // x fade: the tree's elements keep the pixels whose dither is at least this; y species, z the crown's radius at rest
};
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_TREES) readonly buffer Trees { TreeData trees[]; };
layout(set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_SHADOW_MAP) uniform sampler2DArrayShadow shadow_map;

// A physical sky (Preetham et al. 1999; renderer/scene daylight.cpp's sky_radiance, the
// same numbers): the Perez distribution of luminance and chromaticity, xyY to linear sRGB.
vec3 physical_sky(vec3 dir) {
    float cos_theta = max(dir.y, 0.01);
    float cos_gamma = clamp(dot(dir, frame.sun_dir.xyz), -1.0, 1.0);
    float gamma = acos(cos_gamma);
    vec3 f = (1.0 + frame.sky_perez[0].xyz * exp(frame.sky_perez[1].xyz / cos_theta)) *
             (1.0 + frame.sky_perez[2].xyz * exp(frame.sky_perez[3].xyz * gamma) + frame.sky_perez[4].xyz * (cos_gamma * cos_gamma));
    vec3 yxy = frame.sky_zenith.xyz * f;
    float y = max(yxy.z, 1e-4);
    vec3 xyz = vec3(yxy.y * yxy.x / y, yxy.x, (1.0 - yxy.y - y) * yxy.x / y);
    mat3 to_rgb = mat3(3.2406, -0.9689, 0.0557, -1.5372, 1.8758, -0.2040, -0.4986, 0.0415, 1.0570);
    return max(to_rgb * xyz, vec3(0.0)) * frame.sky_params.x;
}

vec3 sky_radiance(vec3 dir) {
    float up = clamp(dir.y, 0.0, 1.0);
    // The gradient (an overcast sky's: exponent 1, the CIE overcast sky) or the physical
    // sky, chosen by a select (a uniform branch makes lavapipe keep shader variants).
    vec3 gradient = mix(frame.horizon_colour.rgb, frame.sky_colour.rgb, pow(up, frame.sky_params.y));
    vec3 sky = mix(gradient, physical_sky(dir), float(frame.sky_params.x > 0.0));
    // sun⁹⁰⁰ as exp(900·(sun − 1)) (the two differ by at most 0.0003, i.e. 0.009 of the
    // sun colour after the ×30) and sun¹² by multiplication: pow is exp2(log2) on a CPU
    // device, and the sky covers half the frame. The glow only on the gradient (the
    // physical sky has its own about the sun).
    float sun = max(dot(dir, frame.sun_dir.xyz), 0.0);
    float s3 = sun * sun * sun, s6 = s3 * s3;
    float glow = frame.sky_params.x > 0.0 ? 0.0 : s6 * s6 * 0.25;
    sky += frame.sun_colour.rgb * (exp(900.0 * (sun - 1.0)) * 30.0 + glow);
    return sky;
}

bool occlusion_on() { return frame.shadow_params.w != 0.0; }

// The lookup point of cascade `i` for `world` in its clip space: moved off the surface along
// `n` by a texel and a half of that cascade (less where the surface faces the sun) and `lift`
// metres toward the sun, so that with the casters' slope bias no surface shadows itself
// (acne) and nothing lifts off its shadow. The cascades are orthographic: the map is affine,
// so a plane's vertices may compute it and let it interpolate (ground.vert).
vec3 shadow_lookup(uint i, vec3 world, vec3 n, float lift) {
    float ndl = dot(n, frame.sun_dir.xyz);
    float texel = frame.shadow_cascade[i].x;
    vec3 p = world + n * (texel * 1.5 * (1.0 - 0.5 * abs(ndl))) + frame.sun_dir.xyz * lift;
    vec4 c = frame.shadow_vp[i] * vec4(p, 1.0);
    return vec3(c.xy * 0.5 + 0.5, c.z);
}

// Whether cascade lookup `c` lies inside its cascade with room for the filter.
bool in_cascade(vec3 c) {
    float margin = (frame.shadow_params.y + 2.0) * frame.shadow_params.z;
    return all(greaterThanEqual(c.xy, vec2(margin))) && all(lessThanEqual(c.xy, vec2(1.0 - margin))) && c.z <= 1.0;
}

// The sun's visibility at lookup `c` of cascade `i`: four bilinear depth comparisons on a
// rotated grid `softness` texels wide (one without a filter).
float shadow_filter(vec3 c, uint i) {
    float r = frame.shadow_params.y * frame.shadow_params.z;
    if (r <= 0.0) return texture(shadow_map, vec4(c.xy, float(i), c.z));
    float s = texture(shadow_map, vec4(c.xy + vec2(-0.25, -0.75) * r, float(i), c.z));
    s += texture(shadow_map, vec4(c.xy + vec2(0.75, -0.25) * r, float(i), c.z));
    s += texture(shadow_map, vec4(c.xy + vec2(0.25, 0.75) * r, float(i), c.z));
    s += texture(shadow_map, vec4(c.xy + vec2(-0.75, 0.25) * r, float(i), c.z));
    return s * 0.25;
}

// How much of the sun reaches `world` (normal `n`): the first cascade that holds it.
float sun_visibility(vec3 world, vec3 n, float lift) {
    uint count = uint(frame.shadow_params.x);
    for (uint i = 0u; i < count; ++i) {
        vec3 c = shadow_lookup(i, world, n, lift);
        if (in_cascade(c)) return shadow_filter(c, i);
    }
    return 1.0;
}

// Sun (times its visibility) and hemisphere ambient (times the occlusion).
vec3 shade(vec3 albedo, vec3 n, float occlusion, float visibility) {
    float ndl = max(dot(n, frame.sun_dir.xyz), 0.0);
    vec3 direct = frame.sun_colour.rgb * frame.sun_dir.w * ndl * visibility;
    // Hemisphere ambient: sky from above, green ground bounce from below.
    float h = n.y * 0.5 + 0.5;
    vec3 ambient = mix(frame.ground.rgb * 0.6, frame.sky_colour.rgb, h) * frame.sky_colour.w;
    return albedo * (direct + ambient * occlusion);
}

// Occlusion of the sky inside a crown: 1 at its rim, `deepest` at its centre.
float crown_occlusion(vec3 p, vec4 crown, float deepest) {
    float d = length(p - crown.xyz) / crown.w;
    float below = clamp((crown.y - p.y) / crown.w, 0.0, 1.0);  // the underside sees less sky
    return mix(deepest, 1.0, smoothstep(0.15, 1.0, d)) * (1.0 - 0.25 * below);
}

// Aerial perspective: extinction (horizon_colour.w per metre, from the visibility) toward the
// horizon's colour, brighter toward the sun.
vec3 apply_haze(vec3 c, vec3 world) {
    vec3 to = world - frame.camera_pos.xyz;
    float d = length(to);
    float f = 1.0 - exp(-frame.horizon_colour.w * d);
    vec2 h = to.xz, s = frame.sun_dir.xz;
    float toward = max(dot(h, s), 0.0) * inversesqrt(max(dot(h, h) * dot(s, s), 1e-8));
    vec3 air = mix(frame.horizon_colour.rgb, frame.horizon_sun.rgb, toward * toward);
    return mix(c, air, f);
}
uint hash_u32(uint x) {
    x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
    return x;
}
float hash01(uint x) { return float(hash_u32(x) >> 8) * (1.0 / 16777216.0); }

// The tree switch's per-pixel dither (0..1): across the switch band a tree's elements keep
// the pixels at or above its fade, its impostor those below, so between them every pixel
// is drawn once.
float switch_dither(vec2 frag) {
    uvec2 p = uvec2(frag);
    return hash01(p.x * 0x8da6b343u ^ p.y * 0xd8163841u ^ 0x9e3779b9u);
}
bool faded_out(uint tree, vec2 frag) {
    return tree > 0u && trees[tree - 1u].lod.x > 0.0 && switch_dither(frag) < trees[tree - 1u].lod.x;
}
