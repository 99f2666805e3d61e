#pragma once
// The whole way from a scene to its frames, in two halves: plan_scene() (everything that
// can refuse a request, without the device) and render_plan() (the frames drawn on a
// Renderer); render_scene() is both.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "sylva/frame/cost.h"
#include "sylva/frame/ground_truth.h"
#include "sylva/frame/readback.h"
#include "sylva/frame/renderer.h"
#include "sylva/gltf/forest_export.h"
#include "sylva/lidar/point_files.h"
#include "sylva/lidar/scan.h"
#include "sylva/model/element_set.h"
#include "sylva/model/rule_set.h"
#include "sylva/scene/forest_builder.h"
#include "sylva/scene/forest_cache.h"
#include "sylva/scene/scene.h"

namespace sylva::frame {

DeviceProfile profile_of(const Renderer& renderer);

DeviceProfile profile_of(const Renderer& renderer);

struct SceneTimings {
    double grow_ms = 0.0;   // planting, growth and rest poses (once); a cache lookup on a hit
    double pose_ms = 0.0;   // FrameInstances::pose, summed over the frames
    double frame_ms = 0.0;  // pose + upload + draw, mean over the frames
};

struct SceneResult {
    // output.frames × cameras of them, frame-major: frame i of camera c at i · views + c,
    // at time + i / fps.
    std::vector<RenderedImage> frames;
    std::uint32_t views = 1;                     // cameras
    std::vector<scene::CameraMatrices> cameras;  // each view's, in scene order
    std::vector<model::LodView> lod;             // each view's level-of-detail settings
    // For the ground-truth bundle (output.format tar): the forest drawn, and each frame's
    // tree boxes as posed.
    std::shared_ptr<const scene::Forest> forest;
    std::vector<std::vector<Box3>> boxes;
    float cloud_radius = 1.0f;  // the renderer's leaf-cloud radius the boxes and tree sizes use
    const RenderedImage& image() const { return frames.front(); }
    FrameStats stats;  // of the last frame (timings: the last frame's)
    SceneTimings timings;
    std::uint32_t trees = 0;
    std::uint64_t elements = 0;
    CostEstimate cost;  // estimated after the first frame's pose and LOD, before drawing
    // A scene with lidar: its scan instead of frames, and with Readback::rasters its canopy
    // rasters over the scanned area.
    std::shared_ptr<const lidar::Scan> scan;
    std::shared_ptr<const lidar::CanopyRasters> rasters;
    double scan_ms = 0.0;  // geometry, casting and rasters
    // Readback::model (output.format glb): the forest itself as glTF instead of frames.
    std::shared_ptr<const gltf::ExportedForest> model;
    scene::CacheOutcome tree_cache = scene::CacheOutcome::Off;  // how the forest was found
};

// A scene resolved, admitted and ready to draw: the forest (shared and immutable: it may be
// the tree cache's entry), the frame parameters (camera included), the first frame posed
// and culled, its cost.
struct ScenePlan {
    scene::SceneSpec spec;
    std::shared_ptr<const scene::Forest> forest;
    scene::CacheOutcome tree_cache = scene::CacheOutcome::Off;
    FrameParams params;                          // its camera the first view's; what it reads back from the delivery
    bool tree_boxes = false;                     // each frame's tree boxes measured (Readback::tree_boxes)
    bool rasters = false;                        // a LiDAR scan's canopy rasters (Readback::rasters)
    bool model = false;                          // the forest exported as glTF instead of drawn (Readback::model)
    std::uint64_t model_bytes = 0;               // the export's estimated size (gltf::estimate_bytes)
    std::vector<scene::CameraMatrices> cameras;  // every view (spec.cameras), framed on the first frame's bounds
    model::FrameInstances first_frame;
    std::vector<std::uint32_t> posed;  // the trees drawn by their elements in some view (the rest whole, as impostors)
    CostEstimate cost;
    double grow_ms = 0.0;
    double first_pose_ms = 0.0;
    const model::SpeciesLibrary* species = nullptr;  // the library it was planned with (the LiDAR scan's leaf layers)
    // lidar: the pulses (and the area a flight and the rasters cover)
    std::shared_ptr<const lidar::PulsePattern> pulses;
    glm::vec2 scan_min{0.0f}, scan_max{0.0f};
};

// frame_params() of a renderer's profile.
inline FrameParams frame_params(const Renderer& renderer, const scene::SceneSpec& spec, const Readback& readback) {
    return frame_params(profile_of(renderer), spec, readback);
}

// How a scene is planned besides the scene itself.
struct PlanOptions {
    // What the output reads back (image::Delivery::readback); none given: everything
    // (read_everything), for tools and tests.
    std::optional<Readback> readback;
    const CostBudget* budget = nullptr;  // admission: OverBudget when the cost is over it
    // model::PoseInput::threads of the first frame's pose (1 on request threads: they run
    // side by side already, and a thread team each would oversubscribe).
    int pose_threads = 0;
    // Supplies the grown forest (grown into it on a miss); the plan is the same without it.
    scene::ForestCache* tree_cache = nullptr;
};

// Does everything that can refuse a request — grows the forest, resolves the frame
// parameters against the device's caps and loaded bark, poses and culls the first frame,
// estimates the cost and admits it — without touching the device, so the service runs it
// before a job is queued (nothing that can be refused waits in the queue).
// Throws scene::SceneError (unknown species, area too small, too many instances, bark or
// tessellation the device does not have), OverBudget (the cost over options.budget).
ScenePlan plan_scene(const DeviceProfile& device, const model::ElementSet& elements, const model::SpeciesLibrary& species,
                     const scene::SceneSpec& spec, const PlanOptions& options = {});

// Draws a plan's frames. Throws what Renderer::render throws.
SceneResult render_plan(Renderer& renderer, const model::ElementSet& elements, ScenePlan plan);

// plan_scene + render_plan, reading back everything (read_everything), for the CLI, tools
// and tests.
SceneResult render_scene(Renderer& renderer, const model::ElementSet& elements, const model::SpeciesLibrary& species,
                         const scene::SceneSpec& spec);

}  // namespace sylva::frame
