// Ground-truth channels, camera models and per-tree metadata of a drawn frame (see
// ground_truth.h).
#include "sylva/frame/ground_truth.h"

#include "sylva/model/far_trees.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>

namespace sylva::frame {

namespace {

using json = nlohmann::json;

json row_major(const glm::dmat3& m) {
    json out = json::array();
    for (int r = 0; r < 3; ++r) out.push_back({m[0][r], m[1][r], m[2][r]});
    return out;
}
json row_major(const glm::dmat4& m) {
    json out = json::array();
    for (int r = 0; r < 4; ++r) out.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
    return out;
}
json vec(const glm::vec3& v) { return {v.x, v.y, v.z}; }
json vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

SemanticClass semantic_class(std::uint32_t id, float depth) {
    if ((id & kIdTreeMask) == 0) {
        if (id & kIdUndergrowthBit) return SemanticClass::Undergrowth;
        return std::isinf(depth) ? SemanticClass::Sky : SemanticClass::Ground;
    }
    if (id & kIdFoliageBit) return SemanticClass::Foliage;
    return (id & kIdTrunkBit) ? SemanticClass::Trunk : SemanticClass::Branch;
}

glm::dvec2 CameraModel::project(const glm::dvec3& world, double* depth) const {
    const glm::dvec3 c = R * world + t;
    if (depth) *depth = c.z;
    if (kind == scene::Projection::Orthographic) {
        const glm::dvec3 p = K * glm::dvec3(c.x, c.y, 1.0);
        return {p.x, p.y};
    }
    if (kind == scene::Projection::Fisheye) {
        const double r = std::sqrt(c.x * c.x + c.y * c.y), theta = std::atan2(r, c.z);
        const glm::dvec3 p = K * (r > 0.0 ? glm::dvec3(theta * c.x / r, theta * c.y / r, 1.0) : glm::dvec3(0.0, 0.0, 1.0));
        return {p.x, p.y};
    }
    const glm::dvec3 p = K * c;
    return {p.x / p.z, p.y / p.z};
}

CameraModel camera_model(const scene::CameraMatrices& camera, const scene::SceneSpec::Camera& spec, std::uint32_t width,
                         std::uint32_t height) {
    CameraModel m;
    m.width = width;
    m.height = height;
    m.view = glm::dmat4(camera.view);
    m.kind = spec.projection;
    const double aspect = double(width) / double(height);
    if (spec.projection == scene::Projection::Orthographic) {
        const double h = 0.5 * double(spec.ortho_height_m), w = h * aspect;
        m.projection = glm::ortho(-w, w, -h, h, double(spec.near_m), double(spec.far_m));
    } else if (spec.projection == scene::Projection::Fisheye) {
        m.projection = glm::dmat4(1.0);  // not a matrix: the fisheye model of K
    } else {
        m.projection = glm::perspective(glm::radians(double(spec.fov_deg)), aspect, double(spec.near_m), double(spec.far_m));
    }
    // OpenGL's camera looks along −z with y up; OpenCV's along +z with y down.
    const glm::dmat3 flip(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
    m.R = flip * glm::dmat3(m.view);
    m.t = flip * glm::dvec3(m.view[3]);
    // Clip x = P00 · x / −z maps [−1, 1] onto the image's [0, width] (pixel edges); OpenCV
    // counts from the first pixel's centre. Orthographic likewise, x in metres; a fisheye's
    // f is pixels per radian: (shorter side / 2) / (fov / 2).
    double fx = m.projection[0][0] * 0.5 * width, fy = m.projection[1][1] * 0.5 * height;
    if (spec.projection == scene::Projection::Fisheye)
        fx = fy = 0.5 * double(std::min(width, height)) / (0.5 * glm::radians(double(spec.fov_deg)));
    m.K = glm::dmat3(fx, 0.0, 0.0, 0.0, fy, 0.0, 0.5 * width - 0.5, 0.5 * height - 0.5, 1.0);
    return m;
}

void mask_outside_image_circle(const scene::Lens& lens, RenderedImage& img) {
    if (lens.projection != scene::Projection::Fisheye || img.width == 0 || img.height == 0) return;
    const std::size_t px = std::size_t(img.width) * img.height;
    const double r = lens.circle_radius_px(), cx = 0.5 * img.width, cy = 0.5 * img.height;
    for (std::uint32_t y = 0; y < img.height; ++y) {
        const double dy = y + 0.5 - cy;
        // This row's pixels outside the circle: x + 0.5 < cx − half or > cx + half.
        const double half = dy * dy <= r * r ? std::sqrt(r * r - dy * dy) : -1.0;
        for (std::uint32_t x = 0; x < img.width; ++x) {
            const double dx = x + 0.5 - cx;
            if (half >= 0.0 && std::abs(dx) <= half) continue;
            const std::size_t i = std::size_t(y) * img.width + x;
            if (img.rgba8.size() == px * 4) std::fill_n(img.rgba8.begin() + std::ptrdiff_t(4 * i), 4, std::uint8_t(0));
            if (img.rgba_half.size() == px * 4) std::fill_n(img.rgba_half.begin() + std::ptrdiff_t(4 * i), 4, std::uint16_t(0));
            if (img.depth.size() == px) img.depth[i] = std::numeric_limits<float>::infinity();
            if (img.id.size() == px) img.id[i] = 0;
            if (img.normal_half.size() == px * 4) std::fill_n(img.normal_half.begin() + std::ptrdiff_t(4 * i), 4, std::uint16_t(0));
            if (img.motion.size() == px * 2) img.motion[2 * i] = img.motion[2 * i + 1] = 0.0f;
        }
    }
}

DerivedChannels derive_channels(const RenderedImage& img, const std::vector<int>& tree_species, const CameraModel& camera) {
    DerivedChannels ch;
    const std::size_t px = std::size_t(img.width) * img.height;
    if (!img.has_aux || img.id.size() != px) return ch;
    ch.id.resize(px);
    ch.cls.resize(px);
    ch.species.resize(px);
    for (std::size_t i = 0; i < px; ++i) {
        const std::uint32_t raw = img.id[i], tree = raw & kIdTreeMask;
        ch.id[i] = tree;
        ch.cls[i] = static_cast<std::uint32_t>(semantic_class(raw, img.depth[i]));
        ch.species[i] = tree && tree <= tree_species.size() ? static_cast<std::uint32_t>(tree_species[tree - 1]) + 1u : 0u;
    }
    if (img.normal_half.size() == px * 4) {
        ch.normal.resize(px * 3);
        for (std::size_t i = 0; i < px; ++i) {
            const glm::dvec3 n(glm::unpackHalf1x16(img.normal_half[4 * i]), glm::unpackHalf1x16(img.normal_half[4 * i + 1]),
                               glm::unpackHalf1x16(img.normal_half[4 * i + 2]));
            glm::dvec3 c = camera.R * n;
            const double len = glm::length(c);
            if (len > 1e-6) c /= len;
            for (int k = 0; k < 3; ++k) ch.normal[3 * i + std::size_t(k)] = glm::packHalf1x16(static_cast<float>(c[k]));
        }
    }
    return ch;
}

std::vector<TreeInView> trees_in_view(const std::vector<std::uint32_t>& id, std::uint32_t width, std::uint32_t height, std::size_t trees) {
    std::vector<TreeInView> out(trees);
    for (auto& t : out) t.box = {width, height, 0, 0};
    for (std::uint32_t y = 0; y < height; ++y)
        for (std::uint32_t x = 0; x < width; ++x) {
            const std::uint32_t tree = id[std::size_t(y) * width + x];
            if (!tree || tree > trees) continue;
            TreeInView& t = out[tree - 1];
            ++t.pixels;
            t.box = {std::min(t.box[0], x), std::min(t.box[1], y), std::max(t.box[2], x), std::max(t.box[3], y)};
        }
    for (auto& t : out)
        if (!t.pixels) t.box = {0, 0, 0, 0};
    return out;
}

std::vector<model::TreeDimensions> measure_forest(const scene::Forest& forest, const model::ElementSet& elements,
                                                  const model::SpeciesLibrary& species, float cloud_radius) {
    std::vector<model::TreeDimensions> out(forest.placements.size());
    const auto n = static_cast<std::int64_t>(forest.placements.size());
#pragma omp parallel for schedule(dynamic, 2)
    for (std::int64_t i = 0; i < n; ++i) {
        const auto t = std::size_t(i);
        const model::Tree& tree = forest.tree_at(t);
        const model::RestPose* rest = forest.rest_at(t);
        const float unit_leaf_area = species.species()[std::size_t(forest.placements[t].species)].unit_leaf_area;
        out[t] = model::measure_tree(elements, tree, rest, forest.placements[t].scale * tree.trunk_radius_m, cloud_radius, unit_leaf_area);
    }
    return out;
}

std::vector<Box3> tree_boxes(const model::FrameInstances& frame, const model::ElementSet& elements, float cloud_radius) {
    std::vector<Box3> out(frame.trees(),
                          Box3{glm::vec3(std::numeric_limits<float>::max()), glm::vec3(std::numeric_limits<float>::lowest())});
    const auto& inst = frame.instances();
    const auto& ranges = frame.ranges();
    for (std::size_t e = 0; e < ranges.size(); ++e) {
        const model::Element& el = elements[e];
        for (std::uint32_t r = ranges[e].first; r < ranges[e].first + ranges[e].count; ++r) {
            const model::InstanceData& d = inst[r];
            const std::uint32_t tree = d.tree();
            if (!tree || tree > out.size()) continue;
            Box3& b = out[tree - 1];
            for (int c = 0; c < 8; ++c) {
                const glm::vec4 p((c & 1) ? el.bounds_max.x : el.bounds_min.x, ((c & 2) ? el.bounds_max.y : el.bounds_min.y) * d.stretch,
                                  (c & 4) ? el.bounds_max.z : el.bounds_min.z, 1.0f);
                const glm::vec3 w(glm::dot(d.rows[0], p), glm::dot(d.rows[1], p), glm::dot(d.rows[2], p));
                b.min = glm::min(b.min, w);
                b.max = glm::max(b.max, w);
            }
        }
    }
    for (const auto& c : frame.foliage()) {
        const std::uint32_t tree = c.tree_species & model::kTreeIndexMask;
        if (!tree || tree > out.size()) continue;
        const glm::vec3 centre(c.centre_radius);
        const float r = c.centre_radius.w * cloud_radius;
        out[tree - 1].min = glm::min(out[tree - 1].min, centre - r);
        out[tree - 1].max = glm::max(out[tree - 1].max, centre + r);
    }
    // Trees drawn whole (not posed): their crown's sphere down to the trunk base.
    const auto& td = frame.tree_data();
    for (std::size_t t = 0; t < out.size() && t < td.size(); ++t) {
        if (out[t].min.x <= out[t].max.x || td[t].lod.x < 1.0f) continue;
        model::extend_by_crown(td[t], out[t].min, out[t].max);  // the box is empty here
    }
    for (auto& b : out)
        if (b.min.x > b.max.x) b = Box3{};
    return out;
}

nlohmann::json tree_truth(const scene::Forest& forest, std::size_t t, const model::SpeciesLibrary& species, const model::TreeDimensions* d,
                          const glm::vec3& position) {
    const auto& p = forest.placements[t];
    nlohmann::json tree{{"id", t + 1},
                        {"species", species.species()[std::size_t(p.species)].name},
                        {"species_index", p.species + 1},
                        {"position", {position.x, position.y, position.z}},
                        {"suppressed", p.suppressed}};
    if (d) {
        tree["height_m"] = d->height_m;
        tree["crown_base_m"] = d->crown_base_m;
        tree["crown_width_m"] = d->crown_width_m;
        tree["dbh_m"] = d->dbh_m;
        tree["leaf_area_m2"] = d->leaf_area_m2;
    }
    return tree;
}

json view_metadata(const ViewContext& v, const std::vector<TreeInView>& in_view) {
    const scene::SceneSpec& spec = *v.spec;
    const scene::SceneSpec::Camera& cam = spec.cameras[v.view];
    json j;
    j["frame"] = v.frame;
    j["view"] = v.view;
    j["time"] = v.time;
    j["image"] = {{"width", v.camera.width}, {"height", v.camera.height}};
    const glm::dmat4 inv = glm::inverse(v.camera.view);
    j["camera"] = {
        {"position", vec(glm::dvec3(inv[3]))},
        {"fov_deg", cam.fov_deg},
        {"near", cam.near_m},
        {"far", cam.far_m},
        {"opencv",
         {{"K", row_major(v.camera.K)},
          {"R", row_major(v.camera.R)},
          {"t", vec(v.camera.t)},
          {"convention", "x right, y down, z forward; pixel (0,0) the centre of the top-left pixel; u,v = K (R X + t)"}}},
        {"opengl",
         {{"view", row_major(v.camera.view)},
          {"projection", row_major(v.camera.projection)},
          {"convention", "camera looks along -z, y up; clip depth in [-1, 1]; matrices row-major"}}},
    };
    // Beyond the pinhole (whose metadata stays as it was): the model, and what it takes.
    if (v.camera.kind == scene::Projection::Fisheye) {
        json& c = j["camera"];
        c["projection"] = "fisheye";
        c["opencv"]["model"] = "fisheye";
        c["opencv"]["D"] = {0.0, 0.0, 0.0, 0.0};
        c["opencv"]["convention"] =
            "OpenCV's fisheye model (equidistant, k1..k4 = D = 0): x right, y down, z forward; (x, y, z) = R X + t, theta = atan2(sqrt(x^2 "
            "+ "
            "y^2), z), u,v = K (theta x / sqrt(x^2 + y^2), theta y / sqrt(x^2 + y^2), 1); pixel (0,0) the centre of the top-left pixel; "
            "outside the image circle (radius K[0][0] fov/2) nothing is seen";
        c["opengl"]["projection"] = nullptr;
        c["opengl"]["convention"] = "camera looks along -z, y up; matrices row-major; the fisheye mapping is not a matrix (see opencv)";
    } else if (v.camera.kind == scene::Projection::Orthographic) {
        json& c = j["camera"];
        c["projection"] = "orthographic";
        c.erase("fov_deg");
        c["ortho_height_m"] = cam.ortho_height_m;
        c["opencv"]["model"] = "orthographic";
        c["opencv"]["convention"] =
            "x right, y down, z forward; u,v = K (x, y, 1) with (x, y, z) = R X + t, K's focal lengths in pixels per metre; pixel (0,0) "
            "the "
            "centre of the top-left pixel";
    }
    j["light"] = {{"sun_direction", vec(spec.light.sun_direction)},
                  {"sun_intensity", spec.light.sun_intensity},
                  {"sun_colour", vec(spec.light.sun_colour)},
                  {"ambient", spec.light.ambient},
                  {"sky", std::string(scene::name_of(spec.light.sky))},
                  {"sky_colour", vec(spec.light.sky_colour)},
                  {"haze_per_metre", spec.light.haze}};
    j["level_of_detail"] = {{"preset", spec.ground_truth ? "ground_truth" : "default"},
                            {"foliage", v.foliage},
                            {"coarse_px", v.lod.coarse_px},
                            {"cull_px", v.lod.cull_px},
                            {"frustum_cull", v.lod.frustum},
                            {"tree_px", v.lod.tree_px},
                            {"tree_band", v.lod.tree_band},
                            {"tessellation_lod_distance_m", v.lod.lod_distance}};
    json species = json::array();
    for (const auto& rules : v.species->species()) species.push_back(rules.name);
    j["species"] = species;
    j["classes"] = kSemanticNames;
    json trees = json::array();
    const scene::Forest& f = *v.forest;
    for (std::size_t t = 0; t < f.placements.size(); ++t) {
        json tree = tree_truth(f, t, *v.species, v.dimensions && t < v.dimensions->size() ? &(*v.dimensions)[t] : nullptr,
                               f.placements[t].position);
        if (v.boxes && t < v.boxes->size()) tree["box3d"] = {{"min", vec((*v.boxes)[t].min)}, {"max", vec((*v.boxes)[t].max)}};
        const TreeInView& iv = in_view[t];
        tree["pixels"] = iv.pixels;
        if (v.coverage && t + 1 < v.coverage->size()) {
            // Drawn here, seen or hidden: what of it the others hide.
            const std::uint64_t all = std::max<std::uint64_t>((*v.coverage)[t + 1], iv.pixels);
            tree["unoccluded_pixels"] = all;
            tree["occluded_fraction"] = all ? json(1.0 - double(iv.pixels) / double(all)) : json(nullptr);
        }
        tree["box2d"] = iv.pixels ? json{iv.box[0], iv.box[1], iv.box[2], iv.box[3]} : json(nullptr);
        double depth = 0.0;
        const glm::dvec2 base = v.camera.project(glm::dvec3(f.placements[t].position), &depth);
        tree["base_pixel"] = depth > 0.0 ? json{base.x, base.y} : json(nullptr);
        trees.push_back(std::move(tree));
    }
    j["trees"] = std::move(trees);
    if (v.coverage) j["coverage_overflow_pixels"] = v.coverage_overflow;
    return j;
}

json coco_annotations(const ViewContext& v, const DerivedChannels& ch, const std::vector<TreeInView>& in_view) {
    const std::uint32_t w = v.camera.width, h = v.camera.height;
    // The view's colour member as the bundle names it (image::bundle_view): KEY.png, KEY the
    // six-digit frame · views + view. A batch shard prefixes it with the frame's key.
    char file_name[32];
    std::snprintf(file_name, sizeof file_name, "%06u.png", v.frame * static_cast<std::uint32_t>(v.spec->cameras.size()) + v.view);
    json images = json::array({{{"id", 1}, {"width", w}, {"height", h}, {"file_name", file_name}}});
    json categories = json::array();
    for (std::size_t s = 0; s < v.species->species().size(); ++s)
        categories.push_back({{"id", s + 1}, {"name", v.species->species()[s].name}, {"supercategory", "tree"}});
    json annotations = json::array();
    std::vector<std::uint32_t> counts;
    for (std::size_t t = 0; t < in_view.size(); ++t) {
        const TreeInView& iv = in_view[t];
        if (!iv.pixels) continue;
        // Uncompressed RLE: run lengths down the columns, starting with a run of zeros.
        counts.clear();
        const auto tree = static_cast<std::uint32_t>(t + 1);
        bool inside = false;
        std::uint32_t run = 0;
        for (std::uint32_t x = 0; x < w; ++x)
            for (std::uint32_t y = 0; y < h; ++y) {
                const bool in = ch.id[std::size_t(y) * w + x] == tree;
                if (in != inside) {
                    counts.push_back(run);
                    run = 0;
                    inside = in;
                }
                ++run;
            }
        counts.push_back(run);
        const auto& box = iv.box;
        annotations.push_back({{"id", annotations.size() + 1},
                               {"image_id", 1},
                               {"category_id", v.forest->placements[t].species + 1},
                               {"tree_id", tree},
                               {"iscrowd", 0},
                               {"area", iv.pixels},
                               {"bbox", {box[0], box[1], box[2] - box[0] + 1, box[3] - box[1] + 1}},
                               {"segmentation", {{"size", {h, w}}, {"counts", counts}}}});
    }
    return {{"images", images}, {"categories", categories}, {"annotations", annotations}};
}

}  // namespace sylva::frame
