#pragma once
// What one frame is asked to draw (FrameParams), the documented limits every renderer
// enforces, and the level-of-detail view a frame's culling uses. No Vulkan.
#include <cstdint>
#include <memory>

#include <glm/glm.hpp>

#include "sylva/frame/device_caps.h"
#include "sylva/frame/readback.h"
#include "sylva/frame/shadow.h"
#include "sylva/model/frame_instances.h"
#include "sylva/model/tessellation.h"
#include "sylva/model/undergrowth.h"
#include "sylva/scene/forest_builder.h"
#include "sylva/scene/scene.h"

namespace sylva::frame {

// Largest frame: both sides ≤ 4096 (schema). At 4096² the targets and readback buffers take
// about 0.6 GiB (1 sample) or 1 GiB (4× MSAA), within lavapipe's 2 GiB heap.
inline constexpr std::uint32_t kMaxImageSide = 4096;
// One storage buffer of instances must fit maxStorageBufferRange (128 MiB on lavapipe):
// 64-byte records, so 2 097 152 element instances per frame.
inline constexpr std::size_t kMaxInstancesPerFrame = (128u << 20) / sizeof(model::InstanceData);
// The joint palette likewise: 32-byte joint poses, 4 194 304 joints per frame.
inline constexpr std::size_t kMaxJointsPerFrame = (128u << 20) / sizeof(model::JointPose);
// Trees likewise: 48-byte records (model::TreeData, model::FarTreeData), 2 796 202 a frame.
inline constexpr std::size_t kMaxTreesPerFrame = (128u << 20) / sizeof(model::TreeData);
// Leaf clouds likewise: 32-byte records, 4 194 304 a frame.
inline constexpr std::size_t kMaxCloudsPerFrame = (128u << 20) / sizeof(model::FoliageData);
// Shadow casters likewise: 4-byte indices, 33 554 432 a frame over all cascades.
inline constexpr std::size_t kMaxCastersPerFrame = (128u << 20) / sizeof(std::uint32_t);
// Impostor textures: 16 to 1024 texels a side.
inline constexpr std::uint32_t kMinImpostorSize = 16, kMaxImpostorSize = 1024;

// Diagnostics of the bark, for measuring its seams (tests/render): RandomTiles gives every
// quad edge a colour of its own (the two quads at an edge disagree, as with unmatched
// tiles); QuadIds writes each quad's identity as flat colour instead of shading; Albedo
// writes the bark texels unlit; RandomAlbedo both.
enum class BarkDiagnostic : std::uint32_t { None = 0, RandomTiles = 1, QuadIds = 2, Albedo = 3, RandomAlbedo = 4 };

struct FrameParams {
    scene::CameraMatrices camera;
    scene::SceneSpec::Light light;
    std::uint32_t width = 1280;
    std::uint32_t height = 720;
    std::uint32_t msaa = 1;
    scene::Batching batching = scene::Batching::Instanced;
    float far_m = 2000.0f;
    // Near instances (FrameInstances::near_ranges) go through the tessellation pipeline
    // with these parameters; far ones through the plain one.
    bool tessellate = false;
    model::TessellationParams tess;
    // Element level of detail and culling (model::LodView; see lod_view()).
    using Lod = LodPolicy;
    Lod lod;
    // Bark: the tile configuration (an index into the renderer's BarkCatalogue::configs)
    // and, when ≥ 0, one exemplar for every species instead of each species' own. See
    // resolve_bark().
    int bark_config = 0;
    int bark_exemplar = -1;
    BarkDiagnostic bark_diagnostic = BarkDiagnostic::None;
    // Foliage (method §6). Impostors are baked each frame along `impostor_directions` view
    // directions (1: the camera's central direction, as the method; 9: a 3×3 grid across
    // the view, each cloud taking the nearest) × 4 yaw variants, `impostor_size` texels a side.
    scene::FoliageMode foliage = scene::FoliageMode::Impostor;
    std::uint32_t impostor_directions = 9;
    std::uint32_t impostor_size = 128;
    // The season (forest.season): each species' leaf colour of it. Its leaf-off trees have no
    // clouds already (build_forest); the whole-tree bakes grow their representatives in it.
    scene::Season season = scene::Season::Summer;
    // Copy the frame back into RenderedImage (off in a benchmark's steady-state loop: the
    // image then stays on the device and render() returns an empty image): the 8-bit
    // colour the tone map pass made (`colour8`; PNG, JPEG, WebP, GIF), the linear half
    // colour (`linear`; EXR, tests that measure radiance), or both.
    bool readback = true;
    // Time each pass on the device (FrameStats::passes, device_ms; the benchmark asks). Off
    // for requests: on lavapipe a timestamp between passes drains the rasterizer (a still of
    // 100 trees at 1280×720 drew in 480 ms with a pair around each pass, 320 ms without).
    bool pass_times = false;
    bool colour8 = true;
    bool linear = true;
    // Multiplies the linear colour before the tone curve (scene image.exposure).
    float exposure = 1.0f;
    // Sun shadows (the shadow pass; see shadow.h) and occlusion of the sky light (crown
    // interiors, trunk bases, the ground under crowns).
    ShadowSettings shadows;
    bool ambient_occlusion = true;
    bool forest_floor = true;  // the floor by the canopy (the ground occlusion pass draws the cover too)
    // The depth and tree-id outputs (EXR, tests; 1 sample only). Without them a frame
    // writes one colour target instead of three.
    bool aux = true;
    // With aux, the ground-truth outputs: the normal and motion targets and the per-tree
    // coverage (RenderedImage::normal_half, motion, coverage). Their frames write five colour
    // targets and pose their vertices twice, so only callers that read them ask.
    bool ground_truth = false;
    // Motion: the previous frame's pose (posed from the same forest, so its records are this
    // frame's; null: this frame's, no motion but the camera's) and camera (unset: this frame's).
    const model::FrameInstances* previous = nullptr;
    bool has_previous_camera = false;
    scene::CameraMatrices previous_camera;
    // The land (scene::Forest::terrain; null: level ground at y 0).
    std::shared_ptr<const model::Terrain> terrain;
    // The undergrowth (ground.undergrowth), the canopy over it (scene::Forest::canopy; null:
    // open ground), and the wind and time its sway reads (the motion channel's frame before
    // at previous_time).
    model::UndergrowthSpec undergrowth{0.0f};  // none unless frame_params() reads the scene's
    std::shared_ptr<const model::CanopyCover> canopy;
    model::Wind wind;
    float time = 0.0f, previous_time = 0.0f;
    // A whole-tree bake (render::FarTreeBakes): every surface writes its unlit albedo.
    bool albedo_bake = false;
};

// What FrameInstances::cull needs from the frame: camera, frustum planes, focal length in
// pixels, tessellation reach (when tessellating) and the LOD thresholds.
model::LodView lod_view(const FrameParams& params);

// The limits of FrameParams and of the frame's instance counts every renderer enforces;
// throws std::invalid_argument naming the limit. `bark_configs`: configurations loaded.
void check_frame_limits(const model::FrameInstances& frame, const FrameParams& params, std::size_t bark_configs);

// The scene's `bark` choice as FrameParams fields; throws scene::SceneError naming the
// field when the exemplar or the tile configuration is not loaded.
void resolve_bark(const BarkCatalogue& bark, const scene::SceneSpec::Bark& choice, FrameParams& params);

// The frame parameters of a scene (size, light, batching, tessellation over the device's
// defaults, bark, foliage) and what its frames read back; the camera is set per forest.
// Throws scene::SceneError for a tessellation level over the device's limit or bark that
// is not loaded.
FrameParams frame_params(const DeviceProfile& device, const scene::SceneSpec& spec, const Readback& readback);
}  // namespace sylva::frame
