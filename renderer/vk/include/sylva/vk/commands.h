#pragma once
// CommandList: the one way Sylva records commands, with the image ranges and layout
// transitions its barriers take.
#include <cstdint>

#include <vulkan/vulkan.h>

namespace sylva::vk {

// An image's whole subresource range of one aspect, mip levels and layers.
struct ImageRange {
    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
    std::uint32_t first_mip = 0, mips = 1;
    std::uint32_t first_layer = 0, layers = 1;
};

// A layout change with the stages and accesses on either side.
struct ImageTransition {
    VkImageLayout from = VK_IMAGE_LAYOUT_UNDEFINED, to = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags src_stage = VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, dst_stage = VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT;
    VkAccessFlags src_access = 0, dst_access = 0;
};

// The one way Sylva records commands. Wraps a primary command buffer being recorded
// (Context::submit_and_wait hands one out) with the calls passes make — render pass
// begin/end, state, binds, draws (counted, so a frame's draw calls are what it recorded),
// copies, barriers, queries — so no vkCmd* appears outside renderer/vk/.
class CommandList {
public:
    explicit CommandList(VkCommandBuffer cmd) : cmd_(cmd) {}
    VkCommandBuffer get() const { return cmd_; }

    // Render passes: clears in attachment order; the viewport and scissor cover the area.
    void begin_render_pass(VkRenderPass pass, VkFramebuffer framebuffer, std::uint32_t width, std::uint32_t height,
                           const VkClearValue* clears, std::uint32_t clear_count);
    void end_render_pass();

    void bind_pipeline(VkPipeline pipeline);
    void bind_sets(VkPipelineLayout layout, const VkDescriptorSet* sets, std::uint32_t count);
    void push_constants(VkPipelineLayout layout, VkShaderStageFlags stages, std::uint32_t offset, std::uint32_t size, const void* data);
    void bind_vertex_buffer(VkBuffer buffer);
    void bind_index_buffer(VkBuffer buffer);
    void draw(std::uint32_t vertices, std::uint32_t instances, std::uint32_t first_instance = 0);
    // `count` quads from quad `first` as one plain draw of six vertices a quad (the shader's
    // quad is gl_VertexIndex / 6: shaders/include/quads.glsl).
    void draw_quads(std::uint32_t count, std::uint32_t first = 0);
    void draw_indexed(std::uint32_t indices, std::uint32_t instances, std::uint32_t first_index, std::int32_t vertex_offset,
                      std::uint32_t first_instance);
    std::uint32_t draw_calls() const { return draws_; }

    // Copies.
    void copy_buffer(VkBuffer src, VkBuffer dst, VkDeviceSize src_offset, VkDeviceSize size);
    void copy_buffer_to_image(VkBuffer src, VkImage dst, const VkBufferImageCopy* regions, std::uint32_t count);
    // One layer of mip 0 into a tightly packed buffer (the image in TRANSFER_SRC_OPTIMAL).
    void copy_image_to_buffer(VkImage src, VkBuffer dst, std::uint32_t width, std::uint32_t height, std::uint32_t layer = 0);

    // Barriers.
    void transition(VkImage image, const ImageRange& range, const ImageTransition& t);
    // Transfer writes made visible to the host (before mapped buffers are read).
    void transfer_to_host_barrier();

    // Queries.
    void reset_queries(VkQueryPool pool, std::uint32_t first, std::uint32_t count);
    void write_timestamp(VkPipelineStageFlagBits stage, VkQueryPool pool, std::uint32_t query);
    void begin_query(VkQueryPool pool, std::uint32_t query);
    void end_query(VkQueryPool pool, std::uint32_t query);

private:
    VkCommandBuffer cmd_;
    std::uint32_t draws_ = 0;
};

}  // namespace sylva::vk
