#pragma once
// Per-frame resources: FrameResources (the frame uniforms, the per-frame buffers and set 0),
// and BakeKey, what the last impostor bake depended on.
#include <array>
#include <cstdint>
#include <cstring>

#include <glm/glm.hpp>

#include "gpu_types.h"
#include "sylva/frame/frame_params.h"
#include "sylva/model/terrain.h"
#include "sylva/model/undergrowth.h"
#include "sylva/vk/descriptors.h"
#include "sylva/vk/resources.h"

namespace sylva::render {

// What a bake depends on (the view's directions, then the sun's; layers): the bake is
// unlit, so it is redone only when the view direction or the sun's direction changes
// (method §6), not for every frame nor for the light's colours.
inline constexpr std::uint32_t kMaxLeafSlots = 12;  // leaf kinds baked in one frame

struct BakeKey {
    glm::vec4 dirs[gpu::kMaxImpostorDirections + 1];
    glm::uvec4 params;
    std::uint32_t slot_leaf[kMaxLeafSlots];  // leaf texture layer of each baked slot
    bool operator==(const BakeKey& o) const { return std::memcmp(this, &o, sizeof *this) == 0; }
};

// Impostor bakes outlive a view: the bake directions are made for the camera's orientation
// snapped to whole steps of this many degrees of yaw and pitch (roll left out), not for the
// camera itself, so every view within one step bakes the same layers — a bake is reused
// until the view turns into the next step, and a frame never depends on which views came
// before it. A cloud takes the baked direction nearest to it, as it does within one view,
// where the 3×3 grid leaves up to about 10° between a cloud's direction and the nearest
// baked one; the snap adds at most 2° of yaw and 2° of pitch to that. The benchmark's orbit
// (0.5° a frame) bakes every 8th frame instead of every frame.
inline constexpr float kBakeStepDegrees = 4.0f;
// The camera-to-world rotation the bake directions are made for (columns right, up, back):
// the view's forward direction snapped to kBakeStepDegrees of yaw and pitch, level (world
// up); looking straight up or down, the right vector's yaw snapped.
glm::mat3 bake_rotation(const glm::mat4& view);

// The per-species and per-frame values write_uniforms() needs beyond FrameParams.
struct UniformInputs {
    std::array<glm::vec4, gpu::kMaxSpecies> bark_tint{}, leaf_colour{};  // leaf_colour: rgb summer's, w texture layer and slot
    // Per season (model::Season), per species: the leaf colour (rgb) the frame's season takes.
    std::array<std::array<glm::vec3, gpu::kMaxSpecies>, 4> season_leaf{};
    const std::vector<int>* species_exemplar = nullptr;  // per species: its exemplar
    std::uint32_t needle_species = 0;                    // a bit per species whose leaves are needles (the floor's litter)
    glm::uvec4 bark_params{};                            // of the frame's bark configuration
    std::uint32_t bark_layers_per_set = 0;
    float cloud_radius = 1.0f;
    std::uint32_t impostor_size = 0, impostor_layers = 0;
    const frame::ShadowCascades* cascades = nullptr;       // this frame's (count 0: no shadows)
    std::array<std::uint32_t, kMaxLeafSlots> slot_leaf{};  // leaf texture of each impostor slot
    std::uint32_t slots = 0;
    const std::vector<int>* exemplar_position = nullptr;  // exemplar → its set in the bound bark array
    std::uint32_t sun_layer = 0;                          // first impostor layer baked along the sun
    glm::vec4 ground_ao{0.0f};                            // the ground occlusion map's rectangle (zw 0: none)
    glm::vec4 terrain_lattice{0.0f, 0.0f, 1.0f, 0.0f};    // the ground lattice's cell (0, 0) (xy) and cell size (z)
    glm::ivec4 terrain_grid{1, 1, 0, 0};                  // the height texture's samples a side
};

// The frame uniforms (FrameUniforms), the host-visible instance, joint-palette, leaf-cloud,
// tree and shadow-caster buffers (grown by doubling, capped at one storage buffer's range;
// never shrunk, so a steady stream of frames allocates nothing), and set 0 that binds them
// with the element quads.
class FrameResources {
public:
    FrameResources(const vk::Context& ctx, VkDescriptorSetLayout layout, const vk::Buffer& quads);
    // Grows the buffers for this many records and re-points set 0 when one was re-made.
    // The previous pose's buffers grow only for frames with the motion channel (`motion`).
    void ensure(std::size_t instances, std::size_t joints, std::size_t clouds, std::size_t trees, std::size_t casters, bool motion = false,
                std::size_t far_trees = 0);
    // The frame's records, its clouds (`clouds`), their drawing order as impostors
    // (frame::CloudOrder::indices(); null: not drawn as impostors) and the shadow casters
    // (null: no shadow pass).
    void upload(const model::FrameInstances& frame, bool clouds, const std::vector<std::uint32_t>* cloud_order,
                const std::vector<std::uint32_t>* casters);
    // The previous pose for the motion channel (aux frames): `previous` aligned with `frame`,
    // or `frame` itself when null.
    void upload_previous(const model::FrameInstances& frame, const model::FrameInstances* previous);
    // Points set 0 at the whole-tree bakes (their entries and atlases; after they are re-made).
    void bind_far(const vk::Buffer& entries, VkImageView albedo, VkImageView surface, VkSampler sampler);
    // The view's ground patches (model::TerrainLod::patches, at most kMaxTerrainPatches of
    // them), grown like the other buffers.
    static constexpr std::size_t kMaxTerrainPatches = std::size_t(1) << 16;
    void upload_terrain_patches(const std::vector<model::TerrainPatch>& patches);
    // The view's undergrowth cards (model::select_undergrowth), grown like the other buffers.
    void upload_undergrowth(const std::vector<model::UndergrowthCard>& cards);
    // Points set 0 at the terrain's height texture (after it is re-made).
    void bind_terrain(VkImageView heights, VkSampler sampler);
    // Points set 0 at the undergrowth's card art.
    void bind_undergrowth_art(VkImageView art, VkSampler sampler);
    // Points set 0 at the shadow map and the ground occlusion map (after either is re-made).
    void bind_maps(VkImageView shadow_map, VkSampler shadow_sampler, VkImageView ground_ao, VkSampler ground_sampler);
    // Writes the frame uniforms; returns the bake key of this frame (the bake directions of the
    // view's snapped orientation, bake_rotation()).
    BakeKey write_uniforms(const frame::FrameParams& params, const UniformInputs& in);
    VkDescriptorSet set() const { return set_; }
    // The coverage slots of a w × h frame, cleared (FrameParams::coverage); coverage_counts()
    // reads them after the frame: per tree id the pixels it was drawn on, and the pixels where
    // more trees met than a pixel has slots.
    // Returns the bit-set words a pixel (0: the slots).
    std::uint32_t clear_coverage(std::uint32_t w, std::uint32_t h, std::size_t trees);
    void coverage_counts(std::uint32_t w, std::uint32_t h, std::size_t trees, std::vector<std::uint32_t>& counts,
                         std::uint64_t& overflow) const;
    std::uint32_t coverage_words() const { return coverage_words_; }

private:
    const vk::Context& ctx_;
    vk::DescriptorPool pool_;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
    vk::Buffer uniforms_, instances_, palette_, clouds_, cloud_order_, trees_, casters_, far_trees_;
    vk::Buffer prev_instances_, prev_palette_, prev_clouds_;  // the previous pose (motion; aux frames)
    vk::Buffer coverage_;                                     // per-tree coverage (FrameParams::coverage), host-visible
    vk::Buffer terrain_patches_;                              // the view's ground patches
    vk::Buffer undergrowth_;                                  // the view's undergrowth cards
    std::uint32_t coverage_words_ = 0;
};

}  // namespace sylva::render
