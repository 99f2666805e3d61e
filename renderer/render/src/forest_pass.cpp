// Recording of the forest pass (see forest_pass.h).
#include "forest_pass.h"

#include <limits>

namespace sylva::render {

namespace {
vk::StatisticsQuery make_statistics(const vk::Context& ctx) {
    if (!ctx.info().pipeline_statistics) return {};
    VkQueryPipelineStatisticFlags s = VK_QUERY_PIPELINE_STATISTIC_CLIPPING_INVOCATIONS_BIT;
    if (ctx.info().tessellation) s |= VK_QUERY_PIPELINE_STATISTIC_TESSELLATION_CONTROL_SHADER_PATCHES_BIT;
    return vk::StatisticsQuery(ctx, s, "element statistics");
}
}  // namespace

ForestPass::ForestPass(const vk::Context& ctx, const RenderTargets& targets, const ElementMeshes& meshes, const FoliageResources& foliage)
    : targets_(targets), meshes_(meshes), foliage_(foliage), statistics_(make_statistics(ctx)) {}

vk::RenderPassDesc ForestPass::attachments(gpu::Config c) {
    using vk::AttachmentRole;
    using vk::Use;
    vk::RenderPassDesc d;
    // The colour result (with MSAA the resolve target) is sampled next, by the tone map pass.
    // With the tone map folded in (Config::tone), the 8-bit target itself, copied out next.
    const Use colour_use = c.tone ? Use::TransferSrc : c.resolves() ? Use::None : Use::Sampled;
    d.attachments.push_back({AttachmentRole::Colour, c.tone ? gpu::kToneFormat : gpu::kColourFormat, c.samples, colour_use, colour_use});
    if (c.aux) {
        d.attachments.push_back({AttachmentRole::Colour, gpu::kDistanceFormat, c.samples, Use::TransferSrc, Use::TransferSrc});
        d.attachments.push_back({AttachmentRole::Colour, gpu::kIdFormat, c.samples, Use::TransferSrc, Use::TransferSrc});
        if (c.gt) {
            d.attachments.push_back({AttachmentRole::Colour, gpu::kNormalFormat, c.samples, Use::TransferSrc, Use::TransferSrc});
            d.attachments.push_back({AttachmentRole::Colour, gpu::kMotionFormat, c.samples, Use::TransferSrc, Use::TransferSrc});
        }
    }
    d.attachments.push_back({AttachmentRole::Depth, gpu::kDepthFormat, c.samples, Use::None, Use::None});
    if (c.resolves()) d.attachments.push_back({AttachmentRole::Resolve, gpu::kColourFormat, 1, Use::Sampled, Use::Sampled});
    return d;
}

bool ForestPass::prepare(FrameContext& f) {
    const frame::FrameParams& p = f.params;
    const model::FrameInstances& fi = f.instances;
    in_.frame = &fi;
    in_.batching = p.batching;
    in_.tessellate = f.tessellate;
    in_.tess = {p.tess.max_level, p.tess.alpha, p.tess.full_detail_distance, p.tess.half_distance, p.tess.lod_distance};
    in_.leaves = f.leaves;
    in_.impostors = f.impostors;
    in_.cloud_exact = f.cloud_exact;
    in_.cloud_flat = f.cloud_flat;
    in_.far_trees = static_cast<std::uint32_t>(fi.far_trees().size());
    in_.far_exact = fi.far_exact();
    in_.layout = f.layout;
    in_.sets = f.sets.data();
    in_.set_count = f.set_count;
    in_.statistics = &statistics_;
    frame::FrameStats& stats = f.stats;
    const auto& clouds = fi.foliage();
    stats.foliage_clouds = f.leaves ? clouds.size() : 0;
    stats.foliage_triangles = !f.leaves     ? 0
                              : f.impostors ? 2 * std::uint64_t(clouds.size())
                                            : std::uint64_t(clouds.size()) * (foliage_.index_count / 3);
    // Every record is in exactly one of near / far / coarse / culled (FrameInstances::cull;
    // pose() alone puts all in far). Without tessellation the near ones draw plain.
    counts_ = frame::count_draws(fi, meshes_.ranges, f.tessellate);
    stats.tessellated_instances = counts_.tessellated_instances;
    stats.patches = counts_.patches;
    stats.coarse_instances = counts_.coarse_instances;
    return true;
}

void ForestPass::finish(FrameContext& f, frame::RenderedImage&) {
    frame::FrameStats& stats = f.stats;
    const frame::FrameParams& p = f.params;
    if (statistics_) {
        std::uint64_t results[2] = {0, 0};
        statistics_.read(results);
        stats.primitives = results[0];  // clipping invocations: every primitive the element draws made
        stats.primitives_measured = true;
        if (statistics_.counters() == 2 && results[1] != stats.patches && f.tessellate) stats.patches = results[1];
    } else {
        // CPU count: plain triangles, and for tessellated quads about 2·L² triangles at the
        // level of the instance's distance (the same formula the shader uses).
        stats.primitives =
            counts_.plain_triangles + (f.tessellate ? 2 * stats.patches * std::uint64_t(p.tess.max_level * p.tess.max_level) / 4 : 0);
        stats.primitives_measured = false;
    }
    stats.triangles = 3 + (f.tessellate ? stats.primitives : counts_.plain_triangles);
}

void ForestPass::record(vk::CommandList& cmd, const FrameContext& f) {
    const RenderTargets& t = targets_;
    const ElementMeshes& meshes = meshes_;
    const FoliageResources& foliage = foliage_;
    const ForestPassInputs& in = in_;
    const ForestPipelines& pipes = *f.pipes;
    statistics_.reset(cmd);
    const gpu::Config config = t.config;
    VkClearValue clears[7]{};
    std::uint32_t n = 0;
    clears[n++].color = {{0.0f, 0.0f, 0.0f, 1.0f}};
    if (config.aux) {
        clears[n++].color.float32[0] = std::numeric_limits<float>::infinity();
        clears[n++].color.uint32[0] = 0;
        if (config.gt) {
            clears[n++].color = {{0.0f, 0.0f, 0.0f, 0.0f}};
            clears[n++].color = {{0.0f, 0.0f, 0.0f, 0.0f}};
        }
    }
    clears[n++].depthStencil = {1.0f, 0};
    if (config.resolves()) clears[n++].color = {{0.0f, 0.0f, 0.0f, 1.0f}};
    cmd.begin_render_pass(pipes.pass, t.framebuffer.get(), t.width, t.height, clears, n);
    cmd.bind_sets(in.layout, in.sets, in.set_count);
    // The sky last, shaded only where nothing else is (fill is what a frame of few trees
    // costs on lavapipe). The ground stays first: drawn after the trees it crashes lavapipe
    // 22.3's rasterizer thread (reproduced; not understood).
    cmd.bind_pipeline(pipes.ground.get());
    if (f.terrain_patches) {
        cmd.bind_index_buffer(f.ground_indices);
        cmd.draw_indexed(6u * SYLVA_TERRAIN_PATCH_CELLS * SYLVA_TERRAIN_PATCH_CELLS, f.terrain_patches, 0, 0, 0);
    }
    if (f.undergrowth) {
        cmd.bind_pipeline(pipes.undergrowth.get());
        cmd.draw(12u, f.undergrowth);
    }
    if (f.undergrowth) {
        cmd.bind_pipeline(pipes.undergrowth.get());
        cmd.draw(12u, f.undergrowth);
    }
    cmd.bind_vertex_buffer(meshes.vertices.get());
    cmd.bind_index_buffer(meshes.indices.get());
    if (in.statistics) in.statistics->begin(cmd);
    auto draw = [&](const std::vector<model::ElementRange>& ranges, frame::DrawLod lod) {
        for (std::size_t e = 0; e < ranges.size() && e < meshes.ranges.size(); ++e) {
            const auto& r = ranges[e];
            const auto& mesh = meshes.ranges[e];
            if (!r.count) continue;
            const bool patches = lod == frame::DrawLod::Patches;
            const std::uint32_t count = frame::index_count(mesh, lod);
            const std::uint32_t first = frame::first_index(mesh, lod);
            if (!count) continue;
            // Coarse triangles are not quad halves: their bark tile is that of quad id/2,
            // which at a few pixels across shows only the tiles' mean colour.
            const gpu::BarkDrawConstants bark{meshes.quad_base[e], patches ? 1u : 2u};
            cmd.push_constants(in.layout, VK_SHADER_STAGE_FRAGMENT_BIT, SYLVA_PUSH_BARK_OFFSET, sizeof bark, &bark);
            if (in.batching == scene::Batching::Instanced) {
                cmd.draw_indexed(count, r.count, first, mesh.vertex_offset, r.first);
            } else {
                for (std::uint32_t i = 0; i < r.count; ++i) cmd.draw_indexed(count, 1, first, mesh.vertex_offset, r.first + i);
            }
        }
    };
    const model::FrameInstances& frame = *in.frame;
    cmd.bind_pipeline(pipes.branch.get());
    draw(frame.far_ranges(), frame::DrawLod::Full);
    if (!in.tessellate) draw(frame.near_ranges(), frame::DrawLod::Full);
    draw(frame.coarse_ranges(), frame::DrawLod::Coarse);
    if (in.tessellate) {
        cmd.bind_pipeline(pipes.branch_tess.get());
        cmd.push_constants(in.layout, VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT | VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT,
                           SYLVA_PUSH_TESSELLATION_OFFSET, sizeof in.tess, &in.tess);
        draw(frame.near_ranges(), frame::DrawLod::Patches);
    }
    if (in.statistics) in.statistics->end(cmd);
    const auto cloud_count = static_cast<std::uint32_t>(frame.foliage().size());
    if (in.leaves && !in.impostors) {
        // The reference: the leaf-cloud mesh at every anchor, one instanced draw.
        cmd.bind_pipeline(pipes.leaves.get());
        cmd.bind_vertex_buffer(foliage.vertices.get());
        cmd.bind_index_buffer(foliage.indices.get());
        cmd.draw_indexed(foliage.index_count, cloud_count, 0, 0, 0);
    } else if (in.impostors) {
        // One camera-facing quad a cloud: those large on screen with their baked depth, then
        // the others flat, front to back, their depth test before their shading
        // (frame::CloudOrder).
        if (in.cloud_exact) {
            cmd.bind_pipeline(pipes.impostor.get());
            cmd.draw_quads(in.cloud_exact);
        }
        if (in.cloud_flat) {
            cmd.bind_pipeline(pipes.impostor_flat.get());
            cmd.draw_quads(in.cloud_flat, in.cloud_exact);
        }
    }
    if (in.far_trees) {
        // Trees drawn whole: one quad a tree; those large on screen with their baked depth,
        // then the small ones flat, front to back (their depth test comes first).
        if (in.far_exact) {
            cmd.bind_pipeline(pipes.far_tree.get());
            cmd.draw_quads(in.far_exact);
        }
        if (in.far_trees > in.far_exact) {
            cmd.bind_pipeline(pipes.far_tree_flat.get());
            cmd.draw_quads(in.far_trees - in.far_exact, in.far_exact);
        }
    }
    cmd.bind_pipeline(pipes.sky.get());
    cmd.draw(3, 1);
    cmd.end_render_pass();
}

}  // namespace sylva::render
