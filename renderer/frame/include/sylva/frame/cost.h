#pragma once
// Admission by cost: what a request will take of the device before it is rendered
// (CostEstimate), against a documented per-request budget (CostBudget, admit).
#include <cstdint>

#include "sylva/frame/device_caps.h"
#include "sylva/frame/frame_params.h"
#include "sylva/model/element_set.h"
#include "sylva/model/frame_instances.h"
#include "sylva/scene/scene.h"

namespace sylva::frame {

// What a request will take of the device: device memory, and work estimated from its
// primitives after level of detail, its shaded pixels and its frames.
struct CostEstimate {
    std::uint64_t target_bytes = 0;  // render targets and readback buffers
    std::uint64_t frame_bytes = 0;   // instance, palette and cloud buffers
    std::uint64_t device_bytes() const { return target_bytes + frame_bytes; }
    std::uint64_t primitives = 0;  // a frame, after LOD (of the first frame; tessellated quads at the maximum level)
    std::uint64_t pixels = 0;      // width × height × samples, a frame
    std::uint32_t frames = 1;
    std::uint64_t rays = 0;            // a LiDAR scan's sub-rays (and its rasters' rays)
    std::uint64_t wood_triangles = 0;  // a LiDAR scan's skinned element triangles
    std::uint64_t model_bytes = 0;     // a glTF export: its file's estimated size (gltf::estimate_bytes)
    double geometry_ms = 0.0;          // estimated device time of all frames' geometry
    double fill_ms = 0.0;              // and of their shading
    double cpu_ms = 0.0;               // and of posing and encoding them on the CPU
    double work_ms() const { return geometry_ms + fill_ms + cpu_ms; }
};

struct CostBudget {
    std::uint64_t device_bytes = 0;         // per request
    double work_ms = 0.0;                   // estimated device time a request may take
    double primitives_per_ms = 0.0;         // the device's rates the estimate uses
    double pixels_per_ms = 0.0;             // shaded pixels (about three layers a pixel)
    double pose_ms_per_element = 0.0005;    // CPU: FrameInstances::pose + cull
    double select_ms_per_tree = 0.0001;     // CPU: FrameInstances::select_trees (the tree switch, far-tree records)
    double encode_ms_per_pixel = 0.00025;   // CPU: PNG / GIF encoding
    double ms_per_ray = 0.0004;             // CPU: a LiDAR sub-ray cast and merged (Embree, 2 cores)
    double ms_per_wood_triangle = 0.00015;  // CPU: skinning and Embree's BVH build
};

// The device's budget: three quarters of its largest device heap (the renderer's meshes,
// bark and impostors stay resident beside it), and a third of the request deadline of
// work (the estimate is of a quiet machine; a third leaves room for a busy one). Rates:
// lavapipe about 3 M primitives/s and 60 M shaded pixels/s (measured on 2 cores, see
// docs/benchmark.md); GPUs 300× and 100× that.
CostBudget default_budget(const DeviceCaps& device, double deadline_s);

CostEstimate estimate_cost(const model::ElementSet& elements, const model::FrameInstances& frame, const FrameParams& params,
                           std::uint32_t frames, std::uint32_t leaf_triangles, const CostBudget& rates);

// Thrown by admit(): a scene::SceneError (HTTP 422) whose field is what to lower.
class OverBudget : public scene::SceneError {
public:
    using scene::SceneError::SceneError;
};

// Throws OverBudget when the estimate does not fit the budget: the request is refused
// naming what to lower, before it is rendered; nothing is allocated or drawn.
void admit(const CostEstimate& cost, const CostBudget& budget, const std::string& device);

}  // namespace sylva::frame
