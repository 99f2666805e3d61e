// Planting: N non-overlapping trees in the area, each with its seed, species, yaw and scale
// drawn from the scene seed (see forest.h).
#include "sylva/model/forest.h"

#include <algorithm>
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
        bad("tree count must be in [1, " + std::to_string(kMaxTreesPerForest) + "], got " + std::to_string(spec.trees));
    if (!(spec.width_m > 0.0f) || !(spec.depth_m > 0.0f) || !std::isfinite(spec.width_m) || !std::isfinite(spec.depth_m))
        bad("area must be positive and finite");
    if (!(spec.min_spacing_m > 0.0f)) bad("min spacing must be positive");
    if (spec.species.empty()) bad("no species to plant");
    float total_weight = 0.0f;
    for (const auto& s : spec.species) {
        if (!(s.weight > 0.0f)) bad("species weights must be positive");
        total_weight += s.weight;
    }
    for (const auto& s : spec.species)
        if (!(s.height_m.min > 0.0f) || s.height_m.min > s.height_m.max) bad("species heights must be a range of positive metres");
    if (!(spec.clustering >= 0.0f && spec.clustering <= 1.0f)) bad("clustering must be in [0, 1]");
    if (!(spec.suppressed >= 0.0f && spec.suppressed <= 0.5f)) bad("the suppressed share must be in [0, 0.5]");

    // Random sequential planting on a hashed grid: never two canopy trunks closer than the
    // spacing, a suppressed tree no closer than half of it to any trunk. A candidate is drawn
    // uniformly over the area, or (with probability `clustering`) beside a tree already
    // standing, one to two spacings away (see below); it stops as soon as the requested count stands.
    const float r = spec.min_spacing_m;
    const float cell = 0.5f * r / std::sqrt(2.0f);
    const auto key = [](long x, long z) {
        return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) | static_cast<std::uint32_t>(z);
    };
    std::unordered_map<std::uint64_t, std::uint32_t> grid;
    std::vector<glm::vec2> points;
    std::vector<bool> under;
    points.reserve(spec.trees);
    Pcg32 rng(derive_seed(spec.seed, 0x706c616e74), 0x706c);  // "plant"
    const std::uint64_t max_attempts = 200ull * spec.trees + 20000ull;
    // The first trees stand anywhere; once (1 − clustering) of the count stand, the rest are
    // planted beside them, unless 100 tries in a row found no room there.
    const auto anywhere = static_cast<std::size_t>(std::max(1.0, std::ceil(static_cast<double>(spec.trees) * (1.0 - spec.clustering))));
    std::uint64_t misses = 0;
    for (std::uint64_t attempt = 0; attempt < max_attempts && points.size() < spec.trees; ++attempt) {
        const float kind = rng.uniform01();
        const bool suppressed = kind < spec.suppressed;
        // Depth first, then width: two draws in one call's arguments are unsequenced (GCC
        // drew them last to first, clang first to last); sequenced, every compiler plants alike.
        const float across = rng.uniform(-0.5f, 0.5f), along = rng.uniform(-0.5f, 0.5f);
        glm::vec2 p(along * spec.width_m, across * spec.depth_m);
        if (points.size() >= anywhere && misses < 100) {
            // Reuse the two uniform draws as an angle and a distance about a standing tree.
            const glm::vec2 parent = points[static_cast<std::size_t>(rng.next_u32() % points.size())];
            const float angle = (p.x / spec.width_m + 0.5f) * 6.283185307179586f;
            const float dist = r * (1.0f + (p.y / spec.depth_m + 0.5f));
            p = parent + dist * glm::vec2(std::cos(angle), std::sin(angle));
            if (std::abs(p.x) > 0.5f * spec.width_m || std::abs(p.y) > 0.5f * spec.depth_m) {
                ++misses;
                continue;
            }
        }
        if (spec.terrain && !spec.terrain->flat()) {
            const float slope = spec.terrain->slope_deg(p.x, p.y) / spec.max_slope_deg;
            if (slope > 1.0f || rng.uniform01() < slope * slope) {
                ++misses;
                continue;
            }
        }
        const long cx = std::lround(std::floor(p.x / cell));
        const long cz = std::lround(std::floor(p.y / cell));
        bool free = true;
        for (long dx = -4; dx <= 4 && free; ++dx)
            for (long dz = -4; dz <= 4 && free; ++dz) {
                const auto it = grid.find(key(cx + dx, cz + dz));
                if (it == grid.end()) continue;
                const float need = (suppressed || under[it->second]) ? 0.5f * r : r;
                if (glm::length(points[it->second] - p) < need) free = false;
            }
        if (!free) {
            ++misses;
            continue;
        }
        misses = 0;
        grid.emplace(key(cx, cz), static_cast<std::uint32_t>(points.size()));
        points.push_back(p);
        under.push_back(suppressed);
    }
    if (points.size() < spec.trees) {
        std::ostringstream m;
        m << "cannot plant " << spec.trees << " trees at least " << r << " m apart in " << spec.width_m << " x " << spec.depth_m
          << " m (room for about " << points.size()
          << (spec.terrain && !spec.terrain->flat() ? " on slopes under " + std::to_string(int(spec.max_slope_deg)) + " degrees"
                                                    : std::string())
          << "); enlarge the area or lower the spacing";
        bad(m.str());
    }

    std::vector<TreePlacement> out;
    out.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        // Each tree's own stream: its species, yaw and scale do not depend on the others.
        Pcg32 t(derive_seed(spec.seed, 0x74726565ull + i), 0x7472);
        TreePlacement pl;
        const float ground = spec.terrain ? spec.terrain->height(points[i].x, points[i].y) : 0.0f;
        pl.position = {points[i].x, ground, points[i].y};
        // The species whose elevation band holds the trunk base (all, on level ground without
        // bands), by weight; none: the nearest band's.
        auto grows_here = [&](const SpeciesShare& s) { return ground >= s.elevation_m.min && ground <= s.elevation_m.max; };
        float here_weight = 0.0f;
        for (const auto& s : spec.species) here_weight += grows_here(s) ? s.weight : 0.0f;
        const float u = t.uniform01() * (here_weight > 0.0f ? here_weight : total_weight);
        float acc = 0.0f;
        const SpeciesShare* share = &spec.species.back();
        if (here_weight > 0.0f) {
            for (const auto& s : spec.species) {
                if (!grows_here(s)) continue;
                share = &s;
                acc += s.weight;
                if (u < acc) break;
            }
        } else {
            float nearest = 1e30f;
            for (const auto& s : spec.species) {
                const float d = std::max(s.elevation_m.min - ground, ground - s.elevation_m.max);
                if (d < nearest) {
                    nearest = d;
                    share = &s;
                }
            }
        }
        pl.species = share->species;
        pl.yaw = t.uniform(0.0f, 6.283185307179586f);
        pl.height_m = t.uniform(share->height_m.min, share->height_m.max);
        pl.suppressed = under[i];
        if (pl.suppressed) pl.height_m = share->height_m.min * t.uniform(0.35f, 0.65f);
        pl.seed = derive_seed(spec.seed, 0x5eedull + i);
        out.push_back(pl);
    }
    return out;
}

void size_tree(TreePlacement& placement, const Tree& tree) {
    placement.scale = tree.height_units > 0.0f ? placement.height_m / (tree.height_units * tree.trunk_radius_m) : 1.0f;
}

glm::mat4 model_transform(const TreePlacement& placement, const Tree& tree) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), placement.position);
    m = glm::rotate(m, placement.yaw, glm::vec3(0.0f, 1.0f, 0.0f));
    return glm::scale(m, glm::vec3(placement.scale * tree.trunk_radius_m));
}

}  // namespace sylva::model
