#pragma once
// The whole way from a scene to a frame: plant, grow, build instances, frame the camera,
// render, read back. The CLI and the HTTP service both call this.
#include "sylva/render/cost.h"
#include "sylva/render/forest_renderer.h"

namespace sylva::render {

struct SceneTimings {
    double grow_ms = 0.0;  // planting, growth and rest poses (once)
    double pose_ms = 0.0;  // FrameInstances::pose, summed over the frames
    double frame_ms = 0.0; // pose + upload + draw, mean over the frames
};

struct SceneResult {
    std::vector<RenderedImage> frames;  // output.frames of them, at time + i / fps
    const RenderedImage& image() const { return frames.front(); }
    FrameStats stats;  // of the last frame (timings: the last frame's)
    SceneTimings timings;
    std::uint32_t trees = 0;
    std::uint64_t elements = 0;
    CostEstimate cost;  // estimated after the first frame's pose and LOD, before drawing
};

// The frame parameters of a scene (size, light, batching, tessellation over the device's
// defaults, bark, foliage); the camera is set per forest. Throws scene::SceneError for a
// tessellation level over the device's limit or bark that is not loaded.
FrameParams frame_params(const ForestRenderer& renderer, const scene::SceneSpec& spec);

// Throws scene::SceneError (unknown species, area too small, too many instances),
// OverBudget (the cost over `budget`, when given), vk::VulkanError.
SceneResult render_scene(ForestRenderer& renderer, const model::ElementSet& elements,
                         const model::SpeciesLibrary& species, const scene::SceneSpec& spec,
                         BarkDiagnostic bark_diagnostic = BarkDiagnostic::None, const CostBudget* budget = nullptr);

}  // namespace sylva::render
