// From a SceneSpec to a planted, grown forest with rest poses, and the camera framing it
// (see forest_builder.h).
#include "sylva/scene/forest_builder.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include <glm/gtc/matrix_transform.hpp>

#include "sylva/model/error.h"
#include "sylva/model/frame_instances.h"
#include "sylva/model/tree_measure.h"

namespace sylva::scene {

model::PoseInput pose_input(const Forest& forest, const SceneSpec& spec) {
    model::PoseInput input{forest.trees, forest.placements, forest.rest, {}, spec.time};
    input.wind.direction = spec.wind.direction;
    input.wind.strength = spec.wind.strength;
    input.wind.gustiness = spec.wind.gustiness;
    input.wind.turbulence = spec.wind.turbulence;
    input.prototype = forest.prototype;
    input.rest_trees = forest.rest_trees;
    input.representative = forest.representative;
    return input;
}

namespace {
// On a slope the trunk base (its centre on the surface) sinks by its radius times the
// slope's tangent, so that its downhill side meets the ground too.
void sink_trunk(model::TreePlacement& p, const model::Tree& tree, const model::Terrain& terrain) {
    if (terrain.flat()) return;
    const glm::vec3 n = terrain.normal(p.position.x, p.position.z);
    const float tangent = std::sqrt(std::max(0.0f, 1.0f - n.y * n.y)) / std::max(n.y, 0.05f);
    p.position.y -= p.scale * tree.trunk_radius_m * tangent;
}
}  // namespace

model::Range default_height_range(const model::RuleSet& rules) {
    // The middle 90 % of the reference range: rest pose and gravity may lower a tree by a
    // little, and it must still measure within the range.
    const model::Range r = rules.reference.height_m;
    const float margin = 0.05f * (r.max - r.min);
    return {r.min + margin, r.max - margin};
}

std::shared_ptr<const model::Terrain> build_terrain(const SceneSpec& spec) {
    if (spec.terrain.map) return spec.terrain.map;
    if (spec.terrain.level()) return std::make_shared<const model::Terrain>();
    const float side = std::max(spec.forest.width_m, spec.forest.depth_m);
    const float extent = spec.terrain.extent_m > 0.0f ? spec.terrain.extent_m : side + 2.0f * std::max(100.0f, 0.5f * side);
    model::ReliefSpec r;
    r.seed = spec.terrain.seed;
    r.relief_m = spec.terrain.relief_m;
    r.scale_m = spec.terrain.scale_m;
    r.roughness = spec.terrain.roughness;
    return std::make_shared<const model::Terrain>(model::procedural_terrain(r, extent));
}

Forest build_forest(const SceneSpec& spec, const model::ElementSet& elements, const model::SpeciesLibrary& species) {
    model::ForestSpec fs;
    fs.seed = spec.seed;
    fs.trees = spec.forest.trees;
    fs.width_m = spec.forest.width_m;
    fs.depth_m = spec.forest.depth_m;
    fs.min_spacing_m = spec.forest.spacing_m;
    for (std::size_t i = 0; i < spec.forest.species.size(); ++i) {
        const int s = species.find(spec.forest.species[i].name);
        if (s < 0) {
            std::string list;
            for (const auto& n : species.names()) list += (list.empty() ? "" : ", ") + n;
            throw SceneError("/forest/species/" + std::to_string(i) + "/name",
                             "unknown species '" + spec.forest.species[i].name + "' (known: " + list + ")");
        }
        const auto& share = spec.forest.species[i];
        const auto& rules = species.species()[static_cast<std::size_t>(s)];
        model::SpeciesShare out{s, share.weight, default_height_range(rules), {share.elevation_min, share.elevation_max}};
        if (share.size_by == SpeciesShare::SizeBy::Height) {
            out.height_m = {share.size_min, share.size_max};
        } else if (share.size_by == SpeciesShare::SizeBy::Age) {
            out.height_m = {rules.growth.height_at(share.size_min), rules.growth.height_at(share.size_max)};
            if (!(out.height_m.min >= 1.0f))
                throw SceneError("/forest/species/" + std::to_string(i) + "/age",
                                 rules.name + " is under 1 m tall at " + std::to_string(share.size_min) + " years; ask for an older stand");
        }
        fs.species.push_back(out);
    }
    fs.clustering = spec.forest.clustering;
    fs.suppressed = spec.forest.suppressed;
    Forest f;
    f.terrain = build_terrain(spec);
    fs.terrain = f.terrain.get();
    fs.max_slope_deg = spec.terrain.max_slope_deg;
    try {
        f.placements = model::plant_forest(fs);
    } catch (const model::ModelError& e) {
        throw SceneError("/forest/trees", e.what());
    }
    const std::size_t n = f.placements.size();
    f.representative.resize(n);
    for (std::size_t i = 0; i < n; ++i) f.representative[i] = model::representative_of(f.placements[i].seed);
    // Growth is per tree and pure: in parallel (the first error is the one reported).
    std::exception_ptr error;
    auto grow_all = [&](std::size_t count, auto&& grow) {
        const auto c = static_cast<std::int64_t>(count);
#pragma omp parallel for schedule(dynamic, 1)
        for (std::int64_t i = 0; i < c; ++i) {
            try {
                grow(std::size_t(i));
            } catch (...) {
#pragma omp critical(sylva_forest_error)
                if (!error) error = std::current_exception();
            }
        }
        if (error) std::rethrow_exception(error);
    };
    if (n <= model::kUniqueTreeLimit) {
        f.trees.resize(n);
        f.rest.resize(n);
        grow_all(n, [&](std::size_t i) {
            auto& p = f.placements[i];
            const auto& rules = species.species()[static_cast<std::size_t>(p.species)];
            f.trees[i] = model::grow_tree(elements, rules, p.species, p.seed);
            model::size_tree(p, f.trees[i]);
            sink_trunk(p, f.trees[i], *f.terrain);
            f.rest[i] = model::make_rest_pose(elements, rules, f.trees[i]);
            if (rules.leaf_off(spec.forest.season)) model::shed_foliage(f.trees[i]);
        });
        for (std::size_t i = 0; i < n; ++i) {
            f.elements += f.trees[i].instances.size();
            f.joints += f.rest[i].rotations.size();
        }
        // Crowns at rest: the forest posed once in still air.
        model::FrameInstances rest;
        rest.pose(elements, {f.trees, f.placements, f.rest, {}, 0.0f});
        f.rest_trees = rest.tree_data();
        f.canopy = std::make_shared<const model::CanopyCover>(f.rest_trees);
        return f;
    }
    // A large forest: the representatives of its species, each tree one of them.
    std::vector<int> present;
    for (const auto& p : f.placements)
        if (std::find(present.begin(), present.end(), p.species) == present.end()) present.push_back(p.species);
    std::sort(present.begin(), present.end());
    const std::uint32_t reps = model::kRepresentativesPerSpecies;
    f.trees.resize(present.size() * reps);
    f.rest.resize(f.trees.size());
    grow_all(f.trees.size(), [&](std::size_t i) {
        const int s = present[i / reps];
        auto r = model::grow_representative(elements, species.species()[static_cast<std::size_t>(s)], s,
                                            static_cast<std::uint32_t>(i % reps), spec.forest.season);
        f.trees[i] = std::move(r.tree);
        f.rest[i] = std::move(r.rest);
    });
    // Each representative's crown posed alone at the origin, placement scale 1.
    std::vector<model::TreeData> local(f.trees.size());
    {
        std::vector<model::TreePlacement> origin(f.trees.size());
        model::FrameInstances rest;
        rest.pose(elements, {f.trees, origin, f.rest, {}, 0.0f});
        local = rest.tree_data();
    }
    f.prototype.resize(n);
    f.rest_trees.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        auto& p = f.placements[i];
        const auto slot = static_cast<std::uint32_t>(std::lower_bound(present.begin(), present.end(), p.species) - present.begin());
        const std::uint32_t proto = slot * reps + f.representative[i];
        f.prototype[i] = proto;
        model::size_tree(p, f.trees[proto]);
        sink_trunk(p, f.trees[proto], *f.terrain);
        f.rest_trees[i] = model::place_tree_data(local[proto], p, f.trees[proto]);
        f.elements += f.trees[proto].instances.size();
        f.joints += f.rest[proto].rotations.size();
    }
    f.canopy = std::make_shared<const model::CanopyCover>(f.rest_trees);
    return f;
}

Stand describe_stand(const SceneSpec& spec, const Forest& forest, const model::SpeciesLibrary& species) {
    Stand st;
    st.area_ha = spec.forest.width_m * spec.forest.depth_m / 10000.0f;
    st.stems_per_ha = st.area_ha > 0.0f ? static_cast<float>(forest.placements.size()) / st.area_ha : 0.0f;
    for (const auto& share : spec.forest.species) {
        Stand::Species s;
        s.name = share.name;
        const int index = species.find(share.name);
        bool first = true;
        for (const auto& p : forest.placements) {
            if (p.species != index) continue;
            ++s.trees;
            s.suppressed += p.suppressed ? 1u : 0u;
            s.min_height_m = first ? p.height_m : std::min(s.min_height_m, p.height_m);
            s.max_height_m = first ? p.height_m : std::max(s.max_height_m, p.height_m);
            first = false;
        }
        st.species.push_back(s);
    }
    for (std::size_t t = 0; t < forest.placements.size(); ++t) {
        const auto& p = forest.placements[t];
        const model::Tree& tree = forest.tree_at(t);
        const double a = model::tree_leaf_area_m2(tree, p.scale * tree.trunk_radius_m,
                                                  species.species()[static_cast<std::size_t>(p.species)].unit_leaf_area);
        st.leaf_area_m2 += a;
        for (std::size_t k = 0; k < spec.forest.species.size(); ++k)
            if (species.find(spec.forest.species[k].name) == p.species) st.species[k].leaf_area_m2 += a;
    }
    const double ground_m2 = double(spec.forest.width_m) * double(spec.forest.depth_m);
    st.leaf_area_index = ground_m2 > 0.0 ? st.leaf_area_m2 / ground_m2 : 0.0;
    return st;
}

CameraMatrices resolve_camera(const SceneSpec& spec, const glm::vec3& lo, const glm::vec3& hi, const model::Terrain& terrain) {
    CameraMatrices c;
    const float aspect = static_cast<float>(spec.image.width) / static_cast<float>(spec.image.height);
    // A fisheye or orthographic camera without position and target stands where the
    // default perspective camera (45°) would.
    const float fov = glm::radians(spec.camera.projection == Projection::Perspective ? spec.camera.fov_deg : 45.0f);
    if (spec.camera.automatic) {
        const glm::vec3 centre = 0.5f * (lo + hi);
        const glm::vec3 target(centre.x, lo.y + 0.4f * (hi.y - lo.y), centre.z);
        // Fit the footprint's half diagonal into the horizontal field of view and the
        // height into the vertical one.
        const float footprint = std::max(1.0f, 0.5f * glm::length(glm::vec2(hi.x - lo.x, hi.z - lo.z)));
        const float hfov = 2.0f * std::atan(std::tan(0.5f * fov) * aspect);
        const float dist = std::max(footprint / std::tan(0.5f * hfov), 0.75f * (hi.y - lo.y) / std::tan(0.5f * fov));
        const float elevation = glm::radians(15.0f);
        const glm::vec3 dir =
            glm::normalize(glm::vec3(-std::cos(elevation) * 0.70710678f, std::sin(elevation), -std::cos(elevation) * 0.70710678f));
        c.target = target;
        c.position = target + dir * (dist + footprint * 0.3f);
        c.position.y = std::max(c.position.y, terrain.height(c.position.x, c.position.z) + 2.0f);
    } else {
        c.position = spec.camera.position;
        c.target = spec.camera.target;
        if (spec.camera.above_ground) {
            c.position.y += terrain.height(c.position.x, c.position.z);
            c.target.y += terrain.height(c.target.x, c.target.z);
        }
    }
    c.view = glm::lookAt(c.position, c.target, glm::normalize(spec.camera.up));
    c.lens = lens_of(spec.camera, spec.image.width, spec.image.height);
    c.proj = projection_matrix(c.lens);
    return c;
}

}  // namespace sylva::scene
