#pragma once
// The renderer's GPU-side data layouts: target formats, the std140/std430 mirrors of the
// shader structs, vertex formats, push constants, and the render-target configurations.
#include <cstddef>
#include <cstdint>
#include <tuple>

#include <vulkan/vulkan.h>
#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include "shaders/include/shared.h"
#include "sylva/frame/shadow.h"
#include "sylva/model/terrain.h"

namespace sylva::render::gpu {

inline constexpr VkFormat kColourFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
inline constexpr VkFormat kDistanceFormat = VK_FORMAT_R32_SFLOAT;
inline constexpr VkFormat kIdFormat = VK_FORMAT_R32_UINT;
inline constexpr VkFormat kNormalFormat = VK_FORMAT_R16G16B16A16_SFLOAT;  // world normal (ground truth)
inline constexpr VkFormat kMotionFormat = VK_FORMAT_R32G32_SFLOAT;        // pixels moved since the previous frame (ground truth)
inline constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
// The tone map pass's target (and the forest pass's with Config::tone): 8-bit sRGB codes;
// the shaders write display values and the store applies the transfer function
// (shaders/include/tone.glsl).
inline constexpr VkFormat kToneFormat = VK_FORMAT_R8G8B8A8_SRGB;
// The impostor bake (method §6): directions × yaw variants layers of RGBA16F (lit colour,
// alpha the depth offset along the direction in cloud radii; 4 where no leaf is).
inline constexpr VkFormat kImpostorFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
// Binding numbers, push-constant offsets and array limits come from
// shaders/include/shared.h, which the shaders include too; the static_asserts in this
// header tie the C++ sizes to them.
inline constexpr std::uint32_t kMaxImpostorDirections = SYLVA_MAX_IMPOSTOR_DIRECTIONS;
inline constexpr std::uint32_t kMaxSpecies = SYLVA_MAX_SPECIES;
inline constexpr std::uint32_t kMaxShadowCascades = SYLVA_MAX_SHADOW_CASCADES;
static_assert(kMaxShadowCascades == frame::kMaxShadowCascades);
// The shadow map: one D32 layer a cascade, sampled with depth comparison.
inline constexpr VkFormat kShadowFormat = VK_FORMAT_D32_SFLOAT;
// The ground occlusion map: a top-down R16F (sky visibility, 1 open ground).
// r the sky a ground point sees; g, b what of it no needle-leaved, no broadleaved crown covers.
inline constexpr VkFormat kGroundOcclusionFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
inline constexpr std::uint32_t kGroundOcclusionSize = SYLVA_GROUND_OCCLUSION_SIZE;

static_assert(SYLVA_TERRAIN_PATCH_CELLS == model::TerrainLod::kPatchCells, "the ground pass draws model::TerrainLod's patches");

// std140 mirror of shaders/include/frame.glsl.
struct FrameUniforms {
    glm::mat4 view_proj;
    glm::mat4 inv_view_proj;
    glm::vec4 camera_pos;
    glm::vec4 sun_dir;
    glm::vec4 sun_colour;
    glm::vec4 sky_colour;
    glm::vec4 horizon_colour;
    glm::vec4 ground;
    glm::vec4 bark[kMaxSpecies];                          // rgb tint, w first texture layer of the species' exemplar
    glm::uvec4 bark_params;                               // x edge colours, y variants, z enabled, w BarkDiagnostic
    glm::vec4 leaf[kMaxSpecies];                          // per species: rgb leaf colour
    glm::vec4 impostor_dirs[kMaxImpostorDirections + 1];  // then the sun's bake direction
    glm::uvec4 impostor_params;                           // x directions, y yaw variants, z flat billboards, w first sun layer
    glm::vec4 cloud;                                      // x leaf cloud radius
    glm::mat4 shadow_vp[frame::kMaxShadowCascades];
    glm::vec4 shadow_cascade[frame::kMaxShadowCascades];  // x metres a texel
    glm::vec4 shadow_params;                              // x cascades, y filter radius (texels), z 1 / resolution, w ambient occlusion
    glm::vec4 ground_ao;                                  // ground occlusion map: xy corner (world x, z), zw size
    glm::mat4 prev_view_proj;                             // the previous frame's camera (motion)
    glm::vec4 viewport;                                   // xy the frame's size in pixels, z 1: record per-tree coverage
    glm::vec4 bake;                                       // x 1: a whole-tree bake (unlit albedo)
    glm::vec4 projection;        // x kind (0 perspective, 1 fisheye, 2 orthographic), fisheye: yz NDC per radian, w the cosine it clips at
    glm::vec4 projection_depth;  // fisheye: x near, y 1 / (far − near), z half the field of view (radians)
    glm::vec4 prev_projection;   // the previous frame's camera's projection
    glm::vec4 view_axis;         // xyz the camera's view direction (world)
    glm::vec4 tone;              // x exposure (Config::tone: the forest pass writes the 8-bit frame)
    glm::vec4 sky_perez[5];      // a physical sky's Perez coefficients A…E for (Y, x, y)
    glm::vec4 sky_zenith;        // its zenith's (Y, x, y) over the distribution there
    glm::vec4 sky_params;        // x radiance scale (0: the gradient sky), y the gradient's exponent
    glm::vec4 horizon_sun;       // rgb the haze's colour toward the sun
    glm::uvec4 floor_params;     // x the needle-leaved species (a bit each), y 1: the forest floor
    glm::vec4 terrain_lattice;   // xy world x, z of the ground lattice's cell (0, 0), z metres a cell
    glm::ivec4 terrain_grid;     // the height texture's samples a side
};
static_assert(sizeof(FrameUniforms) == 2 * 64 + 6 * 16 + kMaxSpecies * 16 + 16 + kMaxSpecies * 16 + (kMaxImpostorDirections + 1) * 16 + 32 +
                                           frame::kMaxShadowCascades * 80 + 32 + 64 + 32 + 64 + 16 + 11 * 16,
              "FrameUniforms must match frame.glsl's std140 layout");

// Per quad of every element mesh (shaders/include/bark.glsl): edge identities S, E, N, W
// and the quad's polygon type and base UV.
struct QuadData {
    glm::uvec4 edges;
    glm::vec4 base;  // u, v of corner a; z polygon type
};
static_assert(sizeof(QuadData) == 32);

struct Vertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
    glm::u16vec4 joints;
    glm::vec4 weights;
};

struct LeafVertex {
    glm::vec3 position;
    glm::vec3 normal;
    glm::vec2 uv;
};
static_assert(offsetof(LeafVertex, position) == offsetof(Vertex, position) && offsetof(LeafVertex, normal) == offsetof(Vertex, normal) &&
              offsetof(LeafVertex, uv) == offsetof(Vertex, uv));

// Push constants of the tessellation stages (shaders/include/tessellation.glsl).
struct TessellationConstants {
    float max_level, alpha, full_detail_distance, half_distance, lod_distance;
};
static_assert(sizeof(TessellationConstants) == SYLVA_PUSH_TESSELLATION_SIZE);
static_assert(SYLVA_PUSH_TESSELLATION_OFFSET + SYLVA_PUSH_TESSELLATION_SIZE <= SYLVA_PUSH_BARK_OFFSET);
// The bark draw: first quad of the element, primitives a quad.
struct BarkDrawConstants {
    std::uint32_t quad_base, prims_per_quad;
};
static_assert(sizeof(BarkDrawConstants) == SYLVA_PUSH_BARK_SIZE);
static_assert(SYLVA_PUSH_BARK_OFFSET + SYLVA_PUSH_BARK_SIZE <= SYLVA_PUSH_BAKE_OFFSET);
static_assert(SYLVA_PUSH_BAKE_OFFSET + SYLVA_PUSH_BAKE_SIZE <= SYLVA_PUSH_SHADOW_OFFSET);
// The tone map pass (its own pipeline layout).
struct ToneConstants {
    float exposure;
};
static_assert(sizeof(ToneConstants) == SYLVA_PUSH_TONE_SIZE);

// Two render-target configurations: one sample with the depth and id outputs (what EXR
// needs), or 4× MSAA colour only (resolved); and one sample colour only.
struct Config {
    std::uint32_t samples = 1;
    bool aux = true;  // the depth and id outputs (1 sample only)
    bool gt = false;  // with aux: the normal and motion outputs and the per-tree coverage (ground truth)
    // One sample, no aux, and only the 8-bit colour read back (or none): the forest pass
    // tone-maps its own fragments into the 8-bit target (kToneFormat), and the tone map pass
    // does not run (a full-screen pass saved: 6-10 ms at 1280×720 on lavapipe).
    bool tone = false;
    // The camera is a fisheye: the forest pipelines are specialized for it (SYLVA_SPEC_FISHEYE,
    // shaders/include/projection.glsl); the targets are the same.
    bool fisheye = false;
    bool resolves() const { return samples > 1; }
    std::uint32_t colour_attachments() const { return gt ? 5u : aux ? 3u : 1u; }
    // What the render targets and the forest render pass depend on.
    auto targets_tie() const { return std::tuple(samples, aux, gt, tone); }
    auto tie() const { return std::tuple_cat(targets_tie(), std::tuple(fisheye)); }
    bool operator<(const Config& o) const { return tie() < o.tie(); }
    bool operator==(const Config& o) const { return tie() == o.tie(); }
};

}  // namespace sylva::render::gpu
