#version 450
#extension GL_GOOGLE_include_directive : require
// Near elements: skinned control points for the tessellation stages (world space).
#include "include/frame.glsl"
#include "include/instance.glsl"
#include "include/skinning.glsl"

layout(location = 0) out vec3 c_world;
layout(location = 1) out vec3 c_normal;
layout(location = 2) out vec2 c_uv;
layout(location = 3) flat out uvec3 c_meta;
#ifdef SYLVA_GT
layout(location = 4) out vec3 c_prev_world;
layout(location = 5) out vec3 c_prev_normal;
#endif

void main() {
    skin(uint(gl_InstanceIndex), c_world, c_normal, c_meta);
    c_normal = normalize(c_normal);
#ifdef SYLVA_GT
    skin_previous(uint(gl_InstanceIndex), c_prev_world, c_prev_normal);
#endif
    c_uv = in_uv;
}
