#include "shared.h"
// Per-frame constants, shared by every pipeline (renderer/render/src/gpu_types.h, FrameUniforms).
layout(set = SYLVA_SET_FRAME, binding = SYLVA_BINDING_FRAME, std140) uniform Frame {
    mat4 view_proj;
    mat4 inv_view_proj;
    vec4 camera_pos;      // xyz
    vec4 sun_dir;         // xyz toward the sun (normalised), w intensity
    vec4 sun_colour;      // rgb
    vec4 sky_colour;      // rgb zenith, w ambient strength
    vec4 horizon_colour;  // rgb, w haze density per metre
    vec4 ground;          // rgb albedo, w half size of the ground quad
    vec4 bark[SYLVA_MAX_SPECIES];        // per species: rgb bark tint, w first texture layer of its exemplar
    uvec4 bark_params;    // x edge colours, y variants, z 1 when bark tiles are loaded, w diagnostic (BarkDiagnostic)
    vec4 leaf[SYLVA_MAX_SPECIES];        // per species: rgb leaf colour (linear)
    vec4 impostor_dirs[SYLVA_MAX_IMPOSTOR_DIRECTIONS];  // the bake directions (unit, world), one per impostor bucket
    uvec4 impostor_params;  // x directions, y yaw variants, z 1 for flat billboards (no depth)
    vec4 cloud;             // x the leaf cloud's radius (model units)
} frame;
