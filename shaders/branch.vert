#version 450
#extension GL_GOOGLE_include_directive : require
// Element meshes, instanced: every element instance reads its transform and joint palette
// by gl_InstanceIndex. Skinning (method §3): v' = Σ w_i A_{j_i} v in the element's
// stretched space, then the world similarity M·F.
#include "include/frame.glsl"
#include "include/instance.glsl"

layout(location = 0) in vec3 in_pos;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in uvec4 in_joints;
layout(location = 4) in vec4 in_weights;

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec2 v_uv;
layout(location = 3) flat out uvec3 v_meta;  // tree, seed, species

void main() {
    Instance I = inst[gl_InstanceIndex];
    float s = uintBitsToFloat(I.meta.w);
    vec3 p = vec3(in_pos.x, in_pos.y * s, in_pos.z);
    // Normals go by S⁻¹ before the rigid joint transforms; F is a similarity.
    vec3 n = vec3(in_normal.x, in_normal.y / s, in_normal.z);
    vec3 sp = vec3(0.0), sn = vec3(0.0);
    for (int i = 0; i < 4; ++i) {
        float w = in_weights[i];
        if (w > 0.0) {
            JointPose j = joints[I.meta.z + in_joints[i]];
            sp += w * (quat_rotate(j.rotation, p) + j.translation.xyz);
            sn += w * quat_rotate(j.rotation, n);
        }
    }
    vec4 h = vec4(sp, 1.0);
    vec3 w = vec3(dot(I.r0, h), dot(I.r1, h), dot(I.r2, h));
    v_normal = vec3(dot(I.r0.xyz, sn), dot(I.r1.xyz, sn), dot(I.r2.xyz, sn));
    v_world = w;
    v_uv = in_uv;
    v_meta = uvec3(I.meta.x & 0xffffffu, I.meta.y, I.meta.x >> 24);
    gl_Position = frame.view_proj * vec4(w, 1.0);
}
