#version 450
#extension GL_GOOGLE_include_directive : require
// Element meshes, instanced and untessellated (far elements): every element instance reads
// its transform and joint palette by gl_InstanceIndex.
#include "include/frame.glsl"
#include "include/instance.glsl"
#include "include/skinning.glsl"

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec2 v_uv;
layout(location = 3) flat out uvec3 v_meta;  // tree, seed, species

void main() {
    skin(v_world, v_normal, v_meta);
    v_uv = in_uv;
    gl_Position = frame.view_proj * vec4(v_world, 1.0);
}
