#pragma once
// The whole way from a scene to a frame: plant, grow, build instances, frame the camera,
// render, read back. The CLI and the HTTP service both call this.
#include "sylva/render/forest_renderer.h"

namespace sylva::render {

struct SceneTimings {
    double grow_ms = 0.0;  // planting and growth
    double pose_ms = 0.0;  // FrameInstances
};

struct SceneResult {
    RenderedImage image;
    FrameStats stats;
    SceneTimings timings;
    std::uint32_t trees = 0;
    std::uint64_t elements = 0;
};

// Throws scene::SceneError (unknown species, area too small, too many instances),
// vk::VulkanError.
SceneResult render_scene(ForestRenderer& renderer, const model::ElementSet& elements,
                         const model::SpeciesLibrary& species, const scene::SceneSpec& spec);

}  // namespace sylva::render
