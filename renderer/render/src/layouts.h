#pragma once
// The descriptor set layouts (set 0 per frame, set 1 bark tiles, set 2 foliage) and the
// one pipeline layout every pipeline of the renderer shares, with the push-constant ranges
// of shaders/include/shared.h.
#include "sylva/vk/context.h"
#include "sylva/vk/resources.h"

namespace sylva::render {

struct Layouts {
    explicit Layouts(const vk::Context& ctx);
    vk::Unique<VkDescriptorSetLayout> frame, bark, foliage;
    vk::Unique<VkPipelineLayout> pipeline;
};

}  // namespace sylva::render
