#include "shared.h"
// The shadow pass's casters: per cascade, runs of record indices (element instances) and
// cloud indices (render::ShadowCasters), drawn instanced with firstInstance at the run, and
// the cascade being drawn.
layout(std430, set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_CASTERS) readonly buffer Casters { uint casters[]; };
layout(push_constant) uniform Shadow { layout(offset = SYLVA_PUSH_SHADOW_OFFSET) uint cascade; } shadow;
