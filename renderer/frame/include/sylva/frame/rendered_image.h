#pragma once
// What a frame gives back: the image (RenderedImage) and the frame's statistics
// (FrameStats, PassTime), without Vulkan.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace sylva::frame {

// The image of a frame: the 8-bit sRGB colour the device tone-mapped; the linear half-float
// RGBA where asked for, and with one sample the view distance and tree id of every pixel.
// No Vulkan: the encoders (sylva_image), the benchmark and the service use it, and
// FrameStats, without the device.
struct RenderedImage {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    std::vector<std::uint8_t> rgba8;       // sRGB RGBA (alpha 255), tone-mapped on the device; row 0 at the top
    std::vector<std::uint16_t> rgba_half;  // linear RGBA, half floats, row 0 at the top
    bool has_aux = false;                  // depth and id (only with 1 sample)
    std::vector<float> depth;              // view distance, metres (orthographic: from the image plane); +inf where nothing was hit
    // Tree index + 1 in bits 0–22; bit 31 set on foliage, bit 30 on the trunk; 0 for ground
    // and sky (see frame/ground_truth.h for the channels made from it).
    std::vector<std::uint32_t> id;
    std::vector<std::uint16_t> normal_half;  // world normal xyz (w 0), half floats; 0 on the sky
    // Screen-space motion, pixels (x right, y down), xy interleaved: this pixel minus where its
    // surface point was in the previous frame (FrameParams::previous, previous_camera).
    std::vector<float> motion;
    // With FrameParams::coverage: per tree id (index + 1) the pixels it is drawn on whether
    // or not it is in front (its unoccluded area), and the pixels where more trees met than
    // the count holds (each tree past the sixth at a pixel goes uncounted there).
    std::vector<std::uint32_t> coverage;
    std::uint64_t coverage_overflow = 0;
};

// One pass of a frame on the device (a timestamp pair around its commands; a pass that
// made frames of its own, the whole-tree bake, counts theirs).
struct PassTime {
    std::string_view name;   // the pass's name (static storage): "impostor_bake", "shadow", "forest", ...
    double device_ms = 0.0;  // 0: the pass did not run this frame
};

struct FrameStats {
    std::string device;
    std::string driver;
    std::string batching;  // "instanced" or "per_element"
    std::uint32_t draw_calls = 0;
    std::uint64_t instances = 0;
    std::uint64_t undergrowth = 0;     // undergrowth cards drawn
    std::uint64_t ground_patches = 0;  // terrain patches drawn (model::TerrainLod; 128 triangles each)
    std::uint64_t triangles = 0;       // of the plain pipeline (CPU count) + tessellated primitives
    std::uint64_t tessellated_instances = 0;
    std::uint64_t patches = 0;         // quads sent through the tessellation pipeline
    std::uint64_t primitives = 0;      // primitives the element draws produced
    bool primitives_measured = false;  // from pipeline statistics queries, else a CPU count
    std::uint64_t mesh_bytes = 0;      // vertex + index buffers of the element meshes
    double upload_ms = 0.0;
    double gpu_ms = 0.0;      // submit to fence (record included)
    double record_ms = 0.0;   // recording the command buffer (CPU)
    double wait_ms = 0.0;     // submit and fence wait (CPU wall)
    double device_ms = -1.0;  // the frame's commands on the device (timestamp queries); −1 unsupported
    // Every pass of the renderer in the order they run, this frame's device time each
    // (empty without timestamps).
    std::vector<PassTime> passes;
    std::uint32_t shadow_cascades = 0;       // drawn this frame (0: no shadows)
    std::uint32_t shadow_draw_calls = 0;     // of the shadow and ground occlusion passes (not in draw_calls)
    std::uint64_t shadow_casters = 0;        // element instances drawn into them, over all cascades
    std::uint64_t shadow_cloud_casters = 0;  // leaf clouds likewise
    double readback_ms = 0.0;
    std::uint64_t foliage_clouds = 0;     // leaf clouds drawn
    std::uint64_t foliage_triangles = 0;  // of the clouds in the frame (impostors: 2 a cloud)
    std::uint32_t impostor_layers = 0;    // impostor textures baked this frame
    std::uint64_t coarse_instances = 0;   // drawn with the coarse mesh
    std::uint64_t culled_instances = 0;   // outside the frustum or below the cull size
    std::uint64_t far_trees = 0;          // trees drawn whole (impostors), in the switch band too
    std::uint32_t posed_trees = 0;        // trees drawn by their elements (posed)
    double far_bake_ms = 0.0;             // whole-tree bakes made for this frame (0: all were held)
};

}  // namespace sylva::frame
