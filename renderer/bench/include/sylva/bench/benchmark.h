#pragma once
// The benchmark (method §7): FPS against tree count, the paper's table measured on the
// device at hand, with per-phase timings, ablations and an image-quality check.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sylva/frame/renderer.h"
#include "sylva/model/element_set.h"
#include "sylva/model/rule_set.h"
#include "sylva/scene/scene.h"

namespace sylva::bench {

// The paper's tree counts and its two machines' FPS (method §7).
inline const std::vector<std::uint32_t> kPaperCounts{1, 10, 50, 100, 250, 500, 1000};
// The default rows: the paper's counts, then forest scale (tree-level detail) to 100 000.
inline const std::vector<std::uint32_t> kDefaultCounts{1, 10, 50, 100, 250, 500, 1000, 10000, 100000};
// Rows up to this many trees also measure every tree drawn by its elements (the
// elements_only variant, and the default's SSIM against it).
inline constexpr std::uint32_t kElementsOnlyMaxTrees = 1000;
inline const std::vector<double> kPaperGtx980Ti{1880, 1050, 280, 160, 57, 35, 17};
inline const std::vector<double> kPaperGtx950M{320, 230, 90, 40, 26, 12, 6};

// The default camera's orbit about the forest's vertical axis: 0.5° a frame, 15° a second
// of animation time — slow enough that a row's frames show the same forest.
inline constexpr float kOrbitDegreesPerFrame = 0.5f;

// What one variant changes against the default quality.
struct Variant {
    std::string name =
        "default";  // default, fixed_camera, per_element, instanced, no_lod, foliage_geometry, no_shadows, no_ambient_occlusion,
                    // no_floor, no_terrain, no_undergrowth
    scene::Batching batching = scene::Batching::Instanced;
    scene::FoliageMode foliage = scene::FoliageMode::Impostor;
    bool no_lod = false;                // every element tessellated at the device's maximum level
    bool fixed_camera = false;          // the first view for the whole row (default: the orbit)
    bool no_shadows = false;            // quality.shadows.enabled false
    bool no_ambient_occlusion = false;  // quality.ambient_occlusion false
    bool no_floor = false;              // ground.floor false
    bool no_terrain = false;            // level ground instead of the rows' rolling land (terrain.relief_m 0)
    bool no_undergrowth = false;        // ground.undergrowth.density 0
    bool elements_only = false;         // quality.lod.tree_px 0: every tree by its elements (no tree-level detail)
};

struct Options {
    std::vector<std::uint32_t> counts = kDefaultCounts;
    std::uint32_t frames = 20;  // timed frames per row (after 2 warm-up frames)
    std::uint32_t width = 1280, height = 720;
    scene::FoliageMode foliage = scene::FoliageMode::Impostor;
    scene::Batching batching = scene::Batching::Instanced;
    // A scene's `quality` object (tessellation, lod); foliage and batching come from the
    // fields above or the variant.
    nlohmann::json quality = nlohmann::json::object();
    bool fixed_camera = true;  // also run the fixed_camera variant (reported beside the default)
    bool ablations = false;    // also run per_element, instanced, no_lod, foliage_geometry, no_shadows, no_ambient_occlusion, no_floor,
                               // no_terrain, no_undergrowth
    // no_lod rows (and the SSIM check against them) only up to this many trees; on
    // lavapipe a no-LOD frame of a big forest takes minutes. 0: the device's default
    // (10 on CPU devices, 1000 on GPUs).
    std::uint32_t no_lod_max_trees = 0;
    double time_budget_s = 300.0;  // rows not started within it are reported as not reached
    // The still benchmark (still.h) instead, `repeats` requests a measure.
    bool still = false;
    std::uint32_t repeats = 5;
};

// One tree count of a variant. The forest of a row (a fixed, documented rule so runs
// compare): `trees` trees of the default species mix planted at least 5 m apart (Poisson
// disk) in a square of max(20, 1.6·√trees·5) m a side from seed 1, on rolling land (a
// procedural relief of 20 m, hills 400 m across, the default undergrowth and floor), wind 4 m/s with gusts,
// frames at t = i / 30 s. The camera starts as the automatic camera (the forest's centre
// from the south-west, 15° above the horizon, the whole forest in view) and orbits the
// forest's centre at kOrbitDegreesPerFrame, so every frame, warm-up and timed, sees a new
// view and pays what a new view costs (LOD split, culling, the impostor bake); the
// `fixed_camera` variant keeps the first view for the whole row (the bake is then reused
// after the first frame). One frame of the steady-state loop is pose + LOD split + upload +
// impostor bake + draw + wait; the frame is not read back.
struct Row {
    std::uint32_t trees = 0;
    bool reached = false;      // false: the time budget ran out before this row
    std::uint32_t frames = 0;  // timed frames (may be fewer than asked when the budget ran out)
    std::uint64_t elements = 0, instances = 0, draw_calls = 0, patches = 0, primitives = 0;
    std::uint64_t clouds = 0, foliage_triangles = 0;
    std::uint64_t tessellated = 0, coarse = 0, culled = 0;  // element instances by LOD (the rest: full mesh)
    std::uint64_t far_trees = 0;                            // trees drawn whole (last frame; the switch band counts both ways)
    std::uint32_t posed_trees = 0;                          // trees drawn by their elements (last frame)
    double fps = 0.0;                                       // frames / wall time of the steady-state loop
    double frame_ms_mean = 0.0, frame_ms_p50 = 0.0, frame_ms_p95 = 0.0;
    // CPU ms per frame (means): pose (with the LOD split), upload, record, submit + wait.
    double pose_ms = 0.0, upload_ms = 0.0, record_ms = 0.0, wait_ms = 0.0;
    double device_ms = -1.0;  // timestamp queries; −1 unsupported
    // Per pass of the renderer (FrameStats::passes, in their order), its mean device ms;
    // empty without timestamps.
    struct PassMs {
        std::string name;
        double ms = 0.0;
    };
    std::vector<PassMs> pass_device_ms;
    std::uint64_t shadow_casters = 0;           // element instances drawn into the cascades (last frame)
    double readback_ms = 0.0, encode_ms = 0.0;  // once per row, apart from the loop (PNG)
    double ssim = -1.0;                         // against the no-LOD frame of the same forest; −1 not measured
    double ssim_elements = -1.0;                // against every tree drawn by its elements (default element LOD); −1 not measured
    std::uint32_t impostor_bakes = 0;           // timed frames that baked the impostors (a new view or light)
};

struct VariantResult {
    Variant variant;
    std::vector<Row> rows;
};

struct Report {
    std::string device, driver, device_type, cpu, lp_num_threads, build_type, revision;
    std::uint32_t width = 0, height = 0, frames = 0;
    double time_budget_s = 0.0, elapsed_s = 0.0;
    std::vector<VariantResult> variants;  // [0] is the default
};

// Runs the benchmark on `renderer`. `progress` (may be empty) is called after each row.
// The CLI's `sylva bench` and the service's POST /v1/benchmark run this same code.
Report run(frame::Renderer& renderer, const model::ElementSet& elements, const model::SpeciesLibrary& species, const Options& options,
           const std::function<void(const VariantResult&, const Row&)>& progress = {});

// The report as JSON (schema/benchmark.schema.json), a markdown table (with the paper's
// columns and the ablations' ratios to the default), and an SVG plot of FPS against tree
// count, log scales, with the paper's two machines for reference.
nlohmann::json to_json(const Report& report);
std::string to_markdown(const Report& report);

// What every report's numbers describe, by something a rewritten history keeps: the git
// tree hashes of renderer/, shaders/ and assets/ at build time ({"renderer": HASH, …}; a
// hash ends "-modified" where that folder had uncommitted changes, and is "unknown" without
// git). tools/bench/benchmark_docs.py --check compares them
// with the checkout's.
nlohmann::json source_trees();
std::string to_svg(const Report& report);

// Options from a POST /v1/benchmark body (validated against the request schema embedded
// from schema/benchmark-request.schema.json). Throws scene::SceneError naming the field.
Options parse_options(const nlohmann::json& body, double max_budget_s);
std::string_view request_schema_text();
std::string_view report_schema_text();

// Mean structural similarity of two equally sized 8-bit RGBA images (luma, 8×8 windows).
double ssim(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, std::uint32_t width, std::uint32_t height);

}  // namespace sylva::bench
