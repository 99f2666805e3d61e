// Command recording (see commands.h): each call one vkCmd*.
#include "sylva/vk/commands.h"

namespace sylva::vk {

void CommandList::begin_render_pass(VkRenderPass pass, VkFramebuffer framebuffer, std::uint32_t width, std::uint32_t height,
                                    const VkClearValue* clears, std::uint32_t clear_count) {
    VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    bi.renderPass = pass;
    bi.framebuffer = framebuffer;
    bi.renderArea = {{0, 0}, {width, height}};
    bi.clearValueCount = clear_count;
    bi.pClearValues = clears;
    vkCmdBeginRenderPass(cmd_, &bi, VK_SUBPASS_CONTENTS_INLINE);
    const VkViewport vp{0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
    const VkRect2D sc{{0, 0}, {width, height}};
    vkCmdSetViewport(cmd_, 0, 1, &vp);
    vkCmdSetScissor(cmd_, 0, 1, &sc);
}

void CommandList::end_render_pass() { vkCmdEndRenderPass(cmd_); }

void CommandList::bind_pipeline(VkPipeline pipeline) { vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline); }

void CommandList::bind_sets(VkPipelineLayout layout, const VkDescriptorSet* sets, std::uint32_t count) {
    vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, count, sets, 0, nullptr);
}

void CommandList::push_constants(VkPipelineLayout layout, VkShaderStageFlags stages, std::uint32_t offset, std::uint32_t size,
                                 const void* data) {
    vkCmdPushConstants(cmd_, layout, stages, offset, size, data);
}

void CommandList::bind_vertex_buffer(VkBuffer buffer) {
    const VkDeviceSize zero = 0;
    vkCmdBindVertexBuffers(cmd_, 0, 1, &buffer, &zero);
}

void CommandList::bind_index_buffer(VkBuffer buffer) { vkCmdBindIndexBuffer(cmd_, buffer, 0, VK_INDEX_TYPE_UINT32); }

void CommandList::draw(std::uint32_t vertices, std::uint32_t instances, std::uint32_t first_instance) {
    vkCmdDraw(cmd_, vertices, instances, 0, first_instance);
    ++draws_;
}

void CommandList::draw_quads(std::uint32_t count, std::uint32_t first) {
    vkCmdDraw(cmd_, 6 * count, 1, 6 * first, 0);
    ++draws_;
}

void CommandList::draw_indexed(std::uint32_t indices, std::uint32_t instances, std::uint32_t first_index, std::int32_t vertex_offset,
                               std::uint32_t first_instance) {
    vkCmdDrawIndexed(cmd_, indices, instances, first_index, vertex_offset, first_instance);
    ++draws_;
}

void CommandList::copy_buffer(VkBuffer src, VkBuffer dst, VkDeviceSize src_offset, VkDeviceSize size) {
    const VkBufferCopy c{src_offset, 0, size};
    vkCmdCopyBuffer(cmd_, src, dst, 1, &c);
}

void CommandList::copy_buffer_to_image(VkBuffer src, VkImage dst, const VkBufferImageCopy* regions, std::uint32_t count) {
    vkCmdCopyBufferToImage(cmd_, src, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, count, regions);
}

void CommandList::copy_image_to_buffer(VkImage src, VkBuffer dst, std::uint32_t width, std::uint32_t height, std::uint32_t layer) {
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, layer, 1};
    region.imageExtent = {width, height, 1};
    vkCmdCopyImageToBuffer(cmd_, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst, 1, &region);
}

void CommandList::transition(VkImage image, const ImageRange& range, const ImageTransition& t) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {range.aspect, range.first_mip, range.mips, range.first_layer, range.layers};
    b.oldLayout = t.from;
    b.newLayout = t.to;
    b.srcAccessMask = t.src_access;
    b.dstAccessMask = t.dst_access;
    vkCmdPipelineBarrier(cmd_, t.src_stage, t.dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

void CommandList::transfer_to_host_barrier() {
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    // Copies, and the fragment stage's own writes (the per-tree coverage).
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                         &mb, 0, nullptr, 0, nullptr);
}

void CommandList::reset_queries(VkQueryPool pool, std::uint32_t first, std::uint32_t count) {
    vkCmdResetQueryPool(cmd_, pool, first, count);
}

void CommandList::write_timestamp(VkPipelineStageFlagBits stage, VkQueryPool pool, std::uint32_t query) {
    vkCmdWriteTimestamp(cmd_, stage, pool, query);
}

void CommandList::begin_query(VkQueryPool pool, std::uint32_t query) { vkCmdBeginQuery(cmd_, pool, query, 0); }

void CommandList::end_query(VkQueryPool pool, std::uint32_t query) { vkCmdEndQuery(cmd_, pool, query); }

}  // namespace sylva::vk
