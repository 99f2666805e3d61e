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

void main() {
    skin(uint(gl_InstanceIndex), c_world, c_normal, c_meta);
    c_normal = normalize(c_normal);
    c_uv = in_uv;
}
