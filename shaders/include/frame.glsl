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
    vec4 ground;          // rgb albedo, w how far the ground reaches about the camera
    vec4 bark[SYLVA_MAX_SPECIES];        // per species: rgb bark tint, w first texture layer of its exemplar
    uvec4 bark_params;    // x edge colours, y variants, z 1 when bark tiles are loaded, w diagnostic (BarkDiagnostic)
    vec4 leaf[SYLVA_MAX_SPECIES];        // per species: rgb leaf colour (linear), w leaf texture layer + 256 × impostor slot
    vec4 impostor_dirs[SYLVA_MAX_IMPOSTOR_DIRECTIONS + 1];  // the bake directions (unit, world), one per impostor bucket, then the sun's
    uvec4 impostor_params;  // x directions, y yaw variants, z 1 for flat billboards (no depth), w first layer baked along the sun
    vec4 cloud;             // x the leaf cloud's radius (model units)
    mat4 shadow_vp[SYLVA_MAX_SHADOW_CASCADES];  // world → cascade clip space
    vec4 shadow_cascade[SYLVA_MAX_SHADOW_CASCADES];  // x metres a texel
    vec4 shadow_params;     // x cascades (0: no shadows), y filter radius in texels, z 1 / resolution, w 1 with ambient occlusion
    vec4 ground_ao;         // the ground occlusion map's rectangle: xy world x, z of its corner, zw size (0: none)
    mat4 prev_view_proj;    // the previous frame's camera (motion)
    vec4 viewport;          // xy the frame's size in pixels, z 1 when per-tree coverage is recorded
    vec4 bake;              // x 1: a whole-tree bake (every surface writes its unlit albedo)
    // The camera's projection (projection.glsl): x 0 perspective, 1 fisheye, 2 orthographic;
    // a fisheye's view_proj is its view matrix, yz NDC x, y per radian off the axis (z < 0:
    // y down), w the cosine of the angle off the axis it clips at (10° past the circle).
    vec4 projection;
    vec4 projection_depth;  // fisheye: x near, y 1 / (far − near), z half the field of view (radians)
    vec4 prev_projection;   // the previous frame's camera's, as projection (with prev_view_proj)
    vec4 view_axis;         // xyz the camera's view direction (unit, world)
    vec4 tone;              // x exposure (SYLVA_TONE: the forest pass writes the 8-bit frame)
    // The sky (lighting.glsl's sky_radiance; renderer/scene daylight.h): a physical sky's
    // Perez coefficients A…E for (Y, x, y) and its zenith's values over the distribution
    // there; x its radiance's scale (0: the gradient), y the gradient's exponent; the haze's
    // colour toward the sun (horizon_colour: away from it).
    vec4 sky_perez[5];
    vec4 sky_zenith;
    vec4 sky_params;
    vec4 horizon_sun;
    uvec4 floor_params;     // x the needle-leaved species (a bit each), y 1: the forest floor (ground.frag)
    vec4 terrain_lattice;   // the ground's lattice: xy world x, z of cell (0, 0), z metres a cell
    ivec4 terrain_grid;     // the height texture's samples a side (x, z); their cells are the lattice's
} frame;

#ifdef SYLVA_TONE
#include "tone.glsl"
#endif
// What a forest fragment stores as its colour: the linear colour, or with SYLVA_TONE (one
// sample, no linear or aux readback: gpu::Config::tone) its display value through the tone
// map, which the 8-bit sRGB target encodes, so no full-screen pass follows (the same
// arithmetic as the tone map pass; alpha 1).
vec4 frame_colour(vec4 linear) {
#ifdef SYLVA_TONE
    float e = frame.tone.x;
    return vec4(tone_display(linear.r, e), tone_display(linear.g, e), tone_display(linear.b, e), 1.0);
#else
    return linear;
#endif
}
