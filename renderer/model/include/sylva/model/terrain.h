#pragma once
// The land the forest stands on: a height field sampled on a regular grid (a seeded
// procedural relief or a user's height map), the one surface that planting, the camera,
// shadows and the ground pass all read, and the ground's level of detail (a restricted
// quadtree of grid patches chosen per view).
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

namespace sylva::model {

// Samples: nx × nz heights in metres, row-major (x fastest), sample (i, k) at
// origin + (i, k) · cell. Between samples the surface is the grid's triangles, each cell split
// along its diagonal from (i, k) to (i + 1, k + 1) — exactly the triangles the ground pass
// draws at its finest level, so height() is the height a pixel of ground shows. Beyond the
// grid the edge samples continue outward (clamped).
class Terrain {
public:
    static constexpr std::uint32_t kMaxSamples = 4096;  // a side, samples

    Terrain() = default;  // flat: height 0 everywhere
    // Throws ModelError naming what is wrong (sizes, cell, non-finite heights).
    Terrain(std::uint32_t nx, std::uint32_t nz, float cell_m, glm::vec2 origin, std::vector<float> heights);

    bool flat() const { return heights_.empty(); }
    float height(float x, float z) const;
    // The surface's upward unit normal (central differences over one cell).
    glm::vec3 normal(float x, float z) const;
    // The slope's angle from level, degrees.
    float slope_deg(float x, float z) const;
    // Lowest and highest height over the rectangle [lo, hi] of xz (clamped to the grid; the
    // samples the surface there is made of).
    glm::vec2 range(glm::vec2 lo, glm::vec2 hi) const;

    // How far the surface strays from the grid of every 2^level-th sample (the ground pass's
    // patches of that level) over the lattice cells [origin, origin + cells) a side: the
    // largest height difference, metres (0 at level 0, and on level ground).
    float lod_error(std::uint32_t level, glm::ivec2 origin, int cells) const;

    std::uint32_t nx() const { return nx_; }
    std::uint32_t nz() const { return nz_; }
    float cell() const { return cell_; }
    glm::vec2 origin() const { return origin_; }
    const std::vector<float>& heights() const { return heights_; }
    float min_height() const { return min_; }
    float max_height() const { return max_; }

private:
    float sample(long i, long k) const;  // clamped
    std::uint32_t nx_ = 1, nz_ = 1;
    float cell_ = 1.0f;
    glm::vec2 origin_{0.0f};
    std::vector<float> heights_;
    float min_ = 0.0f, max_ = 0.0f;
    // Min/max pyramid: level L holds blocks of 2^(L+1) samples a side (block (i, k) covers
    // samples [i·2^(L+1), (i+1)·2^(L+1)] inclusive of its far edge).
    struct Level {
        std::uint32_t nx = 0, nz = 0;
        std::vector<glm::vec2> range;
    };
    std::vector<Level> pyramid_;
    // Per level L ≥ 1: per cell of 2^L samples a side, lod_error's value over it.
    std::vector<Level> lod_error_;
};

// A seeded procedural relief: fractal value noise (octaves of halving wavelength, each
// `roughness` times the one before), scaled so the field spans `relief_m` from its lowest to
// its highest point, with mean height 0. It covers a square of `extent_m` about the origin at
// cells of at least `min_cell_m` (at most Terrain::kMaxSamples a side) and levels out to 0
// over its outer eighth, so the plain beyond the grid meets it.
struct ReliefSpec {
    std::uint64_t seed = 1;
    float relief_m = 40.0f;
    float scale_m = 400.0f;  // the largest hills' wavelength
    float roughness = 0.5f;  // 0..1
};
Terrain procedural_terrain(const ReliefSpec& spec, float extent_m, float min_cell_m = 0.5f);

// The ground's level of detail for one view: patches of kPatchCells × kPatchCells cells of
// the lattice (the terrain's own cell, or kFlatCell on flat ground), chosen by a quadtree
// over squares aligned to the lattice about the camera. A patch splits while it is nearer
// the camera than kSplitDistance of its size and its coarser grid would misplace the surface
// by more than kErrorPx pixels there (Terrain::lod_error; a fisheye splits by distance alone,
// so that its lens bends the ground), and the tree is restricted (neighbours differ by at
// most one level) so that each edge toward a larger neighbour drops its odd vertices onto
// that neighbour's edge: no cracks. Patches wholly outside the view's frustum are not listed.
struct TerrainPatch {
    glm::ivec2 origin{0};       // lattice cells, from the lattice origin
    std::uint32_t level = 0;    // cell size 2^level lattice cells
    std::uint32_t coarser = 0;  // bit per edge (1 −x, 2 +x, 4 −z, 8 +z): the neighbour there is one level larger
};
struct TerrainLod {
    static constexpr std::uint32_t kPatchCells = 8;  // SYLVA_TERRAIN_PATCH_CELLS (gpu_types.h checks)
    static constexpr float kFlatCell = 4.0f;
    static constexpr float kSplitDistance = 2.0f;
    static constexpr float kErrorPx = 2.0f;
    glm::vec2 lattice_origin{0.0f};  // world xz of lattice cell (0, 0)
    float lattice_cell = 1.0f;       // metres
    std::vector<TerrainPatch> patches;
    // Scratch of select_terrain_patches, kept so that later views allocate nothing.
    std::vector<TerrainPatch> scratch_stack, scratch_leaves, scratch_kept;
    std::vector<std::uint64_t> scratch_keys, scratch_split;
};
// The view the ground is chosen for. `view_proj` culls (a fisheye has none: `cull` false);
// the ground reaches `reach_m` about the camera; `focal_px`: pixels per unit of tan(angle)
// (model::LodView's); `ortho_px_per_m` > 0: an orthographic view's pixels a metre instead.
struct TerrainView {
    glm::vec3 camera{0.0f};
    float reach_m = 1800.0f;
    bool fisheye = false;
    glm::mat4 view_proj{1.0f};
    bool cull = false;
    float focal_px = 870.0f;
    float ortho_px_per_m = 0.0f;
};
void select_terrain_patches(const Terrain& terrain, const TerrainView& view, TerrainLod& out);

}  // namespace sylva::model
