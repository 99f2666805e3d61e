// The terrain's height field, its procedural relief and the ground's level of detail (see
// terrain.h).
#include "sylva/model/terrain.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "sylva/model/error.h"
#include "sylva/model/prng.h"

namespace sylva::model {

Terrain::Terrain(std::uint32_t nx, std::uint32_t nz, float cell_m, glm::vec2 origin, std::vector<float> heights)
    : nx_(nx), nz_(nz), cell_(cell_m), origin_(origin), heights_(std::move(heights)) {
    auto bad = [](const std::string& what) { throw ModelError("terrain: " + what); };
    if (nx < 2 || nz < 2 || nx > kMaxSamples || nz > kMaxSamples)
        bad("a height map needs 2 to " + std::to_string(kMaxSamples) + " samples a side, got " + std::to_string(nx) + " x " +
            std::to_string(nz));
    if (!(cell_m > 0.0f) || !std::isfinite(cell_m)) bad("the cell size must be positive");
    if (heights_.size() != std::size_t(nx) * nz) bad("the heights do not fill the grid");
    min_ = heights_[0];
    max_ = heights_[0];
    for (const float h : heights_) {
        if (!std::isfinite(h)) bad("a height is not a finite number");
        min_ = std::min(min_, h);
        max_ = std::max(max_, h);
    }
    // The min/max pyramid, level 0 from the samples.
    std::uint32_t block = 2;
    auto n_at = [](std::uint32_t n, std::uint32_t b) { return std::max<std::uint32_t>(1, (n - 1 + b - 1) / b); };
    while (true) {
        Level l;
        l.nx = n_at(nx, block);
        l.nz = n_at(nz, block);
        l.range.resize(std::size_t(l.nx) * l.nz);
        for (std::uint32_t k = 0; k < l.nz; ++k)
            for (std::uint32_t i = 0; i < l.nx; ++i) {
                glm::vec2 r(1e30f, -1e30f);
                if (pyramid_.empty()) {
                    for (std::uint32_t kk = k * block; kk <= std::min(nz - 1, (k + 1) * block); ++kk)
                        for (std::uint32_t ii = i * block; ii <= std::min(nx - 1, (i + 1) * block); ++ii) {
                            const float h = heights_[std::size_t(kk) * nx + ii];
                            r = glm::vec2(std::min(r.x, h), std::max(r.y, h));
                        }
                } else {
                    const Level& f = pyramid_.back();
                    for (std::uint32_t kk = 2 * k; kk <= std::min(f.nz - 1, 2 * k + 1); ++kk)
                        for (std::uint32_t ii = 2 * i; ii <= std::min(f.nx - 1, 2 * i + 1); ++ii) {
                            const glm::vec2 c = f.range[std::size_t(kk) * f.nx + ii];
                            r = glm::vec2(std::min(r.x, c.x), std::max(r.y, c.y));
                        }
                }
                l.range[std::size_t(k) * l.nx + i] = r;
            }
        const bool last = l.nx == 1 && l.nz == 1;
        pyramid_.push_back(std::move(l));
        if (last) break;
        block *= 2;
    }
    // The patches' error: per level, per cell of 2^L samples, the largest difference between
    // a sample and the cell's two triangles through its corners (samples clamped at the edge,
    // as the patches' vertices are).
    for (std::uint32_t S = 2; S / 2 < std::max(nx, nz); S *= 2) {
        Level l;
        l.nx = (nx - 1 + S - 1) / S;
        l.nz = (nz - 1 + S - 1) / S;
        l.range.assign(std::size_t(l.nx) * l.nz, glm::vec2(0.0f));
        const auto rows = static_cast<std::int64_t>(l.nz);
#pragma omp parallel for schedule(dynamic, 1)
        for (std::int64_t ck = 0; ck < rows; ++ck)
            for (std::uint32_t ci = 0; ci < l.nx; ++ci) {
                const long s = long(S), i0 = long(ci) * s, k0 = long(ck) * s;
                const float h00 = sample(i0, k0), h10 = sample(i0 + s, k0), h01 = sample(i0, k0 + s), h11 = sample(i0 + s, k0 + s);
                float worst = 0.0f;
                for (long k = k0; k <= std::min<long>(k0 + s, long(nz) - 1); ++k)
                    for (long i = i0; i <= std::min<long>(i0 + s, long(nx) - 1); ++i) {
                        const float fx = float(i - i0) / float(s), fz = float(k - k0) / float(s);
                        const float at = fx >= fz ? h00 + fx * (h10 - h00) + fz * (h11 - h10) : h00 + fz * (h01 - h00) + fx * (h11 - h01);
                        worst = std::max(worst, std::abs(heights_[std::size_t(k) * nx + std::size_t(i)] - at));
                    }
                l.range[std::size_t(ck) * l.nx + ci] = glm::vec2(worst);
            }
        lod_error_.push_back(std::move(l));
    }
}

float Terrain::lod_error(std::uint32_t level, glm::ivec2 origin, int cells) const {
    if (flat() || level == 0 || lod_error_.empty()) return 0.0f;
    const std::size_t L = std::min<std::size_t>(level, lod_error_.size());
    const Level& l = lod_error_[L - 1];
    const float S = float(1 << L);
    auto cell = [&](int v, std::uint32_t n) { return std::clamp(int(std::floor(float(v) / S)), 0, int(n) - 1); };
    float worst = 0.0f;
    for (int k = cell(origin.y, l.nz); k <= cell(origin.y + cells - 1, l.nz); ++k)
        for (int i = cell(origin.x, l.nx); i <= cell(origin.x + cells - 1, l.nx); ++i)
            worst = std::max(worst, l.range[std::size_t(k) * l.nx + std::size_t(i)].x);
    return worst;
}

float Terrain::sample(long i, long k) const {
    i = std::clamp<long>(i, 0, long(nx_) - 1);
    k = std::clamp<long>(k, 0, long(nz_) - 1);
    return heights_[std::size_t(k) * nx_ + std::size_t(i)];
}

float Terrain::height(float x, float z) const {
    if (flat()) return 0.0f;
    const float u = std::clamp((x - origin_.x) / cell_, 0.0f, float(nx_ - 1));
    const float v = std::clamp((z - origin_.y) / cell_, 0.0f, float(nz_ - 1));
    const long i = std::min<long>(long(u), long(nx_) - 2), k = std::min<long>(long(v), long(nz_) - 2);
    const float fx = u - float(i), fz = v - float(k);
    const float h00 = sample(i, k), h10 = sample(i + 1, k), h01 = sample(i, k + 1), h11 = sample(i + 1, k + 1);
    // The cell's two triangles, split from (i, k) to (i + 1, k + 1) as the ground pass draws it.
    if (fx >= fz) return h00 + fx * (h10 - h00) + fz * (h11 - h10);
    return h00 + fz * (h01 - h00) + fx * (h11 - h01);
}

glm::vec3 Terrain::normal(float x, float z) const {
    if (flat()) return {0.0f, 1.0f, 0.0f};
    const float c = cell_;
    return glm::normalize(glm::vec3(height(x - c, z) - height(x + c, z), 2.0f * c, height(x, z - c) - height(x, z + c)));
}

float Terrain::slope_deg(float x, float z) const { return glm::degrees(std::acos(std::clamp(normal(x, z).y, -1.0f, 1.0f))); }

glm::vec2 Terrain::range(glm::vec2 lo, glm::vec2 hi) const {
    if (flat()) return glm::vec2(0.0f);
    const auto index = [&](float w, float o, std::uint32_t n, bool up) {
        const float f = (w - o) / cell_;
        return std::clamp<long>(up ? long(std::ceil(f)) : long(std::floor(f)), 0, long(n) - 1);
    };
    const long i0 = index(lo.x, origin_.x, nx_, false), i1 = index(hi.x, origin_.x, nx_, true);
    const long k0 = index(lo.y, origin_.y, nz_, false), k1 = index(hi.y, origin_.y, nz_, true);
    // The finest level at which the rectangle spans at most 4 blocks a side.
    std::size_t L = 0;
    long block = 2;
    while (L + 1 < pyramid_.size() && std::max((i1 - i0), (k1 - k0)) / block + 1 > 4) {
        ++L;
        block *= 2;
    }
    const Level& l = pyramid_[L];
    glm::vec2 r(1e30f, -1e30f);
    for (long k = std::min<long>(k0 / block, l.nz - 1); k <= std::min<long>(k1 / block, l.nz - 1); ++k)
        for (long i = std::min<long>(i0 / block, l.nx - 1); i <= std::min<long>(i1 / block, l.nx - 1); ++i) {
            const glm::vec2 c = l.range[std::size_t(k) * l.nx + std::size_t(i)];
            r = glm::vec2(std::min(r.x, c.x), std::max(r.y, c.y));
        }
    return r;
}

namespace {

float lattice_value(std::uint64_t seed, long x, long z) {
    const std::uint64_t h = splitmix64(seed ^ (std::uint64_t(std::uint32_t(x)) << 32 | std::uint32_t(z)));
    return float(h >> 40) * (1.0f / 16777216.0f);
}

float value_noise(std::uint64_t seed, float x, float z) {
    const float fx = std::floor(x), fz = std::floor(z);
    const long ix = long(fx), iz = long(fz);
    float u = x - fx, v = z - fz;
    u = u * u * u * (u * (u * 6.0f - 15.0f) + 10.0f);  // quintic: smooth slopes across lattice lines
    v = v * v * v * (v * (v * 6.0f - 15.0f) + 10.0f);
    const float a = lattice_value(seed, ix, iz), b = lattice_value(seed, ix + 1, iz);
    const float c = lattice_value(seed, ix, iz + 1), d = lattice_value(seed, ix + 1, iz + 1);
    return (a + (b - a) * u) + ((c + (d - c) * u) - (a + (b - a) * u)) * v;
}

}  // namespace

Terrain procedural_terrain(const ReliefSpec& spec, float extent_m, float min_cell_m) {
    if (!(extent_m > 0.0f) || !(min_cell_m > 0.0f) || !(spec.scale_m > 0.0f) || !(spec.relief_m >= 0.0f))
        throw ModelError("terrain: the relief needs a positive extent, cell and scale and a relief of at least 0");
    const auto n = static_cast<std::uint32_t>(std::clamp(std::ceil(extent_m / min_cell_m) + 1.0f, 2.0f, float(Terrain::kMaxSamples)));
    const float cell = extent_m / float(n - 1);
    const glm::vec2 origin(-0.5f * extent_m);
    // Octaves down to eight cells' wavelength (4 m at the finest cells), at most 10.
    int octaves = 1;
    while (octaves < 10 && spec.scale_m / float(1 << octaves) >= 8.0f * cell) ++octaves;
    std::vector<std::uint64_t> seeds(static_cast<std::size_t>(octaves));
    for (int o = 0; o < octaves; ++o) seeds[std::size_t(o)] = derive_seed(spec.seed, 0x72656c6965660000ull + std::uint64_t(o));  // "relief"
    std::vector<float> h(std::size_t(n) * n);
    const auto rows = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < rows; ++k)
        for (std::uint32_t i = 0; i < n; ++i) {
            const float x = origin.x + float(i) * cell, z = origin.y + float(k) * cell;
            float sum = 0.0f, amp = 1.0f, freq = 1.0f / spec.scale_m;
            for (int o = 0; o < octaves; ++o) {
                sum += amp * value_noise(seeds[std::size_t(o)], x * freq, z * freq);
                amp *= spec.roughness;
                freq *= 2.0f;
            }
            h[std::size_t(k) * n + i] = sum;
        }
    double mean = 0.0;
    float lo = h[0], hi = h[0];
    for (const float v : h) {
        mean += v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    mean /= double(h.size());
    const float s = hi > lo ? spec.relief_m / (hi - lo) : 0.0f;
    const float taper = 0.125f * extent_m;
    for (std::uint32_t k = 0; k < n; ++k)
        for (std::uint32_t i = 0; i < n; ++i) {
            const float edge = std::min(std::min(float(i), float(n - 1 - i)), std::min(float(k), float(n - 1 - k))) * cell;
            const float t = std::clamp(edge / taper, 0.0f, 1.0f);
            const float w = t * t * (3.0f - 2.0f * t);
            float& v = h[std::size_t(k) * n + i];
            v = (v - float(mean)) * s * w;
        }
    return Terrain(n, n, cell, origin, std::move(h));
}

namespace {

std::uint64_t patch_key(std::uint32_t level, glm::ivec2 o) {
    return (std::uint64_t(level) << 58) | (std::uint64_t(std::uint32_t(o.x) & 0x1fffffffu) << 29) | (std::uint32_t(o.y) & 0x1fffffffu);
}

}  // namespace

void select_terrain_patches(const Terrain& terrain, const TerrainView& view, TerrainLod& out) {
    const glm::vec3& camera = view.camera;
    const float reach_m = view.reach_m;
    const bool fisheye = view.fisheye;
    const float cell = terrain.flat() ? TerrainLod::kFlatCell : terrain.cell();
    out.lattice_cell = cell;
    out.lattice_origin = terrain.flat() ? glm::vec2(0.0f) : terrain.origin();
    out.patches.clear();
    const int P = int(TerrainLod::kPatchCells);
    // The top level: a patch at least `reach` wide, so 3 × 3 of them cover the view's ground.
    std::uint32_t top = 0;
    while (top < 20 && float(P << top) * cell < reach_m) ++top;
    const int S = P << top;  // lattice cells a top patch
    const glm::vec2 cam = (glm::vec2(camera.x, camera.z) - out.lattice_origin) / cell;
    const float r = reach_m / cell;
    using Node = TerrainPatch;
    // Split decision: near enough and with relief (or a fisheye's lens).
    auto box_of = [&](const Node& n, glm::vec3& lo, glm::vec3& hi) {
        const float size = float(P << n.level) * cell;
        const glm::vec2 a = out.lattice_origin + glm::vec2(n.origin) * cell;
        const glm::vec2 h = terrain.range(a, a + size);
        lo = glm::vec3(a.x, h.x, a.y);
        hi = glm::vec3(a.x + size, h.y, a.y + size);
    };
    auto wants_split = [&](const Node& n) {
        if (n.level == 0) return false;
        glm::vec3 lo, hi;
        box_of(n, lo, hi);
        const float d = glm::length(glm::max(glm::max(lo - camera, camera - hi), glm::vec3(0.0f)));
        const float size = float(P << n.level) * cell;
        if (d >= TerrainLod::kSplitDistance * size) return false;
        if (fisheye) return true;
        const float px_per_m = view.ortho_px_per_m > 0.0f ? view.ortho_px_per_m : view.focal_px / std::max(d, 1.0f);
        return terrain.lod_error(n.level, n.origin, P << n.level) * px_per_m > TerrainLod::kErrorPx;
    };
    // Scratch kept in `out` between views: a steady stream of frames allocates nothing.
    auto& stack = out.scratch_stack;
    auto& leaves = out.scratch_leaves;
    auto& kept = out.scratch_kept;
    auto& keys = out.scratch_keys;
    auto& to_split = out.scratch_split;
    stack.clear();
    leaves.clear();
    for (int tz = int(std::floor((cam.y - r) / float(S))); tz <= int(std::floor((cam.y + r) / float(S))); ++tz)
        for (int tx = int(std::floor((cam.x - r) / float(S))); tx <= int(std::floor((cam.x + r) / float(S))); ++tx)
            stack.push_back({glm::ivec2(tx * S, tz * S), top, 0u});
    auto split = [&](const Node& n, std::vector<Node>& into) {
        const int h = P << (n.level - 1);
        for (int j = 0; j < 4; ++j) into.push_back({n.origin + glm::ivec2((j & 1) * h, (j >> 1) * h), n.level - 1, 0u});
    };
    while (!stack.empty()) {
        const Node n = stack.back();
        stack.pop_back();
        if (wants_split(n)) split(n, stack);
        else leaves.push_back(n);
    }
    // The leaf holding lattice point p (or none outside the top patches): its level, or -1.
    auto leaf_at = [&](glm::vec2 p) -> int {
        for (int L = int(top); L >= 0; --L) {
            const int s = P << L;
            const glm::ivec2 o(int(std::floor(p.x / float(s))) * s, int(std::floor(p.y / float(s))) * s);
            if (std::binary_search(keys.begin(), keys.end(), patch_key(std::uint32_t(L), o))) return L;
        }
        return -1;
    };
    auto index = [&] {
        keys.clear();
        for (const Node& n : leaves) keys.push_back(patch_key(n.level, n.origin));
        std::sort(keys.begin(), keys.end());
    };
    // Restrict: split any leaf more than one level larger than a neighbour, until none is.
    for (bool changed = true; changed;) {
        changed = false;
        index();
        kept.clear();
        to_split.clear();
        for (const Node& n : leaves) {
            const float s = float(P << n.level), half = 0.5f * s;
            const glm::vec2 o(n.origin);
            const glm::vec2 across[4] = {o + glm::vec2(-0.5f, half), o + glm::vec2(s + 0.5f, half), o + glm::vec2(half, -0.5f),
                                         o + glm::vec2(half, s + 0.5f)};
            for (const glm::vec2& p : across) {
                const int L = leaf_at(p);
                if (L > int(n.level) + 1) {
                    const int sz = P << L;
                    to_split.push_back(patch_key(std::uint32_t(L),
                                                 glm::ivec2(int(std::floor(p.x / float(sz))) * sz, int(std::floor(p.y / float(sz))) * sz)));
                }
            }
        }
        if (to_split.empty()) break;
        std::sort(to_split.begin(), to_split.end());
        for (const Node& n : leaves) {
            if (std::binary_search(to_split.begin(), to_split.end(), patch_key(n.level, n.origin))) {
                changed = true;
                split(n, kept);
            } else {
                kept.push_back(n);
            }
        }
        leaves.swap(kept);
    }
    index();
    for (const Node& n : leaves) {
        glm::vec3 lo, hi;
        box_of(n, lo, hi);
        if (view.cull) {
            bool outside = false;
            glm::vec4 c[8];
            for (int i = 0; i < 8; ++i)
                c[i] = view.view_proj * glm::vec4((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z, 1.0f);
            for (int plane = 0; plane < 5 && !outside; ++plane) {
                bool all = true;
                for (int i = 0; i < 8 && all; ++i) {
                    const glm::vec4& v = c[i];
                    const float d = plane == 0 ? v.x + v.w : plane == 1 ? v.w - v.x : plane == 2 ? v.y + v.w : plane == 3 ? v.w - v.y : v.z;
                    all = d < 0.0f;
                }
                outside = all;
            }
            if (outside) continue;
        }
        const float s = float(P << n.level), half = 0.5f * s;
        const glm::vec2 o(n.origin);
        const glm::vec2 across[4] = {o + glm::vec2(-0.5f, half), o + glm::vec2(s + 0.5f, half), o + glm::vec2(half, -0.5f),
                                     o + glm::vec2(half, s + 0.5f)};
        std::uint32_t coarser = 0;
        for (int e = 0; e < 4; ++e)
            if (leaf_at(across[e]) == int(n.level) + 1) coarser |= 1u << e;
        out.patches.push_back({n.origin, n.level, coarser});
    }
}

}  // namespace sylva::model
