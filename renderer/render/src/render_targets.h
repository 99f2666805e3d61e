#pragma once
// The render targets of one size and configuration (RenderTargets), with the readback
// buffers, and the functions that make them.
#include <cstdint>

#include "gpu_types.h"
#include "sylva/vk/descriptors.h"
#include "sylva/vk/resources.h"

namespace sylva::render {

// The forest pass's targets — colour (multisampled and resolved with 4× MSAA), view
// distance and tree id (with the aux outputs), depth — and framebuffer; the tone map
// pass's 8-bit target, framebuffer and the descriptor set through which it reads the
// colour (with Config::tone the 8-bit target is the forest pass's colour attachment, and
// there is no linear colour); and the host-visible buffers the readback pass copies them into (host-cached
// where the device has such memory). Re-made only when the size or configuration changes.
struct RenderTargets {
    std::uint32_t width = 0, height = 0;
    gpu::Config config;
    vk::Image colour, distance, id, normal, motion, depth, resolve;
    vk::Unique<VkFramebuffer> framebuffer;
    vk::Image tone;
    vk::Unique<VkFramebuffer> tone_framebuffer;
    vk::DescriptorPool tone_pool;
    VkDescriptorSet tone_set = VK_NULL_HANDLE;
    vk::Buffer colour_read, distance_read, id_read, normal_read, motion_read, tone_read;
    // The image the colour is read from: the resolve target with MSAA, else colour.
    VkImage colour_result() const { return config.resolves() ? resolve.get() : colour.get(); }
    bool matches(std::uint32_t w, std::uint32_t h, gpu::Config c) const {
        return framebuffer && width == w && height == h && config.targets_tie() == c.targets_tie();
    }
};

// What the tone map pass needs to make its part of the targets.
struct ToneTargetInputs {
    VkRenderPass pass = VK_NULL_HANDLE;                 // of ToneMapPass::attachments
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;  // Layouts::tone
    VkSampler sampler = VK_NULL_HANDLE;                 // nearest (the shader fetches texels)
};

// Re-makes `t` for `w`×`h` and `c` unless it already matches; `pass` is the forest pass's
// render pass of that configuration (attachment order: ForestPass::attachments).
void ensure_targets(const vk::Context& ctx, RenderTargets& t, std::uint32_t w, std::uint32_t h, gpu::Config c, VkRenderPass pass,
                    const ToneTargetInputs& tone);
// The linear colour's readback buffer, made on the first frame that reads it back (EXR,
// tests): 8 bytes a pixel that an 8-bit frame never needs.
void ensure_linear_readback(const vk::Context& ctx, RenderTargets& t);

}  // namespace sylva::render
