#pragma once
// The impostor bake pass (method §6): the leaf cloud at the origin drawn once per impostor
// layer (bake direction × yaw variant) into its layer of the impostor array, which the
// forest pass then samples. Writes: one colour layer (sampled before, by the last frame's
// forest pass, and after, by this frame's) and a depth buffer no one else uses.
#include <cstdint>
#include <span>

#include "foliage_resources.h"
#include "sylva/vk/commands.h"
#include "sylva/vk/render_pass.h"

namespace sylva::render {

struct ImpostorBakePass {
    static vk::RenderPassDesc attachments();
    // Records the bake of `layers` layers with `pipeline` in `pass` (of attachments()),
    // sets 0–2 bound with `sets`.
    // Bakes `layers` layers of each slot's block (slot s: layers s·block + [0, layers)), each
    // slot with its leaf texture.
    static void record(vk::CommandList& cmd, VkRenderPass pass, const FoliageResources& foliage, std::span<const std::uint32_t> slot_leaf,
                       std::uint32_t block, std::uint32_t layers, VkPipeline pipeline, VkPipelineLayout layout, const VkDescriptorSet* sets,
                       std::uint32_t set_count);
};

}  // namespace sylva::render
