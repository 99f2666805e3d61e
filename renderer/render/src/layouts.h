#pragma once
// The descriptor set layouts (set 0 per frame, set 1 bark tiles, set 2 foliage) and the
// one pipeline layout every forest and bake pipeline shares, with the push-constant ranges
// of shaders/include/shared.h; and the tone map pass's own (set 0 the colour it reads,
// exposure pushed).
#include "sylva/vk/context.h"
#include "sylva/vk/resources.h"

namespace sylva::render {

struct Layouts {
    explicit Layouts(const vk::Context& ctx);
    vk::Unique<VkDescriptorSetLayout> frame, bark, foliage;
    vk::Unique<VkPipelineLayout> pipeline;
    vk::Unique<VkDescriptorSetLayout> tone;
    vk::Unique<VkPipelineLayout> tone_pipeline;
};

}  // namespace sylva::render
