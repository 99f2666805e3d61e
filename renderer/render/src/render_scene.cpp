#include "sylva/render/render_scene.h"

#include <chrono>

namespace sylva::render {

SceneResult render_scene(ForestRenderer& renderer, const model::ElementSet& elements,
                         const model::SpeciesLibrary& species, const scene::SceneSpec& spec) {
    using Clock = std::chrono::steady_clock;
    SceneResult out;
    auto t0 = Clock::now();
    const scene::Forest forest = scene::build_forest(spec, elements, species);
    out.timings.grow_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (forest.elements > kMaxInstancesPerFrame)
        throw scene::SceneError("/forest/trees", "the forest has " + std::to_string(forest.elements) +
                                                     " elements, more than the " + std::to_string(kMaxInstancesPerFrame) +
                                                     " one frame can draw; plant fewer trees");
    t0 = Clock::now();
    model::FrameInstances frame;
    frame.build(elements, forest.trees, forest.placements);
    out.timings.pose_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();

    FrameParams p;
    p.camera = scene::resolve_camera(spec, frame.bounds_min(), frame.bounds_max());
    p.light = spec.light;
    p.width = spec.image.width;
    p.height = spec.image.height;
    p.msaa = spec.image.msaa;
    p.batching = spec.batching;
    p.far_m = spec.camera.far_m;
    out.image = renderer.render(frame, p, out.stats);
    out.trees = frame.trees();
    out.elements = forest.elements;
    return out;
}

}  // namespace sylva::render
