// Planting: N non-overlapping trees in the area, each with its seed, species, yaw and scale
// drawn from the scene seed (see forest.h).
#include "sylva/model/forest.h"

#include <cmath>
#include <sstream>
#include <unordered_map>

#include <glm/gtc/matrix_transform.hpp>

#include "sylva/model/error.h"
#include "sylva/model/prng.h"

namespace sylva::model {

std::vector<TreePlacement> plant_forest(const ForestSpec& spec) {
    auto bad = [](const std::string& what) { throw ModelError("forest: " + what); };
    if (spec.trees == 0 || spec.trees > kMaxTreesPerForest)
        bad("tree count must be in [1, " + std::to_string(kMaxTreesPerForest) + "], got " +
            std::to_string(spec.trees));
    if (!(spec.width_m > 0.0f) || !(spec.depth_m > 0.0f) || !std::isfinite(spec.width_m) ||
        !std::isfinite(spec.depth_m))
        bad("area must be positive and finite");
    if (!(spec.min_spacing_m > 0.0f)) bad("min spacing must be positive");
    if (spec.species.empty()) bad("no species to plant");
    float total_weight = 0.0f;
    for (const auto& s : spec.species) {
        if (!(s.weight > 0.0f)) bad("species weights must be positive");
        total_weight += s.weight;
    }
    if (!(spec.scale_min > 0.0f) || spec.scale_min > spec.scale_max) bad("bad scale range");

    // Random sequential planting on a hashed grid (cell = spacing / sqrt 2, so a cell holds
    // at most one trunk): uniform over the whole area, never two trunks closer than the
    // spacing, and it stops as soon as the requested count stands.
    const float r = spec.min_spacing_m;
    const float cell = r / std::sqrt(2.0f);
    const auto key = [](long x, long z) {
        return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) |
               static_cast<std::uint32_t>(z);
    };
    std::unordered_map<std::uint64_t, std::uint32_t> grid;
    std::vector<glm::vec2> points;
    points.reserve(spec.trees);
    Pcg32 rng(derive_seed(spec.seed, 0x706c616e74), 0x706c);  // "plant"
    const std::uint64_t max_attempts = 200ull * spec.trees + 20000ull;
    for (std::uint64_t attempt = 0; attempt < max_attempts && points.size() < spec.trees; ++attempt) {
        const glm::vec2 p(rng.uniform(-0.5f, 0.5f) * spec.width_m,
                          rng.uniform(-0.5f, 0.5f) * spec.depth_m);
        const long cx = std::lround(std::floor(p.x / cell));
        const long cz = std::lround(std::floor(p.y / cell));
        bool free = true;
        for (long dx = -2; dx <= 2 && free; ++dx)
            for (long dz = -2; dz <= 2 && free; ++dz) {
                const auto it = grid.find(key(cx + dx, cz + dz));
                if (it != grid.end() && glm::length(points[it->second] - p) < r) free = false;
            }
        if (!free) continue;
        grid.emplace(key(cx, cz), static_cast<std::uint32_t>(points.size()));
        points.push_back(p);
    }
    if (points.size() < spec.trees) {
        std::ostringstream m;
        m << "cannot plant " << spec.trees << " trees at least " << r << " m apart in "
          << spec.width_m << " x " << spec.depth_m << " m (room for about " << points.size()
          << "); enlarge the area or lower the spacing";
        bad(m.str());
    }

    std::vector<TreePlacement> out;
    out.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        // Each tree's own stream: its species, yaw and scale do not depend on the others.
        Pcg32 t(derive_seed(spec.seed, 0x74726565ull + i), 0x7472);
        TreePlacement pl;
        pl.position = {points[i].x, 0.0f, points[i].y};
        const float u = t.uniform01() * total_weight;
        float acc = 0.0f;
        pl.species = spec.species.back().species;
        for (const auto& s : spec.species) {
            acc += s.weight;
            if (u < acc) {
                pl.species = s.species;
                break;
            }
        }
        pl.yaw = t.uniform(0.0f, 6.283185307179586f);
        pl.scale = t.uniform(spec.scale_min, spec.scale_max);
        pl.seed = derive_seed(spec.seed, 0x5eedull + i);
        out.push_back(pl);
    }
    return out;
}

glm::mat4 model_transform(const TreePlacement& placement, const Tree& tree) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), placement.position);
    m = glm::rotate(m, placement.yaw, glm::vec3(0.0f, 1.0f, 0.0f));
    return glm::scale(m, glm::vec3(placement.scale * tree.trunk_radius_m));
}

}  // namespace sylva::model
