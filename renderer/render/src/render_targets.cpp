// Render targets and readback buffers of the forest pass (see render_targets.h).
#include "render_targets.h"

#include <vector>

#include "sylva/vk/render_pass.h"

namespace sylva::render {

void ensure_targets(const vk::Context& ctx, RenderTargets& t, std::uint32_t w, std::uint32_t h, gpu::Config c, VkRenderPass pass) {
    if (t.matches(w, h, c)) return;
    t = RenderTargets{};
    t.width = w;
    t.height = h;
    t.config = c;
    const auto s = static_cast<VkSampleCountFlagBits>(c.samples);
    const VkImageUsageFlags attach = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    const VkImageAspectFlags colour = VK_IMAGE_ASPECT_COLOR_BIT;
    std::vector<VkImageView> views;
    t.colour = vk::Image(ctx, {gpu::kColourFormat, w, h, attach | (c.resolves() ? VkImageUsageFlags(0) : VkImageUsageFlags(VK_IMAGE_USAGE_TRANSFER_SRC_BIT)),
                               s, colour, 1, 1, false, "colour target"});
    views.push_back(t.colour.view());
    if (c.aux) {
        t.distance = vk::Image(ctx, {gpu::kDistanceFormat, w, h, attach | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, s, colour, 1, 1, false, "distance target"});
        t.id = vk::Image(ctx, {gpu::kIdFormat, w, h, attach | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, s, colour, 1, 1, false, "tree id target"});
        views.push_back(t.distance.view());
        views.push_back(t.id.view());
    }
    t.depth = vk::Image(ctx, {gpu::kDepthFormat, w, h, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, s, VK_IMAGE_ASPECT_DEPTH_BIT, 1, 1, false,
                              "depth target"});
    views.push_back(t.depth.view());
    if (c.resolves()) {
        t.resolve = vk::Image(ctx, {gpu::kColourFormat, w, h, attach | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, VK_SAMPLE_COUNT_1_BIT, colour, 1, 1,
                                    false, "resolved colour target"});
        views.push_back(t.resolve.view());
    }
    t.framebuffer = vk::create_framebuffer(ctx, pass, views, w, h, "forest targets");
    const VkDeviceSize px = VkDeviceSize(w) * h;
    t.colour_read = vk::Buffer(ctx, px * 8, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "colour readback");
    if (c.aux) {
        t.distance_read = vk::Buffer(ctx, px * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "distance readback");
        t.id_read = vk::Buffer(ctx, px * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, "tree id readback");
    }
}

}  // namespace sylva::render
