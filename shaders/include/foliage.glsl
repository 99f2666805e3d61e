#include "shared.h"
// Leaf clouds (method §6): model::FoliageData, 32 bytes a cloud, and the impostor basis.
struct Cloud {
    vec4 centre_radius;  // world centre, radius in metres
    uvec4 meta;          // x tree index + 1 | species << 24, y seed, z yaw variant, w tint (float bits)
};
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_CLOUDS) readonly buffer Clouds { Cloud clouds[]; };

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

// Lit leaf colour: two-sided, with light through the leaf from behind.
vec3 shade_leaf(vec3 albedo, vec3 n, vec3 view_dir) {
    if (dot(n, view_dir) > 0.0) n = -n;  // the side facing the eye
    float through = max(dot(-n, frame.sun_dir.xyz), 0.0) * 0.35;
    return shade(albedo, n, 0.8) + albedo * frame.sun_colour.rgb * frame.sun_dir.w * through;
}
