#pragma once
// Planting a forest: N non-overlapping trees in a rectangle, each with its own seed,
// species, yaw and scale drawn from the scene seed.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "sylva/model/growth.h"
#include "sylva/model/terrain.h"

namespace sylva::model {

inline constexpr std::uint32_t kMaxTreesPerForest = 100000;

struct SpeciesShare {
    int species = 0;               // index into the SpeciesLibrary
    float weight = 1.0f;           // relative share, > 0
    Range height_m{20.0f, 25.0f};  // heights of its canopy trees, metres
    // Where on the terrain it grows: trunk bases between these heights (metres). A tree
    // stands where it is drawn and takes a species whose band holds its base, by weight;
    // where no band does, the species of the nearest band.
    Range elevation_m{-1e9f, 1e9f};
};

struct ForestSpec {
    std::uint64_t seed = 1;
    std::uint32_t trees = 1;
    float width_m = 40.0f;       // area along x, centred on the origin
    float depth_m = 40.0f;       // area along z
    float min_spacing_m = 3.0f;  // smallest trunk-to-trunk distance
    std::vector<SpeciesShare> species;
    // Natural variation: the share of trees planted beside another (0: uniform, 1: every
    // tree in a cluster), and the share of suppressed trees, shorter (35–65 % of their
    // species' height) and allowed under the canopy at half the spacing.
    float clustering = 0.0f;
    float suppressed = 0.0f;
    // The land (null or flat: level ground at y 0). Trees stand on it, none where it is
    // steeper than max_slope_deg, and fewer the steeper it is: a candidate at slope s is kept
    // with probability 1 − (s / max_slope_deg)².
    const Terrain* terrain = nullptr;
    float max_slope_deg = 35.0f;
};

struct TreePlacement {
    glm::vec3 position{0.0f};  // trunk base, metres (y: the terrain's height there)
    float yaw = 0.0f;          // radians about +Y
    float height_m = 20.0f;    // the height drawn for it; the tree is scaled to it when grown
    float scale = 1.0f;        // tree-space units to metres ÷ trunk radius (set by size_tree)
    bool suppressed = false;   // an understorey tree
    int species = 0;
    std::uint64_t seed = 0;  // the tree's own growth seed
};

// Poisson-disk planting: generates a maximal set of points at least min_spacing apart
// (Bridson), then draws `trees` of them. Throws ModelError when the area cannot hold that
// many trees at that spacing, naming the numbers. Order is stable for a given spec.
std::vector<TreePlacement> plant_forest(const ForestSpec& spec);

// Sets placement.scale so the grown tree stands placement.height_m tall.
void size_tree(TreePlacement& placement, const Tree& tree);

// M = translate(position) · rotateY(yaw) · scale(scale × trunk radius): tree space to world.
glm::mat4 model_transform(const TreePlacement& placement, const Tree& tree);

}  // namespace sylva::model
