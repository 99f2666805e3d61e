// One element instance (model::InstanceData, 64 bytes).
struct Instance {
    vec4 r0;     // rows of the 3×4 world matrix M·T
    vec4 r1;
    vec4 r2;
    uvec4 meta;  // x tree index + 1, y seed, z species, w stretch (float bits)
};
layout(std430, set = 0, binding = 1) readonly buffer Instances { Instance inst[]; };
