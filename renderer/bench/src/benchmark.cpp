// The benchmark run: variants (orbit, fixed camera, ablations), rows of tree counts, timed
// frames with their phases, the SSIM check of level of detail (see benchmark.h).
#include "sylva/bench/benchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include <glm/glm.hpp>

#include "sylva/frame/scene_plan.h"
#include "sylva/image/encode.h"
#include "sylva/image/output.h"
#include "sylva/model/frame_instances.h"
#include "sylva/scene/forest_builder.h"

#ifndef SYLVA_BUILD_TYPE
#define SYLVA_BUILD_TYPE "unknown"
#endif

namespace sylva::bench {

const char* revision();  // generated at build time (cmake/SylvaRevision.cmake)

// The host's CPU (its /proc/cpuinfo model name), for the reports.
std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            const auto p = line.find(':');
            return p == std::string::npos ? line : line.substr(p + 2);
        }
    return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const double pos = q * double(v.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const auto hi = std::min(v.size() - 1, lo + 1);
    return v[lo] + (v[hi] - v[lo]) * (pos - double(lo));
}

// Adds a frame's per-pass device times to the row's sums, pass by pass by name (a pass the
// row has not seen yet is appended).
void add_pass_times(const frame::FrameStats& stats, std::vector<Row::PassMs>& sums) {
    for (std::size_t i = 0; i < stats.passes.size(); ++i) {
        const frame::PassTime& t = stats.passes[i];
        std::size_t k = i < sums.size() && sums[i].name == t.name ? i : 0;
        while (k < sums.size() && sums[k].name != t.name) ++k;
        if (k == sums.size()) sums.push_back({std::string(t.name), 0.0});
        sums[k].ms += t.device_ms;
    }
}

// The row's scene: the documented fixed rule (benchmark.h).
scene::SceneSpec row_scene(std::uint32_t trees, const Options& o, const Variant& v) {
    scene::SceneSpec s = scene::parse_scene(nlohmann::json{{"quality", o.quality}}.dump());
    s.seed = 1;
    s.forest.trees = trees;
    s.forest.spacing_m = 5.0f;
    // A square of 1.6 · √N · 5 m a side (at least 20 m): Poisson-disk planting at 5 m fills
    // about 40 % of it.
    s.forest.has_area = true;
    s.forest.width_m = s.forest.depth_m = std::max(20.0f, 1.6f * std::sqrt(float(trees)) * 5.0f);
    if (trees > kElementsOnlyMaxTrees) {
        // Forest scale: framed whole, a forest this size would be a few pixels a tree behind
        // kilometres of haze. The camera flies 120 m up over its south-west corner looking
        // across it to the centre (the orbit turns about that), the far plane past the
        // opposite corner: nearly every tree is in the view.
        const float half = 0.5f * s.forest.width_m;
        s.camera.automatic = false;
        s.camera.position = glm::vec3(-half - 10.0f, 120.0f, -half - 10.0f);
        s.camera.target = glm::vec3(0.0f, 0.0f, 0.0f);
        s.camera.far_m = 3.0f * half + 100.0f;
        s.cameras = {s.camera};
    }
    s.wind.strength = 4.0f;
    s.wind.gustiness = 0.5f;
    // Rolling land: 20 m from the lowest to the highest point, hills 400 m across.
    s.terrain.relief_m = v.no_terrain ? 0.0f : 20.0f;
    s.terrain.scale_m = 400.0f;
    s.image.width = o.width;
    s.image.height = o.height;
    s.image.msaa = 1;
    s.batching = v.batching;
    s.foliage = v.foliage;
    if (v.no_shadows) s.shadows.enabled = false;
    if (v.no_ambient_occlusion) s.ambient_occlusion = false;
    if (v.no_floor) s.forest_floor = false;
    if (v.no_undergrowth) s.undergrowth.density = 0.0f;
    if (v.elements_only) s.lod.tree_px = 0.0f;
    return s;
}

}  // namespace

Report run(frame::Renderer& renderer, const model::ElementSet& elements, const model::SpeciesLibrary& species, const Options& o,
           const std::function<void(const VariantResult&, const Row&)>& progress) {
    const auto start = Clock::now();
    const auto& info = renderer.caps();
    Report rep;
    rep.device = info.name;
    rep.driver = info.driver;
    rep.device_type = info.type;
    rep.cpu = cpu_model();
    const char* lp = std::getenv("LP_NUM_THREADS");
    rep.lp_num_threads = lp ? lp : "";
    rep.build_type = SYLVA_BUILD_TYPE;
    rep.revision = revision();
    rep.width = o.width;
    rep.height = o.height;
    rep.frames = o.frames;
    rep.time_budget_s = o.time_budget_s;
    const std::uint32_t no_lod_max = o.no_lod_max_trees ? o.no_lod_max_trees : (info.is_cpu ? 10u : 1000u);

    std::vector<Variant> variants;
    Variant def;
    def.batching = o.batching;
    def.foliage = o.foliage;
    variants.push_back(def);
    if (o.fixed_camera) {
        Variant v = def;
        v.name = "fixed_camera";
        v.fixed_camera = true;
        variants.push_back(v);
    }
    if (!o.ablations) {
        Variant v = def;
        v.name = "elements_only";
        v.elements_only = true;
        variants.push_back(v);
    }
    if (o.ablations) {
        Variant v = def;
        v.name = "per_element";
        v.batching = scene::Batching::PerElement;
        variants.push_back(v);
        v.name = "instanced";
        v.batching = scene::Batching::Instanced;
        variants.push_back(v);
        v = def;
        v.name = "no_lod";
        v.no_lod = true;
        variants.push_back(v);
        v = def;
        v.name = "foliage_geometry";
        v.foliage = scene::FoliageMode::Geometry;
        variants.push_back(v);
        v = def;
        v.name = "no_shadows";
        v.no_shadows = true;
        variants.push_back(v);
        v = def;
        v.name = "no_ambient_occlusion";
        v.no_ambient_occlusion = true;
        variants.push_back(v);
        v = def;
        v.name = "no_floor";
        v.no_floor = true;
        variants.push_back(v);
        v = def;
        v.name = "no_terrain";
        v.no_terrain = true;
        variants.push_back(v);
        v = def;
        v.name = "no_undergrowth";
        v.no_undergrowth = true;
        variants.push_back(v);
    }
    const double budget_ms = o.time_budget_s * 1000.0;
    auto out_of_time = [&] { return ms(start, Clock::now()) > budget_ms; };

    // Rows in order of tree count, variants interleaved, so a short budget still measures
    // every variant on the small counts.
    rep.variants.resize(variants.size());
    for (std::size_t vi = 0; vi < variants.size(); ++vi) rep.variants[vi].variant = variants[vi];
    model::FrameInstances frame;
    for (const std::uint32_t trees : o.counts) {
        for (std::size_t vi = 0; vi < variants.size(); ++vi) {
            const Variant& v = variants[vi];
            Row row;
            row.trees = trees;
            if (v.no_lod && trees > no_lod_max) continue;  // not measured: minutes a frame
            if (v.elements_only && trees > kElementsOnlyMaxTrees) continue;
            if (out_of_time()) {
                rep.variants[vi].rows.push_back(row);
                if (progress) progress(rep.variants[vi], row);
                continue;
            }
            const scene::SceneSpec spec = row_scene(trees, o, v);
            const scene::Forest forest = scene::build_forest(spec, elements, species);
            frame::FrameParams p = frame::frame_params(renderer, spec, image::readback_of(scene::OutputFormat::Png, spec));
            p.terrain = forest.terrain;
            p.canopy = forest.canopy;
            p.pass_times = true;  // every pass timed on the device (pass_device_ms)
            if (v.no_lod) {
                p.tess = frame::default_tessellation(info);
                p.tess.full_detail_distance = 1e9f;
                p.tess.lod_distance = 1e9f;
                p.tessellate = p.tess.max_level > 1.0f;
                p.lod = {0.0f, 0.0f, false};  // every element, full mesh
            }
            model::PoseInput input = scene::pose_input(forest, spec);
            input.time = 0.0f;
            input.tree_lod = p.lod.tree_px > 0.0f;
            // Framed as a request frames it: a forest of unique trees by its elements posed,
            // a larger one by its crowns at rest.
            std::vector<std::uint32_t> posed;
            const std::vector<std::uint32_t> none;
            input.partial = !forest.prototype.empty();
            input.posed = none;
            frame.pose(elements, input);
            const scene::CameraMatrices first_view = scene::resolve_camera(spec, frame.bounds_min(), frame.bounds_max(), *forest.terrain);
            // Frame f's view: the first one turned by f · kOrbitDegreesPerFrame about the
            // vertical through its target (the same for every frame of a fixed_camera row).
            scene::SceneSpec orbit = spec;
            orbit.camera.automatic = false;
            orbit.camera.above_ground = false;  // first_view's heights are the world's
            orbit.camera.target = first_view.target;
            auto view_at = [&](std::uint32_t f) {
                if (v.fixed_camera || f == 0) return first_view;
                const float a = glm::radians(kOrbitDegreesPerFrame * float(f));
                const glm::vec3 d = first_view.position - first_view.target;
                orbit.camera.position =
                    first_view.target + glm::vec3(std::cos(a) * d.x + std::sin(a) * d.z, d.y, -std::sin(a) * d.x + std::cos(a) * d.z);
                return scene::resolve_camera(orbit, frame.bounds_min(), frame.bounds_max());
            };
            // A frame: the trees this view draws by their elements posed (the rest whole),
            // the tree switch, element LOD.
            auto pose_frame = [&](const frame::FrameParams& q) {
                const model::LodView lv = frame::lod_view(q);
                model::element_trees(forest.rest_trees, forest.placements, {&lv, 1}, posed);
                input.partial = posed.size() != forest.placements.size();
                input.posed = posed;
                frame.pose(elements, input);
                frame.select_trees(input, lv);
                frame.cull(elements, lv);
            };
            p.camera = first_view;
            p.readback = false;
            frame::FrameStats stats;
            std::vector<double> frame_ms;
            frame_ms.reserve(o.frames);
            double pose = 0, upload = 0, record = 0, wait = 0, device = 0;
            std::uint32_t bakes = 0;
            bool have_device = true;
            const std::uint32_t warmup = 2;
            Clock::time_point loop_start;
            std::uint32_t timed = 0;
            for (std::uint32_t f = 0; f < warmup + o.frames; ++f) {
                if (f == warmup) loop_start = Clock::now();
                const auto t0 = Clock::now();
                input.time = float(f) / 30.0f;
                p.camera = view_at(f);
                pose_frame(p);
                const auto t1 = Clock::now();
                renderer.render(frame, p, stats);
                const auto t2 = Clock::now();
                if (f < warmup) continue;
                ++timed;
                frame_ms.push_back(ms(t0, t2));
                pose += ms(t0, t1);
                upload += stats.upload_ms;
                record += stats.record_ms;
                wait += stats.wait_ms;
                if (stats.device_ms < 0) have_device = false;
                device += stats.device_ms;
                add_pass_times(stats, row.pass_device_ms);
                if (stats.impostor_layers > 0) ++bakes;
                if (out_of_time()) break;  // keep what was measured, at least one frame
            }
            const double loop_ms = ms(loop_start, Clock::now());
            row.reached = true;
            row.frames = timed;
            row.elements = forest.elements;
            row.instances = stats.instances;
            row.draw_calls = stats.draw_calls;
            row.patches = stats.patches;
            row.primitives = stats.primitives;
            row.tessellated = stats.tessellated_instances;
            row.coarse = stats.coarse_instances;
            row.culled = stats.culled_instances;
            row.far_trees = stats.far_trees;
            row.posed_trees = stats.posed_trees;
            row.clouds = stats.foliage_clouds;
            row.foliage_triangles = stats.foliage_triangles;
            row.fps = loop_ms > 0 ? 1000.0 * timed / loop_ms : 0.0;
            double sum = 0;
            for (double x : frame_ms) sum += x;
            row.frame_ms_mean = timed ? sum / timed : 0;
            row.frame_ms_p50 = percentile(frame_ms, 0.5);
            row.frame_ms_p95 = percentile(frame_ms, 0.95);
            const double n = timed ? double(timed) : 1.0;
            row.pose_ms = pose / n;
            row.upload_ms = upload / n;
            row.record_ms = record / n;
            row.wait_ms = wait / n;
            row.device_ms = have_device ? device / n : -1.0;
            if (have_device)
                for (auto& pass : row.pass_device_ms) pass.ms /= n;
            else row.pass_device_ms.clear();
            row.shadow_casters = stats.shadow_casters;
            // Readback and encode, once, apart from the loop; and the image-quality check
            // of the default against the no-LOD frame of the same forest at t = 0.
            input.time = 0.0f;
            p.camera = first_view;
            pose_frame(p);
            p.readback = true;
            const auto t0 = Clock::now();
            const auto img = renderer.render(frame, p, stats);
            row.readback_ms = stats.readback_ms;
            const auto t1 = Clock::now();
            (void)image::encode_png(img, spec.image.exposure);
            row.encode_ms = ms(t1, Clock::now());
            (void)t0;
            row.impostor_bakes = bakes;
            if (vi == 0 && trees <= kElementsOnlyMaxTrees && !out_of_time()) {
                frame::FrameParams q = p;
                q.lod.tree_px = 0.0f;  // every tree by its elements
                pose_frame(q);
                const auto full = renderer.render(frame, q, stats);
                std::vector<std::uint8_t> sa, sb;
                row.ssim_elements = ssim(image::colour8(img, spec.image.exposure, sa), image::colour8(full, spec.image.exposure, sb),
                                         img.width, img.height);
            }
            if (vi == 0 && trees <= no_lod_max && !out_of_time()) {
                frame::FrameParams q = p;
                q.tess = frame::default_tessellation(info);
                q.tess.full_detail_distance = 1e9f;
                q.tess.lod_distance = 1e9f;
                q.tessellate = q.tess.max_level > 1.0f;
                q.lod = {0.0f, 0.0f, false};  // every element of every tree, full mesh
                pose_frame(q);
                const auto full = renderer.render(frame, q, stats);
                std::vector<std::uint8_t> sa, sb;
                row.ssim = ssim(image::colour8(img, spec.image.exposure, sa), image::colour8(full, spec.image.exposure, sb), img.width,
                                img.height);
            }
            rep.variants[vi].rows.push_back(row);
            if (progress) progress(rep.variants[vi], row);
        }
    }
    rep.elapsed_s = ms(start, Clock::now()) / 1000.0;
    return rep;
}

double ssim(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, std::uint32_t w, std::uint32_t h) {
    auto luma = [&](const std::vector<std::uint8_t>& img, std::size_t i) {
        return (0.2126 * img[4 * i] + 0.7152 * img[4 * i + 1] + 0.0722 * img[4 * i + 2]) / 255.0;
    };
    constexpr double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    constexpr std::uint32_t k = 8;
    double total = 0.0;
    std::size_t windows = 0;
    for (std::uint32_t y0 = 0; y0 + k <= h; y0 += k / 2)
        for (std::uint32_t x0 = 0; x0 + k <= w; x0 += k / 2) {
            double ma = 0, mb = 0;
            for (std::uint32_t y = y0; y < y0 + k; ++y)
                for (std::uint32_t x = x0; x < x0 + k; ++x) {
                    const std::size_t i = std::size_t(y) * w + x;
                    ma += luma(a, i);
                    mb += luma(b, i);
                }
            ma /= k * k;
            mb /= k * k;
            double va = 0, vb = 0, cov = 0;
            for (std::uint32_t y = y0; y < y0 + k; ++y)
                for (std::uint32_t x = x0; x < x0 + k; ++x) {
                    const std::size_t i = std::size_t(y) * w + x;
                    const double da = luma(a, i) - ma, db = luma(b, i) - mb;
                    va += da * da;
                    vb += db * db;
                    cov += da * db;
                }
            va /= k * k - 1;
            vb /= k * k - 1;
            cov /= k * k - 1;
            total += ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
            ++windows;
        }
    return windows ? total / double(windows) : 1.0;
}

}  // namespace sylva::bench
