#pragma once
// The frame as a list of passes: FrameContext (the frame asked and what its setup decided)
// and FramePass, the shape every pass has: prepare (whether it runs, its statistics), record.
#include <array>
#include <cstdint>
#include <span>

#include "gpu_types.h"
#include "sylva/frame/frame_params.h"
#include "sylva/frame/rendered_image.h"
#include "sylva/model/frame_instances.h"
#include "sylva/vk/commands.h"

namespace sylva::render {

struct ForestPipelines;

// What a pass reads and writes (bits), so the list's order can be checked: a pass reads only
// what an earlier pass of the list writes (ForestRenderer checks it once, when built).
enum PassResource : std::uint32_t {
    kFarBakes = 1u << 0,   // the whole-tree bake atlases
    kImpostors = 1u << 1,  // the impostor array
    kShadowMap = 1u << 2,
    kGroundOcclusionMap = 1u << 3,
    kForestTargets = 1u << 4,  // the forest pass's colour, aux and depth targets
    kToneTarget = 1u << 5,     // the 8-bit colour
    kHostImage = 1u << 6,      // the readback buffers
};

// One frame: what was asked, where its statistics go, and what the frame's setup
// (ForestRenderer, before the in-frame passes are prepared) decided for all passes.
struct FrameContext {
    const model::FrameInstances& instances;
    const frame::FrameParams& params;
    frame::FrameStats& stats;
    gpu::Config config{};
    const ForestPipelines* pipes = nullptr;         // the forest pass's, of `config`
    std::uint32_t cascades = 0;                     // shadow cascades drawn (0: no shadow pass)
    bool leaves = false, impostors = false;         // leaves drawn; as impostors
    std::uint32_t cloud_exact = 0, cloud_flat = 0;  // impostors with their baked depth, and flat (frame::CloudOrder)
    bool tessellate = false;
    bool ground_occlusion = false;
    std::uint32_t terrain_patches = 0;         // the ground's patches this view (model::TerrainLod)
    std::uint32_t undergrowth = 0;             // undergrowth cards this view
    VkBuffer ground_indices = VK_NULL_HANDLE;  // a terrain patch's index buffer
    bool bake = false;                         // the impostors are baked again this frame
    bool coverage = false;                     // per-tree coverage counted (ground truth, read back)
    std::span<const std::uint32_t> slot_leaf;  // leaf texture of each impostor slot this frame
    std::uint32_t bake_layers = 0;             // impostor layers a slot
    VkPipelineLayout layout = VK_NULL_HANDLE;  // sets 0-2 of the element pipelines
    std::array<VkDescriptorSet, 3> sets{};
    std::uint32_t set_count = 0;
};

class FramePass {
public:
    // OwnFrames: the pass makes what it writes with frames of its own (the whole-tree bake),
    // so it is prepared before the frame's setup and records nothing into the frame.
    enum class Kind { OwnFrames, InFrame };
    // Whose count a pass's draws are: FrameStats::draw_calls, shadow_draw_calls, neither.
    enum class Draws { Frame, Shadow, Uncounted };

    virtual ~FramePass() = default;
    virtual const char* name() const = 0;  // static storage: FrameStats::passes names it
    virtual Kind kind() const { return Kind::InFrame; }
    virtual Draws draws() const { return Draws::Uncounted; }
    virtual std::uint32_t reads() const = 0;  // PassResource bits
    virtual std::uint32_t writes() const = 0;
    // Whether the pass runs this frame; fills the pass's statistics (also when it does not).
    virtual bool prepare(FrameContext& frame) = 0;
    // Records the pass (only when prepare said it runs).
    virtual void record(vk::CommandList&, const FrameContext&) {}
    // After the frame's fence, in list order: results read back (every prepared pass).
    virtual void finish(FrameContext&, frame::RenderedImage&) {}
    // Device time of the frames the pass submitted itself in prepare (OwnFrames).
    virtual double own_device_ms() const { return 0.0; }
};

}  // namespace sylva::render
