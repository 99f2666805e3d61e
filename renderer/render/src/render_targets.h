#pragma once
// The forest pass's render targets for one size and configuration — colour (multisampled
// and resolved with 4× MSAA), view distance and tree id (with the aux outputs), depth — its
// framebuffer, and the host-visible buffers the readback pass copies them into. Re-made
// only when the size or configuration changes.
#include <cstdint>

#include "gpu_types.h"
#include "sylva/vk/resources.h"

namespace sylva::render {

struct RenderTargets {
    std::uint32_t width = 0, height = 0;
    gpu::Config config;
    vk::Image colour, distance, id, depth, resolve;
    vk::Unique<VkFramebuffer> framebuffer;
    vk::Buffer colour_read, distance_read, id_read;
    // The image the colour is read from: the resolve target with MSAA, else colour.
    VkImage colour_result() const { return config.resolves() ? resolve.get() : colour.get(); }
    bool matches(std::uint32_t w, std::uint32_t h, gpu::Config c) const { return framebuffer && width == w && height == h && config == c; }
};

// Re-makes `t` for `w`×`h` and `c` unless it already matches; `pass` is the forest pass's
// render pass of that configuration (attachment order: ForestPass::attachments).
void ensure_targets(const vk::Context& ctx, RenderTargets& t, std::uint32_t w, std::uint32_t h, gpu::Config c, VkRenderPass pass);

}  // namespace sylva::render
