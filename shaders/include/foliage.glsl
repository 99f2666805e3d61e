#include "shared.h"
// Leaf clouds (method §6): model::FoliageData, 32 bytes a cloud, and the impostor basis.
struct Cloud {
    vec4 centre_radius;  // world centre, radius in metres
    uvec4 meta;          // x tree index + 1 | species << 24, y seed, z yaw variant, w tint (float bits)
};
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_CLOUDS) readonly buffer Clouds { Cloud clouds[]; };
#ifdef SYLVA_GT
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_PREV_CLOUDS) readonly buffer PrevClouds { Cloud prev_clouds[]; };
#endif

const float kYawStep = 1.5707963;  // a quarter turn a variant

// The billboard / bake basis for a view direction d: right and up perpendicular to d.
void impostor_basis(vec3 d, out vec3 right, out vec3 up) {
    vec3 r = cross(d, vec3(0.0, 1.0, 0.0));
    if (dot(r, r) < 1e-6) r = vec3(1.0, 0.0, 0.0);
    right = normalize(r);
    up = cross(right, d);
}

vec3 rotate_y(vec3 v, float a) {
    float c = cos(a), s = sin(a);
    return vec3(c * v.x + s * v.z, v.y, -s * v.x + c * v.z);
}

// A leaf's own variety (brightness and a shift toward yellow), from its primitive: leaves
// are quads, two triangles each.
vec3 leaf_variety(uint primitive) {
    uint h = hash_u32(primitive / 2u + 0x2545f491u);
    float bright = 0.8 + 0.4 * float(h & 255u) / 255.0;
    float yellow = float((h >> 8) & 255u) / 255.0;
    return bright * mix(vec3(1.0), vec3(1.12, 1.05, 0.62), yellow * yellow * 0.5);
}

// A cloud's hue: some clouds lighter and yellower, some deeper green.
vec3 cloud_hue(uint seed) {
    float k = hash01(seed * 0x27d4eb2fu + 11u);
    return mix(vec3(0.9, 1.0, 1.05), vec3(1.1, 1.06, 0.72), k);
}

// Lit foliage at `p` of tree `tree` (index + 1; 0: none): lit as a volume — the normal is
// mostly the crown's (from its centre), partly the cloud's and the leaf's, with wrapped
// diffuse; the sun through the shadow map; the sky occluded deep in the crown; and light
// through the leaves where the eye looks toward the sun past them (strongest at the rim).
// `view_dir` from the eye to p; `lift` metres toward the sun for the shadow lookup.
// The normal foliage is lit with: mostly the crown's (from its centre), partly the cloud's
// and the leaf's (what the ground-truth normal channel reports for foliage).
vec3 foliage_normal(vec3 p, vec3 leaf_n, vec3 cloud_centre, uint tree) {
    vec3 n = normalize(p - cloud_centre + vec3(0.0, 1e-4, 0.0));
    if (tree == 0u) return n;
    vec3 nc = p - trees[tree - 1u].crown.xyz;
    return normalize(normalize(nc + vec3(0.0, 1e-4, 0.0)) * 0.6 + n * 0.3 + leaf_n * 0.1);
}

vec3 shade_foliage(vec3 albedo, vec3 p, vec3 leaf_n, vec3 cloud_centre, uint tree, vec3 view_dir, float lift) {
    vec3 n = foliage_normal(p, leaf_n, cloud_centre, tree);
    float ao = 0.85, rim = 1.0;
    if (tree > 0u) {
        TreeData T = trees[tree - 1u];
        float d = length(p - T.crown.xyz) / T.crown.w;
        if (occlusion_on()) ao = crown_occlusion(p, T.crown, 0.4);
        rim = smoothstep(0.35, 1.0, d);
    }
    vec3 L = frame.sun_dir.xyz;
    float vis = sun_visibility(p, n, lift);
    float wrap = max((dot(n, L) + 0.45) / 1.45, 0.0);
    float h = n.y * 0.5 + 0.5;
    vec3 ambient = mix(frame.ground.rgb * 0.6, frame.sky_colour.rgb, h) * frame.sky_colour.w;
    float toward = max(dot(view_dir, L), 0.0);
    float through = toward * toward * toward * toward * (0.25 + 0.75 * rim) * 0.9;
    vec3 sun = frame.sun_colour.rgb * frame.sun_dir.w * vis;
    return albedo * (sun * (wrap + through) + ambient * ao);
}
