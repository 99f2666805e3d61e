#pragma once
// From a SceneSpec to a grown forest and a camera: planting, growing every tree, framing.
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "sylva/model/animation.h"
#include "sylva/model/far_trees.h"
#include "sylva/model/forest.h"
#include "sylva/model/frame_instances.h"
#include "sylva/model/growth.h"
#include "sylva/model/rule_set.h"
#include "sylva/model/undergrowth.h"
#include "sylva/scene/camera.h"
#include "sylva/scene/scene.h"

namespace sylva::scene {

// A planted, grown forest. Up to model::kUniqueTreeLimit trees every tree grows from its
// own seed (trees[i] stands at placements[i]); a larger forest grows its species'
// representatives only (model::kRepresentativesPerSpecies each, far_trees.h) and every
// tree is one of them, scaled to its own height and turned to its own yaw (prototype[i]).
struct Forest {
    std::shared_ptr<const model::Terrain> terrain;     // the land (never null: flat without a terrain)
    std::shared_ptr<const model::CanopyCover> canopy;  // the crowns' cover over the ground (the undergrowth)
    std::vector<model::TreePlacement> placements;
    std::vector<model::Tree> trees;
    std::vector<model::RestPose> rest;          // one per tree in `trees`
    std::vector<std::uint32_t> prototype;       // per placement: its tree in `trees` (empty: the same index)
    std::vector<std::uint32_t> representative;  // per placement: the representative its impostor wears
    std::vector<model::TreeData> rest_trees;    // per placement: crown and trunk base at rest, in the world
    std::size_t elements = 0;                   // element instances of all trees together (drawn by their elements)
    std::size_t joints = 0;
    const model::Tree& tree_at(std::size_t placement) const { return trees[prototype.empty() ? placement : prototype[placement]]; }
    const model::RestPose* rest_at(std::size_t placement) const {
        const std::size_t i = prototype.empty() ? placement : prototype[placement];
        return i < rest.size() ? &rest[i] : nullptr;
    }
};

// The pose input of a forest at the scene's time and wind (every tree; see
// model::PoseInput::partial for posing some).
model::PoseInput pose_input(const Forest& forest, const SceneSpec& spec);

// The heights a species' canopy trees are drawn from when the scene does not say: the
// middle 90 % of its reference range.
model::Range default_height_range(const model::RuleSet& rules);

// The stand as planted, for a user to audit the randomisation.
struct Stand {
    float area_ha = 0.0f;
    float stems_per_ha = 0.0f;
    struct Species {
        std::string name;
        std::uint32_t trees = 0;
        std::uint32_t suppressed = 0;
        float min_height_m = 0.0f;
        float max_height_m = 0.0f;
        double leaf_area_m2 = 0.0;  // one-sided, of its trees' clouds (model::tree_leaf_area_m2)
    };
    std::vector<Species> species;  // in the order of the scene's species list
    double leaf_area_m2 = 0.0;     // of every tree
    double leaf_area_index = 0.0;  // leaf_area_m2 over the planting rectangle's area
};
Stand describe_stand(const SceneSpec& spec, const Forest& forest, const model::SpeciesLibrary& species);

// The scene's land: its height map, its procedural relief over the forest's area and a
// margin (terrain.extent_m), or flat.
std::shared_ptr<const model::Terrain> build_terrain(const SceneSpec& spec);

// Refuses unknown species (field /forest/species/i/name) and areas too small for the trees
// (field /forest/trees) with SceneError.
Forest build_forest(const SceneSpec& spec, const model::ElementSet& elements, const model::SpeciesLibrary& species);

struct CameraMatrices {
    glm::mat4 view{1.0f};
    glm::mat4 proj{1.0f};  // Vulkan clip space: y down, depth 0..1; identity for a fisheye (lens: the mapping)
    Lens lens;             // the projection and what it needs (camera.h)
    glm::vec3 position{0.0f};
    glm::vec3 target{0.0f};
};

// The scene's camera, or the automatic framing of the given world bounds: looking at the
// bounds' centre (at 40 % of their height) from the south-west, 15° above the horizon, far
// enough that the footprint's half diagonal fits the horizontal field of view and 3/4 of
// the height fits the vertical one, plus 30 % of the half diagonal (a fisheye or an
// orthographic camera is framed where a perspective one of 45° would be).
// With camera.above_ground, a given position's and target's heights are over the terrain
// under each; a framed camera stays at least 2 m above the ground.
CameraMatrices resolve_camera(const SceneSpec& spec, const glm::vec3& bounds_min, const glm::vec3& bounds_max,
                              const model::Terrain& terrain = model::Terrain());

}  // namespace sylva::scene
