#pragma once
// Graphics pipelines from a description (GraphicsPipelineDesc, create_graphics_pipeline),
// and PipelineCache, the pipeline cache kept in a file.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include <vulkan/vulkan.h>

#include "sylva/vk/context.h"
#include "sylva/vk/resources.h"

namespace sylva::vk {

// SPIR-V words of one stage (embedded at build time).
struct ShaderCode {
    const unsigned char* code = nullptr;
    std::size_t size = 0;
    explicit operator bool() const { return code != nullptr; }
};

struct GraphicsPipelineDesc {
    const char* name = "pipeline";
    ShaderCode vertex, fragment;               // fragment may be empty: a depth-only pipeline
    ShaderCode tess_control, tess_evaluation;  // both or neither; patches of 4 control points
    // One interleaved vertex buffer at binding 0 (stride 0: no vertex input).
    std::uint32_t vertex_stride = 0;
    std::vector<VkVertexInputAttributeDescription> attributes;
    VkCullModeFlags cull = VK_CULL_MODE_NONE;  // front faces counter-clockwise
    std::uint32_t samples = 1;
    // Depth test always; with writes LESS, without (a background drawn last) LESS_OR_EQUAL.
    bool depth_write = true;
    bool depth_test = true;  // off: a pass without a depth attachment
    // Depth bias (shadow casters): constant in depth units, slope-scaled; 0 and 0: none.
    float depth_bias_constant = 0.0f, depth_bias_slope = 0.0f;
    std::uint32_t colour_attachments = 1;  // colour writes of all four channels, no blending
    bool multiply_blend = false;           // instead: the target times the fragment's colour
    // Specialization constants of every stage, 32 bits each, constant_id = their index.
    std::vector<std::uint32_t> specialization;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkRenderPass pass = VK_NULL_HANDLE;
};

// Persists a VkPipelineCache: loaded from a file at start-up and saved back, so a later
// start compiles from the cache where the driver keeps one. An empty path keeps it in memory only. Loading tolerates a
// missing or foreign file (the driver checks the header and ignores data not its own).
class PipelineCache {
public:
    PipelineCache(const Context& ctx, std::filesystem::path file);
    PipelineCache(const PipelineCache&) = delete;
    PipelineCache& operator=(const PipelineCache&) = delete;
    VkPipelineCache get() const { return cache_.get(); }
    std::size_t loaded_bytes() const { return loaded_bytes_; }
    // Writes the cache's data to the file (atomically: a temporary file renamed); returns
    // the bytes written, 0 without a file.
    std::size_t save() const;

private:
    const Context& ctx_;
    std::filesystem::path file_;
    Unique<VkPipelineCache> cache_;
    std::size_t loaded_bytes_ = 0;
};

// A graphics pipeline from its description (shader stages, vertex layout, topology,
// rasterization, depth, colour attachments, the layout and pass). Shader modules are made
// and freed inside.
Unique<VkPipeline> create_graphics_pipeline(const Context& ctx, const PipelineCache* cache, const GraphicsPipelineDesc& desc);

}  // namespace sylva::vk
