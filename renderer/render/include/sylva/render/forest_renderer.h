#pragma once
// ForestRenderer: owns the element meshes on the device, the pipelines (created and warmed
// at construction), reusable targets and instance buffers, and draws one frame of
// FrameInstances offscreen.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "sylva/model/element_set.h"
#include "sylva/model/frame_instances.h"
#include "sylva/model/leaf_cloud.h"
#include "sylva/model/rule_set.h"
#include "sylva/model/tessellation.h"
#include "sylva/texture/bark_library.h"
#include "sylva/scene/forest_builder.h"
#include "sylva/scene/scene.h"
#include "sylva/vk/context.h"

namespace sylva::render {

// Largest frame: both sides ≤ 4096 (schema). At 4096² the targets and readback buffers take
// about 0.6 GiB (1 sample) or 1 GiB (4× MSAA), within lavapipe's 2 GiB heap.
inline constexpr std::uint32_t kMaxImageSide = 4096;
// One storage buffer of instances must fit maxStorageBufferRange (128 MiB on lavapipe):
// 64-byte records, so 2 097 152 element instances per frame.
inline constexpr std::size_t kMaxInstancesPerFrame = (128u << 20) / sizeof(model::InstanceData);
// The joint palette likewise: 32-byte joint poses, 4 194 304 joints per frame.
inline constexpr std::size_t kMaxJointsPerFrame = (128u << 20) / sizeof(model::JointPose);

// Leaf clouds likewise: 32-byte records, 4 194 304 a frame.
inline constexpr std::size_t kMaxCloudsPerFrame = (128u << 20) / sizeof(model::FoliageData);

struct RenderedImage {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::vector<std::uint16_t> rgba_half;  // linear RGBA, half floats, row 0 at the top
    bool has_aux = false;                  // depth and id (only with 1 sample)
    std::vector<float> depth;              // view distance, metres; +inf where nothing was hit
    std::vector<std::uint32_t> id;         // tree index + 1; 0 for ground and sky
};

struct FrameStats {
    std::string device;
    std::string driver;
    std::string batching;       // "instanced" or "per_element", after resolving auto
    std::uint32_t draw_calls = 0;
    std::uint64_t instances = 0;
    std::uint64_t triangles = 0;       // of the plain pipeline (CPU count) + tessellated primitives
    std::uint64_t tessellated_instances = 0;
    std::uint64_t patches = 0;         // quads sent through the tessellation pipeline
    std::uint64_t primitives = 0;      // primitives the element draws produced
    bool primitives_measured = false;  // from pipeline statistics queries, else a CPU count
    std::uint64_t mesh_bytes = 0;      // vertex + index buffers of the element meshes
    double upload_ms = 0.0;
    double gpu_ms = 0.0;        // submit to fence (record included)
    double record_ms = 0.0;     // recording the command buffer (CPU)
    double wait_ms = 0.0;       // submit and fence wait (CPU wall)
    double device_ms = -1.0;    // the frame's commands on the device (timestamp queries); −1 unsupported
    double bake_device_ms = -1.0;  // of which the impostor bake
    double readback_ms = 0.0;
    std::uint64_t foliage_clouds = 0;     // leaf clouds drawn
    std::uint64_t foliage_triangles = 0;  // of the clouds in the frame (impostors: 2 a cloud)
    std::uint32_t impostor_layers = 0;    // impostor textures baked this frame
    std::uint64_t coarse_instances = 0;   // drawn with the coarse mesh
    std::uint64_t culled_instances = 0;   // outside the frustum or below the cull size
};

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
    struct Lod {
        float coarse_px = 0.0f;
        float cull_px = 0.0f;
        bool frustum = true;
    } lod;
    // Bark: the tile configuration (an index into BarkLibrary::configs) and, when ≥ 0, one
    // exemplar for every species instead of each species' own. See resolve_bark().
    int bark_config = 0;
    int bark_exemplar = -1;
    BarkDiagnostic bark_diagnostic = BarkDiagnostic::None;
    // Foliage (method §6). Impostors are baked each frame along `impostor_directions` view
    // directions (1: the camera's central direction, as the method; 9: a 3×3 grid across
    // the view, each cloud taking the nearest) × 4 yaw variants, `impostor_size` texels a side.
    scene::FoliageMode foliage = scene::FoliageMode::Impostor;
    std::uint32_t impostor_directions = 9;
    std::uint32_t impostor_size = 128;
    // Copy the frame back into RenderedImage (off in a benchmark's steady-state loop: the
    // image then stays on the device and render() returns an empty image).
    bool readback = true;
    // The depth and tree-id outputs (EXR, tests; 1 sample only). Without them a frame
    // writes one colour target instead of three.
    bool aux = true;
};

// The device's default tessellation: tessellation is costly on lavapipe (about 2·L² more
// triangles a quad, a few million triangles a second), so CPU devices get a low level and a
// short reach. Max level within the device limit.
model::TessellationParams default_tessellation(const vk::DeviceInfo& device);

// The device's default element LOD: thin elements cost lavapipe as much as thick ones
// (geometry, not fill, is its wall), so CPU devices switch to the coarse mesh and cull
// sooner than GPUs.
FrameParams::Lod default_lod(const vk::DeviceInfo& device);

// What FrameInstances::cull needs from the frame: camera, frustum planes, focal length in
// pixels, tessellation reach (when tessellating) and the LOD thresholds.
model::LodView lod_view(const FrameParams& params);

class ForestRenderer {
public:
    // Uploads the element meshes, creates and warms every pipeline. Throws VulkanError.
    // `bark` (may be null: plain species colours; else it must outlive the renderer) is
    // uploaded as one texture array of Wang tiles with mipmaps per configuration; every
    // species' exemplar must be in it.
    // `foliage` (may be null: no leaves drawn; else it must outlive the renderer) is the
    // leaf-cloud mesh and leaf texture.
    ForestRenderer(vk::Context& ctx, const model::ElementSet& elements, const model::SpeciesLibrary& species,
                   const texture::BarkLibrary* bark = nullptr, const model::Foliage* foliage = nullptr);
    ~ForestRenderer();
    ForestRenderer(const ForestRenderer&) = delete;
    ForestRenderer& operator=(const ForestRenderer&) = delete;

    // Draws one frame and reads it back. Throws VulkanError (device lost included) or
    // std::invalid_argument for frames over the documented limits.
    RenderedImage render(const model::FrameInstances& frame, const FrameParams& params, FrameStats& stats);

    // Bark configurations are uploaded on first use; this uploads them all now (a server
    // does at start-up, so no request pays for it).
    void prepare_bark();

    // The scene's `bark` choice as FrameParams fields; throws scene::SceneError naming the
    // field when the exemplar or the tile configuration is not loaded.
    void resolve_bark(const scene::SceneSpec::Bark& bark, FrameParams& params) const;

    // The impostor texture of one layer (direction × 4 + yaw variant) as baked by the last
    // frame: RGBA half floats (rgb lit colour, a depth offset; 4 where no leaf), for tests.
    std::vector<std::uint16_t> read_impostor(std::uint32_t layer, std::uint32_t& size);

    // Triangles of the leaf-cloud mesh (0 without foliage).
    std::uint32_t leaf_triangles() const;
    vk::Context& context() { return ctx_; }
    const vk::Context& context() const { return ctx_; }

private:
    struct Impl;
    vk::Context& ctx_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace sylva::render
