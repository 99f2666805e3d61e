// Scene planning (forest, frame parameters, first frame, cost, admission) and drawing a
// plan's frames over the Renderer interface; see scene_plan.h.
#include "sylva/frame/scene_plan.h"

#include <algorithm>
#include <chrono>

#include "sylva/model/far_trees.h"

namespace sylva::frame {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

model::PoseInput pose_input(const scene::Forest& forest, const scene::SceneSpec& spec, const std::vector<std::uint32_t>& posed,
                            bool tree_lod) {
    model::PoseInput input = scene::pose_input(forest, spec);
    input.tree_lod = tree_lod;
    input.partial = posed.size() != forest.placements.size();
    input.posed = posed;
    return input;
}
// A LiDAR scan's pulses, area and cost: its sub-rays and skinned triangles on the CPU.
void plan_scan(ScenePlan& plan, const model::ElementSet& elements, const CostBudget& rates) {
    const scene::SceneSpec& spec = plan.spec;
    const auto& L = *spec.lidar;
    const glm::vec2 half(0.5f * spec.forest.width_m, 0.5f * spec.forest.depth_m);
    plan.scan_min = -half;
    plan.scan_max = half;
    if (L.scanner != scene::Scanner::Terrestrial && L.area_width_m > 0.0f) {
        plan.scan_max = 0.5f * glm::vec2(L.area_width_m, L.area_depth_m);
        plan.scan_min = -plan.scan_max;
    }
    plan.pulses = std::make_shared<const lidar::PulsePattern>(L, *plan.forest->terrain, plan.scan_min, plan.scan_max);
    CostEstimate& c = plan.cost;
    c = {};
    c.frames = 0;
    c.wood_triangles = lidar::ScanGeometry::wood_triangles(elements, plan.first_frame);
    if (c.wood_triangles > lidar::kMaxWoodTriangles)
        throw scene::SceneError("/forest/trees", "a LiDAR scan of these trees skins " + std::to_string(c.wood_triangles) +
                                                     " element triangles, more than the " + std::to_string(lidar::kMaxWoodTriangles) +
                                                     " one scan holds; scan fewer trees");
    c.rays = plan.pulses->size() * (L.divergence_mrad > 0.0f ? lidar::kSubRays : 1u);
    if (plan.rasters) {
        const glm::vec2 cells = glm::ceil((plan.scan_max - plan.scan_min) / L.raster_cell_m);
        if (cells.x > float(lidar::kMaxRasterSide) || cells.y > float(lidar::kMaxRasterSide))
            throw scene::SceneError("/lidar/raster_cell_m", "the rasters would be " + std::to_string(int(cells.x)) + " × " +
                                                                std::to_string(int(cells.y)) + " cells, more than " +
                                                                std::to_string(lidar::kMaxRasterSide) + " a side; use larger cells");
        c.rays += 4ull * std::uint64_t(cells.x) * std::uint64_t(cells.y);
    }
    c.cpu_ms = double(c.rays) * rates.ms_per_ray + double(c.wood_triangles) * rates.ms_per_wood_triangle;
}
}  // namespace

DeviceProfile profile_of(const Renderer& renderer) { return {renderer.caps(), renderer.bark(), renderer.leaf_triangles()}; }

ScenePlan plan_scene(const DeviceProfile& device, const model::ElementSet& elements, const model::SpeciesLibrary& species,
                     const scene::SceneSpec& spec, const PlanOptions& options) {
    const CostBudget* budget = options.budget;
    const int pose_threads = options.pose_threads;
    scene::ForestCache* tree_cache = options.tree_cache;
    ScenePlan plan;
    plan.spec = spec;
    auto t0 = Clock::now();
    if (tree_cache) {
        auto found = tree_cache->get_or_build(spec, elements, species);
        plan.forest = std::move(found.forest);
        plan.tree_cache = found.outcome;
    } else {
        plan.forest = std::make_shared<const scene::Forest>(scene::build_forest(spec, elements, species));
    }
    plan.grow_ms = ms_since(t0);
    const scene::Forest& forest = *plan.forest;
    const Readback readback = options.readback ? *options.readback : read_everything(spec);
    plan.params = frame_params(device, spec, readback);
    plan.params.terrain = forest.terrain;
    plan.params.canopy = forest.canopy;
    plan.tree_boxes = readback.tree_boxes;
    plan.rasters = readback.rasters;
    plan.model = readback.model && !spec.lidar;
    // The first frame: posed, the camera framing its forest (it stays put for the later
    // frames), culled, and its cost estimated before anything is drawn.
    // A forest of unique trees is framed by the bounds of its elements posed (all of them:
    // it is small), a larger one by its crowns at rest (nothing posed yet); then only the
    // trees some view draws by their elements are posed (model::element_trees).
    t0 = Clock::now();
    const std::vector<std::uint32_t> none;
    std::vector<std::uint32_t> all;
    const bool unique = forest.prototype.empty();
    if (unique) {
        all.resize(forest.placements.size());
        for (std::uint32_t t = 0; t < all.size(); ++t) all[t] = t;
    }
    const bool tree_lod = plan.params.lod.tree_px > 0.0f;
    model::PoseInput input = pose_input(forest, spec, unique ? all : none, tree_lod);
    input.threads = pose_threads;
    plan.first_frame.pose(elements, input);
    for (const auto& cam : spec.cameras) {
        scene::SceneSpec one = spec;
        one.camera = cam;
        plan.cameras.push_back(scene::resolve_camera(one, plan.first_frame.bounds_min(), plan.first_frame.bounds_max(), *forest.terrain));
    }
    std::vector<model::LodView> lods;
    for (const auto& cam : plan.cameras) {
        FrameParams q = plan.params;
        q.camera = cam;
        lods.push_back(lod_view(q));
    }
    model::element_trees(forest.rest_trees, forest.placements, lods, plan.posed);
    // A LiDAR scan sees every tree by its elements.
    const bool scan = spec.lidar.has_value();
    if (scan) {
        plan.posed.resize(forest.placements.size());
        for (std::uint32_t t = 0; t < plan.posed.size(); ++t) plan.posed[t] = t;
    }
    // What the element path would hold, refused before it is posed.
    std::size_t posed_elements = 0, posed_joints = 0;
    for (const std::uint32_t t : plan.posed) {
        posed_elements += forest.tree_at(t).instances.size();
        const model::RestPose* r = forest.rest_at(t);
        posed_joints += r ? r->rotations.size() : 0;
    }
    if (scan && (posed_elements > kMaxInstancesPerFrame || posed_joints > kMaxJointsPerFrame))
        throw scene::SceneError("/forest/trees", "a LiDAR scan poses every tree by its elements: these " +
                                                     std::to_string(plan.posed.size()) + " trees have " + std::to_string(posed_elements) +
                                                     " elements, more than the " + std::to_string(kMaxInstancesPerFrame) +
                                                     " one pose holds; scan fewer trees");
    if (posed_elements > kMaxInstancesPerFrame || posed_joints > kMaxJointsPerFrame)
        throw scene::SceneError(
            "/forest/trees", std::to_string(plan.posed.size()) + " trees drawn by their elements have " + std::to_string(posed_elements) +
                                 " elements and " + std::to_string(posed_joints) + " joints, more than the " +
                                 std::to_string(kMaxInstancesPerFrame) + " and " + std::to_string(kMaxJointsPerFrame) +
                                 " one frame can draw; plant fewer trees, or draw more of them whole (/quality/lod/tree_px)");
    if (!unique || plan.posed.size() != forest.placements.size()) {
        input = pose_input(forest, spec, plan.posed, tree_lod);
        input.threads = pose_threads;
        plan.first_frame.pose(elements, input);
    }
    plan.first_pose_ms = ms_since(t0);
    plan.params.camera = plan.cameras.front();
    plan.first_frame.select_trees(input, lod_view(plan.params));
    plan.first_frame.cull(elements, lod_view(plan.params));
    const CostBudget rates = budget ? *budget : default_budget(device.caps, 60.0);
    // Every view costs about what the first does (the pose is shared: counted once a view here).
    const auto views = static_cast<std::uint32_t>(plan.cameras.size());
    plan.species = &species;
    if (scan) {
        plan_scan(plan, elements, rates);
    } else if (plan.model) {
        // An export draws nothing; its bound is the file's size.
        plan.model_bytes = gltf::estimate_bytes(elements, forest, spec, plan.cameras.front(), 2 * device.leaf_triangles,
                                                device.leaf_triangles);  // (a cloud's cards: about two vertices a triangle)
        plan.cost.model_bytes = plan.model_bytes;
        const std::uint64_t bound = std::uint64_t(spec.gltf.max_mb) << 20;
        if (plan.model_bytes > bound)
            throw scene::SceneError("/output/gltf/max_mb", "this forest's glTF would be about " + std::to_string(plan.model_bytes >> 20) +
                                                               " MiB, more than the " + std::to_string(spec.gltf.max_mb) +
                                                               " MiB bound: raise output.gltf.max_mb (up to 2048), plant fewer "
                                                               "trees, or plant more than 500 (they then share 8 meshes a species)");
    } else {
        plan.cost = estimate_cost(elements, plan.first_frame, plan.params, spec.frames * views, device.leaf_triangles, rates);
    }
    if (budget) admit(plan.cost, *budget, device.caps.name);
    return plan;
}

SceneResult render_plan(Renderer& renderer, const model::ElementSet& elements, ScenePlan plan) {
    SceneResult out;
    const scene::SceneSpec& spec = plan.spec;
    out.timings.grow_ms = plan.grow_ms;
    out.tree_cache = plan.tree_cache;
    out.cost = plan.cost;
    out.cloud_radius = renderer.cloud_radius();
    if (plan.model) {
        // The forest itself instead of frames, on the CPU.
        if (!plan.species) throw std::invalid_argument("an export plan needs its species library");
        const auto dims = measure_forest(*plan.forest, elements, *plan.species, out.cloud_radius);
        std::vector<nlohmann::json> truth;
        truth.reserve(dims.size());
        for (std::size_t t = 0; t < dims.size(); ++t)
            truth.push_back(tree_truth(*plan.forest, t, *plan.species, &dims[t], plan.forest->placements[t].position));
        gltf::ForestSource source{elements, *plan.species, *plan.forest, spec, plan.cameras};
        source.foliage = renderer.foliage();
        source.bark = renderer.bark_library();
        source.bark_config = plan.params.bark_config;
        source.bark_exemplar = plan.params.bark_exemplar;
        source.truth = truth;
        out.model = std::make_shared<const gltf::ExportedForest>(gltf::export_forest(source));
        out.timings.pose_ms = plan.first_pose_ms + out.model->stats.pose_ms;
        out.trees = static_cast<std::uint32_t>(plan.forest->placements.size());
        out.elements = plan.forest->elements;
        out.forest = plan.forest;
        out.cameras = plan.cameras;
        return out;
    }
    if (spec.lidar) {
        // The scan instead of frames: on the CPU, through the posed first frame.
        if (!plan.species) throw std::invalid_argument("a LiDAR plan needs its species library");
        const auto t0 = Clock::now();
        const model::Terrain& terrain = *plan.forest->terrain;
        const lidar::ScanGeometry geometry(elements, *plan.species, renderer.foliage(), plan.first_frame, terrain);
        out.scan = std::make_shared<const lidar::Scan>(lidar::scan(geometry, terrain, *plan.pulses, *spec.lidar));
        if (plan.rasters)
            out.rasters = std::make_shared<const lidar::CanopyRasters>(
                lidar::canopy_rasters(geometry, terrain, plan.scan_min, plan.scan_max, spec.lidar->raster_cell_m));
        out.scan_ms = ms_since(t0);
        out.timings.pose_ms = plan.first_pose_ms;
        out.trees = plan.first_frame.trees();
        out.elements = plan.forest->elements;
        out.forest = plan.forest;
        out.cameras = plan.cameras;
        return out;
    }
    model::PoseInput input = pose_input(*plan.forest, spec, plan.posed, plan.params.lod.tree_px > 0.0f);
    model::FrameInstances& frame = plan.first_frame;
    // The motion channel: each frame's previous pose, 1 / fps before it.
    const bool motion = (spec.channels & scene::kMotion) && plan.params.aux && plan.params.ground_truth;
    model::FrameInstances previous;
    const auto views = static_cast<std::uint32_t>(plan.cameras.size());
    out.views = views;
    out.cameras = plan.cameras;
    out.frames.reserve(std::size_t(spec.frames) * views);
    double frame_ms = 0.0;
    // Posed once a frame, culled and drawn once a view; each view's parameters as a request
    // with that camera alone would have them.
    for (std::uint32_t i = 0; i < spec.frames; ++i) {
        double pose_ms = plan.first_pose_ms;
        if (i > 0) {
            input.time = spec.time + static_cast<float>(i) / spec.fps;
            const auto t0 = Clock::now();
            frame.pose(elements, input);
            pose_ms = ms_since(t0);
        }
        plan.params.time = input.time;
        plan.params.previous_time = input.time - 1.0f / spec.fps;
        if (motion) {
            model::PoseInput before = input;
            before.time = spec.time + (static_cast<float>(i) - 1.0f) / spec.fps;
            const auto t0 = Clock::now();
            previous.pose(elements, before);
            pose_ms += ms_since(t0);
            plan.params.previous = &previous;
        }
        out.timings.pose_ms += pose_ms;
        if (plan.tree_boxes) out.boxes.push_back(tree_boxes(frame, elements, out.cloud_radius));
        for (std::uint32_t v = 0; v < views; ++v) {
            plan.params.camera = plan.cameras[v];
            plan.params.far_m = spec.cameras[v].far_m;
            if (i > 0 || v > 0) {
                frame.select_trees(input, lod_view(plan.params));
                frame.cull(elements, lod_view(plan.params));
            }
            if (i == 0) out.lod.push_back(lod_view(plan.params));
            out.frames.push_back(renderer.render(frame, plan.params, out.stats));
            frame_ms += (v == 0 ? pose_ms : 0.0) + out.stats.upload_ms + out.stats.gpu_ms;
        }
    }
    out.timings.frame_ms = frame_ms / (double(spec.frames) * views);
    out.trees = frame.trees();
    out.elements = plan.forest->elements;
    out.forest = plan.forest;
    return out;
}

SceneResult render_scene(Renderer& renderer, const model::ElementSet& elements, const model::SpeciesLibrary& species,
                         const scene::SceneSpec& spec) {
    return render_plan(renderer, elements, plan_scene(profile_of(renderer), elements, species, spec));
}

}  // namespace sylva::frame
