// A frame of ForestRenderer: its setup (targets, uploads, uniforms, the bake key), then its
// passes in list order: prepared, recorded into one submission with a timestamp pair each.
#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "forest_renderer_impl.h"
#include "sylva/frame/frame_statistics.h"

namespace sylva::render {

namespace {
using FrameClock = std::chrono::steady_clock;
double ms_after(FrameClock::time_point t) { return std::chrono::duration<double, std::milli>(FrameClock::now() - t).count(); }
}  // namespace

frame::RenderedImage ForestRenderer::Impl::render(const model::FrameInstances& fi, const frame::FrameParams& p, frame::FrameStats& stats) {
    frame::check_frame_limits(fi, p, bark.configs());
    FrameContext f{fi, p, stats};
    // Passes that make what they write by frames of their own (trees drawn whole wear their
    // species' bakes) first: those frames reuse the frame's resources.
    std::array<bool, kMaxPasses> own_ran{};
    for (std::size_t i = 0; i < frame_passes.size(); ++i)
        if (frame_passes[i]->kind() == FramePass::Kind::OwnFrames) own_ran[i] = frame_passes[i]->prepare(f);
    return draw(f, own_ran);
}

void ForestRenderer::Impl::set_up(FrameContext& f) {
    const model::FrameInstances& fi = f.instances;
    const frame::FrameParams& p = f.params;
    frame::FrameStats& stats = f.stats;
    const bool aux = p.aux && p.msaa == 1;
    // The tone map folded into the forest pass where nothing reads the linear colour.
    const bool tone = p.msaa == 1 && !aux && !(p.readback && p.linear);
    f.config = {p.msaa, aux, aux && p.ground_truth, tone, p.camera.lens.projection == scene::Projection::Fisheye};
    f.pipes = &pipelines.forest(f.config);
    ensure_targets(ctx, targets, p.width, p.height, f.config, f.pipes->pass, {pipelines.tone_pass(), layouts.tone.get(), tone_sampler});
    if (p.readback && p.linear) ensure_linear_readback(ctx, targets);

    const auto t0 = FrameClock::now();
    const auto& clouds = fi.foliage();
    f.leaves = !clouds.empty() && !foliage.empty() && p.foliage != scene::FoliageMode::None;
    f.impostors = f.leaves && p.foliage != scene::FoliageMode::Geometry;
    // Shadows: cascades fitted to the view of the forest (ground level included), casters
    // chosen per cascade.
    glm::vec3 lo = fi.rest_bounds_min(), hi = fi.rest_bounds_max();
    lo.y = std::min(lo.y, p.terrain ? p.terrain->range({lo.x, lo.z}, {hi.x, hi.z}).x : 0.0f);
    cascades = frame::fit_shadow_cascades(p.camera, p.light.sun_direction, lo, hi, p.shadows);
    if (fi.instances().empty() && clouds.empty() && fi.far_trees().empty()) cascades.count = 0;
    if (cascades.count) {
        if (shadow_map.ensure(ctx, p.shadows.resolution, p.shadows.cascades, pipelines.shadow_pass()))
            frame.bind_maps(shadow_map.image.view(), shadow_sampler, ground_ao.image.view(), ground_sampler);
        casters.build(element_set, fi, cascades, p.shadows, foliage.cloud_radius, f.leaves);
    }
    f.cascades = cascades.count;
    frame.ensure(fi.instances().size(), fi.palette().size(), clouds.size(), fi.tree_data().size(),
                 cascades.count ? casters.indices().size() : 0, f.config.gt, fi.far_trees().size());
    if (f.impostors) {
        cloud_order.build(fi, frame::lod_view(p), foliage.cloud_radius, p.foliage == scene::FoliageMode::Billboard);
        f.cloud_exact = cloud_order.exact();
        f.cloud_flat = static_cast<std::uint32_t>(cloud_order.indices().size()) - cloud_order.exact();
    }
    frame.upload(fi, f.leaves, f.impostors ? &cloud_order.indices() : nullptr, cascades.count ? &casters.indices() : nullptr);
    if (f.config.gt) frame.upload_previous(fi, p.previous);
    f.coverage = f.config.gt && p.readback;
    if (f.coverage) frame.clear_coverage(p.width, p.height, fi.trees());
    // The view's layers, then (with shadows) four more along the sun for the shadow pass.
    const std::uint32_t view_layers = (p.impostor_directions == 1 ? 1u : gpu::kMaxImpostorDirections) * model::kFoliageYawVariants;
    f.bake_layers = view_layers + (cascades.count ? model::kFoliageYawVariants : 0u);
    if (f.impostors) {
        if (p.impostor_size < frame::kMinImpostorSize || p.impostor_size > frame::kMaxImpostorSize)
            throw std::invalid_argument("impostor size must be 16 to 1024 texels");
    }
    const std::uint32_t slots = assign_leaf_slots(fi);
    f.slot_leaf = {uniforms.slot_leaf.data(), slots};
    if (f.impostors && foliage.ensure_impostors(p.impostor_size, slots * kImpostorBlock, pipelines.bake_pass())) bake_valid = false;
    // The bark exemplars this frame shows (a configuration too large for one array is held
    // per set of exemplars).
    std::uint64_t exemplars_used = 0;
    if (p.bark_exemplar >= 0) {
        exemplars_used = 1ull << std::min(p.bark_exemplar, 63);
    } else {
        std::array<bool, gpu::kMaxSpecies> shown{};
        for (const auto& d : fi.instances()) shown[std::min<std::size_t>(d.species(), gpu::kMaxSpecies - 1)] = true;
        const auto& ex = bark.species_exemplar();
        for (std::size_t i = 0; i < ex.size() && i < gpu::kMaxSpecies; ++i)
            if (shown[i] && ex[i] >= 0 && ex[i] < 64) exemplars_used |= 1ull << ex[i];
    }
    const BarkTextures::Array& bark_array = bark.ensure(std::size_t(p.bark_config), exemplars_used);
    uniforms.exemplar_position = &bark_array.position;
    uniforms.bark_params = bark_array.params;
    uniforms.bark_layers_per_set = bark_array.layers_per_set;
    uniforms.impostor_size = foliage.impostor_size;
    uniforms.impostor_layers = f.bake_layers;  // the key: a frame that adds the sun's layers bakes again
    uniforms.cascades = &cascades;
    uniforms.sun_layer = view_layers;
    f.ground_occlusion = (p.ambient_occlusion || p.forest_floor) && !fi.tree_data().empty();
    uniforms.ground_ao = f.ground_occlusion ? ground_occlusion_rect(fi) : glm::vec4(0.0f);
    // The ground: the terrain's patches for this view.
    ensure_terrain(p.terrain);
    static const model::Terrain kLevel;
    const model::Terrain& land = p.terrain ? *p.terrain : kLevel;
    const bool fisheye = p.camera.lens.projection == scene::Projection::Fisheye;
    const model::LodView lv = frame::lod_view(p);
    model::TerrainView tv;
    tv.camera = p.camera.position;
    tv.reach_m = p.far_m * 0.9f;
    tv.fisheye = fisheye;
    tv.view_proj = p.camera.proj * p.camera.view;
    tv.cull = !fisheye;
    tv.focal_px = lv.focal_px;
    tv.ortho_px_per_m = lv.ortho_distance > 0.0f ? lv.focal_px / lv.ortho_distance : 0.0f;
    model::select_terrain_patches(land, tv, terrain_lod);
    frame.upload_terrain_patches(terrain_lod.patches);
    f.terrain_patches = static_cast<std::uint32_t>(std::min(terrain_lod.patches.size(), FrameResources::kMaxTerrainPatches));
    stats.ground_patches = f.terrain_patches;
    f.ground_indices = terrain_indices.get();
    uniforms.terrain_lattice = glm::vec4(terrain_lod.lattice_origin, terrain_lod.lattice_cell, 0.0f);
    // The undergrowth near the camera.
    {
        model::UndergrowthView uv;
        uv.camera = p.camera.position;
        uv.frustum = lv.frustum;
        for (int i = 0; i < 6; ++i) uv.planes[i] = lv.planes[i];
        uv.wind = p.wind;
        uv.time = p.time;
        uv.previous_time = p.previous ? p.previous_time : p.time;
        static const model::CanopyCover kOpen;
        model::select_undergrowth(p.undergrowth, land, p.canopy ? *p.canopy : kOpen, uv, undergrowth_cards);
        frame.upload_undergrowth(undergrowth_cards);
        f.undergrowth = static_cast<std::uint32_t>(undergrowth_cards.size());
        stats.undergrowth = undergrowth_cards.size();
    }
    uniforms.terrain_grid = land.flat() ? glm::ivec4(1, 1, 0, 0) : glm::ivec4(int(land.nx()), int(land.nz()), 0, 0);
    const BakeKey key = frame.write_uniforms(p, uniforms);
    f.bake = false;
    if (f.impostors) {
        f.bake = !(bake_valid && key == last_bake);
        last_bake = key;
        bake_valid = true;
    }
    stats.upload_ms = ms_after(t0);

    f.tessellate = p.tessellate && f.pipes->branch_tess && p.tess.max_level > 1.0f;
    f.layout = layouts.pipeline.get();
    f.sets = {frame.set(), bark_array.set, foliage.set};
    f.set_count = foliage.set ? 3u : 2u;
    stats.device = caps.name;
    stats.driver = caps.driver;
    stats.batching = p.batching == scene::Batching::Instanced ? "instanced" : "per_element";
    stats.instances = fi.instances().size();
    stats.mesh_bytes = meshes.bytes;
    stats.culled_instances = fi.culled();
    stats.far_trees = fi.far_trees().size();
    stats.posed_trees = fi.posed_trees();
}

frame::RenderedImage ForestRenderer::Impl::draw(FrameContext& f, const std::array<bool, kMaxPasses>& own_ran) {
    frame::FrameStats& stats = f.stats;
    set_up(f);
    std::array<bool, kMaxPasses> runs{};
    for (std::size_t i = 0; i < frame_passes.size(); ++i)
        if (frame_passes[i]->kind() == FramePass::Kind::InFrame) runs[i] = frame_passes[i]->prepare(f);

    const auto t0 = FrameClock::now();
    double record_ms = 0.0;
    std::uint32_t draws = 0, shadow_draws = 0;
    const bool timed = f.params.pass_times;
    ctx.submit_and_wait([&](vk::CommandList& cmd) {
        const auto record_start = FrameClock::now();
        if (timed) timestamps.reset(cmd);
        std::uint32_t q = 0;
        for (std::size_t i = 0; i < frame_passes.size(); ++i) {
            FramePass& pass = *frame_passes[i];
            if (pass.kind() != FramePass::Kind::InFrame) continue;
            if (timed) timestamps.write(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, q);
            ++q;
            const std::uint32_t before = cmd.draw_calls();
            if (runs[i]) pass.record(cmd, f);
            const std::uint32_t n = cmd.draw_calls() - before;
            if (pass.draws() == FramePass::Draws::Frame) draws += n;
            else if (pass.draws() == FramePass::Draws::Shadow) shadow_draws += n;
            if (timed) timestamps.write(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, q);
            ++q;
        }
        record_ms = ms_after(record_start);
    });
    stats.gpu_ms = ms_after(t0);
    stats.record_ms = record_ms;
    stats.draw_calls = draws;
    stats.shadow_draw_calls = shadow_draws;
    stats.wait_ms = stats.gpu_ms - record_ms;
    stats.device_ms = -1.0;
    stats.passes.clear();
    double ms[vk::TimestampQueries::kMaxCount];
    if (timed && timestamps.read(ms)) {
        std::uint32_t q = 0;
        for (std::size_t i = 0; i < frame_passes.size(); ++i) {
            const FramePass& pass = *frame_passes[i];
            double t = 0.0;
            if (pass.kind() == FramePass::Kind::InFrame) {
                if (runs[i]) t = ms[q + 1] - ms[q];
                q += 2;
            } else if (own_ran[i]) {
                t = pass.own_device_ms();
            }
            stats.passes.push_back({pass.name(), t});
        }
        stats.device_ms = q ? ms[q - 1] : 0.0;
    }

    frame::RenderedImage img;
    for (std::size_t i = 0; i < frame_passes.size(); ++i)
        if (runs[i]) frame_passes[i]->finish(f, img);
    return img;
}

}  // namespace sylva::render
