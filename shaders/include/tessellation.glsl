#include "shared.h"
// Tessellation parameters (model::TessellationParams) as specialization-free push constants.
layout(push_constant) uniform Tessellation {  // at SYLVA_PUSH_TESSELLATION_OFFSET (0)
    float max_level;
    float alpha;
    float full_detail_distance;
    float half_distance;
    float lod_distance;
} tess;
