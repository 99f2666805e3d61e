// The ground occlusion pass (see ground_occlusion_pass.h).
#include "ground_occlusion_pass.h"

#include <algorithm>
#include <limits>

#include "gpu_types.h"
#include "pipelines.h"
#include "sylva/vk/upload.h"

namespace sylva::render {

void GroundOcclusionMap::create(vk::Context& ctx, VkRenderPass pass) {
    const std::uint32_t n = gpu::kGroundOcclusionSize;
    image = vk::Image(ctx, {gpu::kGroundOcclusionFormat, n, n, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                            VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_ASPECT_COLOR_BIT, 1, 1, false, "ground occlusion"});
    framebuffer = vk::create_framebuffer(ctx, pass, {image.view()}, n, n, "ground occlusion");
    vk::make_sampleable(ctx, image);
}

glm::vec4 ground_occlusion_rect(const model::FrameInstances& frame) {
    const auto& trees = frame.tree_data();
    if (trees.empty()) return glm::vec4(0.0f);
    glm::vec2 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
    // About each trunk base by its crown's radius at rest (lod.z), not the posed crown's, so
    // the map's texels stay where they are while the crowns sway (the floor holds still).
    for (const auto& t : trees) {
        const glm::vec2 b(t.base.x, t.base.z);
        const float reach = std::max(2.0f * (t.lod.z > 0.0f ? t.lod.z : t.crown.w), 10.0f * t.base.w);
        lo = glm::min(lo, b - glm::vec2(reach));
        hi = glm::max(hi, b + glm::vec2(reach));
    }
    const float side = std::max(hi.x - lo.x, hi.y - lo.y);
    return glm::vec4(lo, side, side);
}

vk::RenderPassDesc GroundOcclusionPass::attachments() {
    using vk::AttachmentRole;
    using vk::Use;
    return {{{AttachmentRole::Colour, gpu::kGroundOcclusionFormat, 1, Use::Sampled, Use::Sampled}}};
}

void GroundOcclusionPass::record(vk::CommandList& cmd, const FrameContext& f) {
    VkClearValue clear{};
    clear.color = {{1.0f, 1.0f, 1.0f, 1.0f}};
    cmd.begin_render_pass(pipelines_.ground_occlusion_pass(), map_.framebuffer.get(), gpu::kGroundOcclusionSize, gpu::kGroundOcclusionSize,
                          &clear, 1);
    cmd.bind_pipeline(pipelines_.ground_occlusion());
    cmd.bind_sets(f.layout, f.sets.data(), f.set_count);
    cmd.draw_quads(static_cast<std::uint32_t>(f.instances.tree_data().size()));
    cmd.end_render_pass();
}

}  // namespace sylva::render
