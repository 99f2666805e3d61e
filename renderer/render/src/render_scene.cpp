#include "sylva/render/render_scene.h"

#include <chrono>

namespace sylva::render {

FrameParams frame_params(const ForestRenderer& renderer, const scene::SceneSpec& spec) {
    FrameParams p;
    p.light = spec.light;
    p.width = spec.image.width;
    p.height = spec.image.height;
    p.msaa = spec.image.msaa;
    p.batching = spec.batching;
    p.far_m = spec.camera.far_m;
    // Tessellation: the device's defaults, overridden field by field by the scene.
    p.tess = default_tessellation(renderer.context().info());
    const auto& st = spec.tessellation;
    if (st.max_level >= 0.0f) {
        const auto limit = renderer.context().info().tessellation ? renderer.context().info().limits.maxTessellationGenerationLevel : 1u;
        if (st.max_level > static_cast<float>(limit))
            throw scene::SceneError("/quality/tessellation/max_level",
                                    "must be at most " + std::to_string(limit) + " on " + renderer.context().info().name +
                                        ", got " + std::to_string(st.max_level));
        p.tess.max_level = st.max_level;
    }
    p.tess.alpha = st.alpha;
    if (st.full_detail_distance >= 0.0f) p.tess.full_detail_distance = st.full_detail_distance;
    if (st.half_distance >= 0.0f) p.tess.half_distance = st.half_distance;
    if (st.lod_distance >= 0.0f) p.tess.lod_distance = st.lod_distance;
    p.tessellate = p.tess.max_level > 1.0f;
    p.lod = default_lod(renderer.context().info());
    if (spec.lod.coarse_px >= 0.0f) p.lod.coarse_px = spec.lod.coarse_px;
    if (spec.lod.cull_px >= 0.0f) p.lod.cull_px = spec.lod.cull_px;
    p.lod.frustum = spec.lod.frustum_cull;
    renderer.resolve_bark(spec.bark, p);
    p.foliage = spec.foliage;
    p.aux = spec.need_aux;
    return p;
}

SceneResult render_scene(ForestRenderer& renderer, const model::ElementSet& elements,
                         const model::SpeciesLibrary& species, const scene::SceneSpec& spec,
                         BarkDiagnostic bark_diagnostic, const CostBudget* budget) {
    using Clock = std::chrono::steady_clock;
    SceneResult out;
    auto t0 = Clock::now();
    const scene::Forest forest = scene::build_forest(spec, elements, species);
    out.timings.grow_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (forest.elements > kMaxInstancesPerFrame || forest.joints > kMaxJointsPerFrame)
        throw scene::SceneError("/forest/trees", "the forest has " + std::to_string(forest.elements) + " elements and " +
                                                     std::to_string(forest.joints) + " joints, more than the " +
                                                     std::to_string(kMaxInstancesPerFrame) + " and " +
                                                     std::to_string(kMaxJointsPerFrame) + " one frame can draw; plant fewer trees");
    FrameParams p = frame_params(renderer, spec);
    p.bark_diagnostic = bark_diagnostic;
    model::PoseInput input{forest.trees, forest.placements, forest.rest, {}, spec.time};
    input.wind.direction = spec.wind.direction;
    input.wind.strength = spec.wind.strength;
    input.wind.gustiness = spec.wind.gustiness;
    input.wind.turbulence = spec.wind.turbulence;
    model::FrameInstances frame;
    out.frames.reserve(spec.frames);
    double frame_ms = 0.0;
    for (std::uint32_t i = 0; i < spec.frames; ++i) {
        input.time = spec.time + static_cast<float>(i) / spec.fps;
        t0 = Clock::now();
        frame.pose(elements, input);
        const double pose_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        out.timings.pose_ms += pose_ms;
        // The camera frames the forest of the first frame and stays put.
        if (i == 0) p.camera = scene::resolve_camera(spec, frame.bounds_min(), frame.bounds_max());
        frame.cull(elements, lod_view(p));
        if (i == 0) {
            const CostBudget rates = budget ? *budget : default_budget(renderer.context().info(), 60.0);
            out.cost = estimate_cost(elements, frame, p, spec.frames, renderer.leaf_triangles(), rates);
            if (budget) admit(out.cost, *budget, renderer.context().info().name);
        }
        out.frames.push_back(renderer.render(frame, p, out.stats));
        frame_ms += pose_ms + out.stats.upload_ms + out.stats.gpu_ms;
    }
    out.timings.frame_ms = frame_ms / spec.frames;
    out.trees = frame.trees();
    out.elements = forest.elements;
    return out;
}

}  // namespace sylva::render
