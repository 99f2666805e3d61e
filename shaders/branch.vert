#version 450
#extension GL_GOOGLE_include_directive : require
// Element meshes, instanced: every element instance reads its transform by gl_InstanceIndex.
#include "include/frame.glsl"
#include "include/instance.glsl"

layout(location = 0) in vec3 in_pos;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec2 v_uv;
layout(location = 3) flat out uvec3 v_meta;  // tree, seed, species

void main() {
    Instance I = inst[gl_InstanceIndex];
    vec4 p = vec4(in_pos, 1.0);
    vec3 w = vec3(dot(I.r0, p), dot(I.r1, p), dot(I.r2, p));
    // M·T = F·S with F a similarity and S a stretch along local y: normals go by F·S⁻¹,
    // i.e. (M·T)·S⁻², which avoids a per-vertex matrix inverse.
    float s = uintBitsToFloat(I.meta.w);
    vec3 nl = vec3(in_normal.x, in_normal.y / (s * s), in_normal.z);
    v_normal = vec3(dot(I.r0.xyz, nl), dot(I.r1.xyz, nl), dot(I.r2.xyz, nl));
    v_world = w;
    v_uv = in_uv;
    v_meta = I.meta.xyz;
    gl_Position = frame.view_proj * vec4(w, 1.0);
}
