// Recording of the shadow pass (see shadow_pass.h).
#include "shadow_pass.h"

#include "gpu_types.h"
#include "pipelines.h"
#include "sylva/vk/upload.h"

namespace sylva::render {

bool ShadowMap::ensure(vk::Context& ctx, std::uint32_t res, std::uint32_t n, VkRenderPass pass) {
    if (image.get() && resolution == res && layers == n) return false;
    framebuffers.clear();
    layer_views.clear();
    resolution = res;
    layers = n;
    image = vk::Image(ctx, {gpu::kShadowFormat, res, res, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                            VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_ASPECT_DEPTH_BIT, 1, n, true, "shadow map"});
    for (std::uint32_t l = 0; l < n; ++l) {
        layer_views.push_back(vk::create_layer_view(ctx, image, l, "shadow cascade"));
        framebuffers.push_back(vk::create_framebuffer(ctx, pass, {layer_views.back().get()}, res, res, "shadow cascade"));
    }
    // Sampleable before the first shadow pass (a frame without shadows still binds it).
    vk::make_sampleable(ctx, image);
    return true;
}

vk::RenderPassDesc ShadowPass::attachments() {
    using vk::AttachmentRole;
    using vk::Use;
    return {{{AttachmentRole::Depth, gpu::kShadowFormat, 1, Use::Sampled, Use::Sampled}}};
}

bool ShadowPass::prepare(FrameContext& f) {
    f.stats.shadow_cascades = f.cascades;
    f.stats.shadow_casters = f.cascades ? casters_.element_casters() : 0;
    f.stats.shadow_cloud_casters = f.cascades ? casters_.cloud_casters() : 0;
    return f.cascades > 0;
}

void ShadowPass::record(vk::CommandList& cmd, const FrameContext& f) {
    const VkRenderPass pass = pipelines_.shadow_pass();
    const ShadowPipelines& pipes = pipelines_.shadow();
    const ShadowMap& map = map_;
    const ElementMeshes& meshes = meshes_;
    const FoliageResources& foliage = foliage_;
    const bool impostors = f.impostors, leaves = f.leaves && !f.impostors;
    const auto far_trees = static_cast<std::uint32_t>(f.instances.far_trees().size());
    VkClearValue clear{};
    clear.depthStencil = {1.0f, 0};
    const frame::ShadowCasters& casters = casters_;
    for (std::uint32_t k = 0; k < casters.count() && k < map.layers; ++k) {
        const frame::ShadowCasters::Cascade& c = casters.cascade(k);
        cmd.begin_render_pass(pass, map.framebuffers[k].get(), map.resolution, map.resolution, &clear, 1);
        cmd.bind_sets(f.layout, f.sets.data(), f.set_count);
        cmd.push_constants(f.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, SYLVA_PUSH_SHADOW_OFFSET,
                           SYLVA_PUSH_SHADOW_SIZE, &k);
        cmd.bind_pipeline(pipes.branch);
        cmd.bind_vertex_buffer(meshes.vertices.get());
        cmd.bind_index_buffer(meshes.indices.get());
        for (std::size_t e = 0; e < c.full.size() && e < meshes.ranges.size(); ++e) {
            const frame::MeshRange& mesh = meshes.ranges[e];
            if (c.full[e].count && frame::index_count(mesh, frame::DrawLod::Full))
                cmd.draw_indexed(frame::index_count(mesh, frame::DrawLod::Full), c.full[e].count,
                                 frame::first_index(mesh, frame::DrawLod::Full), mesh.vertex_offset, c.full[e].first);
            if (c.coarse[e].count && frame::index_count(mesh, frame::DrawLod::Coarse))
                cmd.draw_indexed(frame::index_count(mesh, frame::DrawLod::Coarse), c.coarse[e].count,
                                 frame::first_index(mesh, frame::DrawLod::Coarse), mesh.vertex_offset, c.coarse[e].first);
        }
        if (c.clouds.count && impostors && pipes.impostor) {
            cmd.bind_pipeline(pipes.impostor);
            cmd.draw_quads(c.clouds.count, c.clouds.first);
        } else if (c.clouds.count && leaves && pipes.leaves) {
            cmd.bind_pipeline(pipes.leaves);
            cmd.bind_vertex_buffer(foliage.vertices.get());
            cmd.bind_index_buffer(foliage.indices.get());
            cmd.draw_indexed(foliage.index_count, c.clouds.count, 0, 0, c.clouds.first);
        }
        if (far_trees && pipes.far_tree) {
            cmd.bind_pipeline(pipes.far_tree);
            cmd.draw_quads(far_trees);
        }
        cmd.end_render_pass();
    }
}

}  // namespace sylva::render
