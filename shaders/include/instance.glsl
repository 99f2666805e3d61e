#include "shared.h"
// One element instance (model::InstanceData, 64 bytes) and the joint palette
// (model::JointPose, 32 bytes a joint).
struct Instance {
    vec4 r0;     // rows of the 3×4 world matrix M·F (a similarity)
    vec4 r1;
    vec4 r2;
    uvec4 meta;  // x tree index + 1 (low 24 bits) | species << 24, y seed, z first joint, w stretch (float bits)
};
struct JointPose {
    vec4 rotation;     // quaternion xyzw
    vec4 translation;  // xyz
};
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_INSTANCES) readonly buffer Instances { Instance inst[]; };
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_PALETTE) readonly buffer Palette { JointPose joints[]; };
#ifdef SYLVA_GT
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_PREV_INSTANCES) readonly buffer PrevInstances { Instance prev_inst[]; };
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_PREV_PALETTE) readonly buffer PrevPalette { JointPose prev_joints[]; };
#endif

vec3 quat_rotate(vec4 q, vec3 v) {
    vec3 t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

