#pragma once
// The renderer's graphics pipelines (Pipelines): every pass's render pass and pipelines,
// the forest pass's per render-target configuration (ForestPipelines).
#include <map>

#include "gpu_types.h"
#include "shadow_pass.h"
#include "sylva/vk/pipeline.h"
#include "sylva/vk/render_pass.h"

namespace sylva::render {

struct ForestPipelines {
    VkRenderPass pass = VK_NULL_HANDLE;
    vk::Unique<VkPipeline> sky, ground, undergrowth, branch, branch_tess, leaves, impostor, impostor_flat, far_tree, far_tree_flat;
};

// Per render-target configuration the forest pass's render pass and its pipelines (sky,
// ground, branches plain and tessellated, leaves as geometry and as impostors), made on
// first use of the configuration; and the impostor bake pass with its pipeline; the shadow
// pass (branches, impostors, leaves) and the ground occlusion pass with theirs; the tone
// map pass with its pipeline. All through the persisted pipeline cache.
class Pipelines {
public:
    // `tessellation`: make the tessellated branch pipelines; `foliage`: the leaf ones and
    // the bake. `cache` may be null.
    Pipelines(const vk::Context& ctx, const vk::PipelineCache* cache, vk::RenderPassCache& passes, VkPipelineLayout layout,
              VkPipelineLayout tone_layout, bool tessellation, bool foliage);
    const ForestPipelines& forest(gpu::Config config);
    VkRenderPass bake_pass() const { return bake_pass_; }
    VkPipeline bake() const { return bake_.get(); }
    VkRenderPass tone_pass() const { return tone_pass_; }
    VkPipeline tone() const { return tone_.get(); }
    VkRenderPass shadow_pass() const { return shadow_pass_; }
    const ShadowPipelines& shadow() const { return shadow_; }
    VkRenderPass ground_occlusion_pass() const { return ground_occlusion_pass_; }
    VkPipeline ground_occlusion() const { return ground_occlusion_.get(); }

private:
    const vk::Context& ctx_;
    const vk::PipelineCache* cache_;
    vk::RenderPassCache& passes_;
    VkPipelineLayout layout_;
    bool tessellation_, foliage_;
    std::map<gpu::Config, ForestPipelines> forest_;
    VkRenderPass bake_pass_ = VK_NULL_HANDLE;
    vk::Unique<VkPipeline> bake_;
    VkRenderPass tone_pass_ = VK_NULL_HANDLE;
    vk::Unique<VkPipeline> tone_;
    VkRenderPass shadow_pass_ = VK_NULL_HANDLE;
    vk::Unique<VkPipeline> shadow_branch_, shadow_impostor_, shadow_leaves_, shadow_far_tree_;
    ShadowPipelines shadow_;
    VkRenderPass ground_occlusion_pass_ = VK_NULL_HANDLE;
    vk::Unique<VkPipeline> ground_occlusion_;
};

}  // namespace sylva::render
