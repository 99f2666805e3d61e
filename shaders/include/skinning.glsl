// Skinning (method §3): v' = Σ w_i A_{j_i} v in the element's stretched space, then the
// world similarity M·F. Normals go by S⁻¹ before the rigid joint transforms.
layout(location = 0) in vec3 in_pos;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in uvec4 in_joints;
layout(location = 4) in vec4 in_weights;

void skin(uint index, out vec3 world, out vec3 normal, out uvec3 meta) {
    Instance I = inst[index];
    float s = uintBitsToFloat(I.meta.w);
    vec3 p = vec3(in_pos.x, in_pos.y * s, in_pos.z);
    vec3 n = vec3(in_normal.x, in_normal.y / s, in_normal.z);
    precise vec3 sp = vec3(0.0);
    vec3 sn = vec3(0.0);
    for (int i = 0; i < 4; ++i) {
        float w = in_weights[i];
        if (w > 0.0) {
            JointPose j = joints[I.meta.z + in_joints[i]];
            sp += w * (quat_rotate(j.rotation, p) + j.translation.xyz);
            sn += w * quat_rotate(j.rotation, n);
        }
    }
    precise vec4 h = vec4(sp, 1.0);
    world = vec3(dot(I.r0, h), dot(I.r1, h), dot(I.r2, h));
    normal = vec3(dot(I.r0.xyz, sn), dot(I.r1.xyz, sn), dot(I.r2.xyz, sn));
    // x tree index + 1; y seed; z species, bit 16 set on the trunk (model::kTrunkBit).
    meta = uvec3(I.meta.x & 0x7fffffu, I.meta.y, (I.meta.x >> 24) | ((I.meta.x & 0x800000u) >> 7));
}

#ifdef SYLVA_GT
// The same vertex in the previous frame's pose (motion).
void skin_previous(uint index, out vec3 world, out vec3 normal) {
    Instance I = prev_inst[index];
    float s = uintBitsToFloat(I.meta.w);
    vec3 p = vec3(in_pos.x, in_pos.y * s, in_pos.z);
    vec3 n = vec3(in_normal.x, in_normal.y / s, in_normal.z);
    vec3 sp = vec3(0.0), sn = vec3(0.0);
    for (int i = 0; i < 4; ++i) {
        float w = in_weights[i];
        if (w > 0.0) {
            JointPose j = prev_joints[I.meta.z + in_joints[i]];
            sp += w * (quat_rotate(j.rotation, p) + j.translation.xyz);
            sn += w * quat_rotate(j.rotation, n);
        }
    }
    vec4 h = vec4(sp, 1.0);
    world = vec3(dot(I.r0, h), dot(I.r1, h), dot(I.r2, h));
    normal = normalize(vec3(dot(I.r0.xyz, sn), dot(I.r1.xyz, sn), dot(I.r2.xyz, sn)));
}
#endif
