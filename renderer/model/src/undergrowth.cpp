// Undergrowth: the canopy's cover over the ground and a view's cards (see undergrowth.h).
#include "sylva/model/undergrowth.h"

#include <algorithm>
#include <cmath>

#include "sylva/model/prng.h"

namespace sylva::model {

CanopyCover::CanopyCover(const std::vector<TreeData>& rest_trees) {
    if (rest_trees.empty()) return;
    glm::vec2 lo(1e30f), hi(-1e30f);
    float largest = 1.0f;
    for (const auto& t : rest_trees) {
        const float r = std::max(t.lod.z > 0.0f ? t.lod.z : t.crown.w, 0.1f);
        trees_.push_back(glm::vec4(t.crown.x, t.crown.z, r, t.base.w));
        bases_.push_back(glm::vec2(t.base.x, t.base.z));
        lo = glm::min(lo, glm::vec2(t.crown.x, t.crown.z) - r);
        hi = glm::max(hi, glm::vec2(t.crown.x, t.crown.z) + r);
        largest = std::max(largest, r);
    }
    // Cells about twice the typical crown, at most 1024² of them.
    cell_ = std::max({4.0f, largest, (hi.x - lo.x) / 1024.0f, (hi.y - lo.y) / 1024.0f});
    lo_ = glm::ivec2(glm::floor(lo / cell_));
    size_ = glm::ivec2(glm::floor(hi / cell_)) - lo_ + 1;
    std::vector<std::uint32_t> count(std::size_t(size_.x) * size_.y + 1, 0);
    auto each_cell = [&](std::size_t t, auto&& f) {
        const glm::vec4& c = trees_[t];
        glm::ivec2 a, b;
        cells_of(glm::vec2(c.x, c.y) - c.z, glm::vec2(c.x, c.y) + c.z, a, b);
        for (int z = a.y; z <= b.y; ++z)
            for (int x = a.x; x <= b.x; ++x) f(std::size_t(z) * size_.x + x);
    };
    for (std::size_t t = 0; t < trees_.size(); ++t) each_cell(t, [&](std::size_t c) { ++count[c + 1]; });
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    start_ = count;
    items_.resize(count.back());
    for (std::size_t t = 0; t < trees_.size(); ++t) each_cell(t, [&](std::size_t c) { items_[count[c]++] = std::uint32_t(t); });
}

void CanopyCover::cells_of(glm::vec2 lo, glm::vec2 hi, glm::ivec2& a, glm::ivec2& b) const {
    a = glm::clamp(glm::ivec2(glm::floor(lo / cell_)) - lo_, glm::ivec2(0), size_ - 1);
    b = glm::clamp(glm::ivec2(glm::floor(hi / cell_)) - lo_, glm::ivec2(0), size_ - 1);
}

float CanopyCover::cover(float x, float z) const {
    if (trees_.empty()) return 0.0f;
    const glm::ivec2 c = glm::ivec2(glm::floor(glm::vec2(x, z) / cell_)) - lo_;
    if (c.x < 0 || c.y < 0 || c.x >= size_.x || c.y >= size_.y) return 0.0f;
    const std::size_t cell = std::size_t(c.y) * size_.x + c.x;
    float sum = 0.0f;
    for (std::uint32_t i = start_[cell]; i < start_[cell + 1]; ++i) {
        const glm::vec4& t = trees_[items_[i]];
        const float dx = x - t.x, dz = z - t.y;
        sum += std::max(0.0f, 1.0f - (dx * dx + dz * dz) / (t.z * t.z));
    }
    return std::min(sum, 1.0f);
}

bool CanopyCover::near_trunk(float x, float z, float clearance_m) const {
    if (trees_.empty()) return false;
    const glm::ivec2 c = glm::ivec2(glm::floor(glm::vec2(x, z) / cell_)) - lo_;
    if (c.x < 0 || c.y < 0 || c.x >= size_.x || c.y >= size_.y) return false;
    const std::size_t cell = std::size_t(c.y) * size_.x + c.x;
    for (std::uint32_t i = start_[cell]; i < start_[cell + 1]; ++i) {
        const std::uint32_t t = items_[i];
        if (glm::length(glm::vec2(x, z) - bases_[t]) < clearance_m + trees_[t].w) return true;
    }
    return false;
}

namespace {

// Each kind's height range (metres) and width over height.
struct KindShape {
    float min_h, max_h, aspect;
};
constexpr KindShape kShapes[kUndergrowthKinds] = {{0.3f, 0.65f, 1.3f}, {0.45f, 1.0f, 1.4f}, {0.4f, 0.9f, 1.5f}, {0.6f, 1.5f, 0.8f}};

// The kinds' shares by cover c: grass in the open, ferns in the shade, bramble at the edge,
// seedlings everywhere a little, more under trees.
void kind_weights(float c, float w[kUndergrowthKinds]) {
    w[0] = 3.0f * (1.0f - c) * (1.0f - c) + 0.05f;
    w[1] = 2.2f * c;
    w[2] = 2.0f * c * (1.0f - c) + 0.1f;
    w[3] = 0.25f + 0.5f * c;
}

glm::vec2 sway_of(const Wind& wind, float time, const glm::vec3& p, float height, float phase) {
    if (wind.strength <= 0.0f) return glm::vec2(0.0f);
    // Bent along the wind by its strength and the gust there (3 % of the height a m/s, at most
    // 35 %), fluttering at 0.8–1.6 Hz by the plant's phase.
    const float g = gust(wind, time, p);
    const float flutter = std::sin(time * 6.2831853f * (0.8f + 0.8f * phase) + 6.2831853f * phase);
    const float amp = std::min(0.35f, 0.03f * wind.strength * (0.4f + g)) * height;
    return wind.direction * amp * (0.7f + 0.3f * flutter * (0.5f + wind.turbulence));
}

}  // namespace

void select_undergrowth(const UndergrowthSpec& spec, const Terrain& terrain, const CanopyCover& canopy, const UndergrowthView& view,
                        std::vector<UndergrowthCard>& out) {
    out.clear();
    if (!(spec.density > 0.0f) || !(spec.distance_m > 0.0f)) return;
    const float R = spec.distance_m;
    const glm::vec2 cam(view.camera.x, view.camera.z);
    // Nothing within reach: the camera higher over every ground about it than the reach.
    const glm::vec2 range = terrain.range(cam - R, cam + R);
    if (view.camera.y - range.y > R) return;
    const float cell = 1.0f / std::sqrt(std::min(spec.density, kMaxUndergrowthDensity));
    const glm::ivec2 a(glm::floor((cam - R) / cell)), b(glm::floor((cam + R) / cell));
    for (int k = a.y; k <= b.y; ++k)
        for (int i = a.x; i <= b.x; ++i) {
            Pcg32 r(splitmix64(spec.seed ^ (std::uint64_t(std::uint32_t(i)) << 32 | std::uint32_t(k))), 0x7567);  // "ug"
            const float u = r.uniform01(), v = r.uniform01(), keep = r.uniform01(), pick = r.uniform01();
            const float size = r.uniform01(), yaw = r.uniform(0.0f, 3.14159265f), bright = r.uniform(0.85f, 1.15f), phase = r.uniform01();
            const glm::vec2 xz = (glm::vec2(float(i), float(k)) + glm::vec2(u, v)) * cell;
            const glm::vec3 p(xz.x, terrain.height(xz.x, xz.y), xz.y);
            const float d = glm::length(p - view.camera);
            if (d > R) continue;
            const float c = canopy.cover(xz.x, xz.y);
            if (keep > 1.0f - 0.5f * c) continue;  // fewer plants under a closed canopy
            if (!terrain.flat() && terrain.slope_deg(xz.x, xz.y) > 40.0f) continue;
            if (canopy.near_trunk(xz.x, xz.y, 0.4f)) continue;
            float w[kUndergrowthKinds];
            kind_weights(c, w);
            float total = 0.0f;
            for (const float x : w) total += x;
            std::uint32_t kind = 0;
            for (float acc = w[0], t = pick * total; kind + 1 < kUndergrowthKinds && t >= acc; acc += w[++kind]) {}
            const KindShape& s = kShapes[kind];
            // Growing in over the last fifth of the reach.
            const float t = std::clamp((R - d) / (0.2f * R), 0.0f, 1.0f);
            const float h = (s.min_h + size * (s.max_h - s.min_h)) * t * t * (3.0f - 2.0f * t);
            if (h < 0.02f) continue;
            const float width = h * s.aspect;
            if (view.frustum) {
                const glm::vec3 centre = p + glm::vec3(0.0f, 0.5f * h, 0.0f);
                const float radius = 0.5f * std::max(h, width) + 0.4f * h;
                bool inside = true;
                for (const auto& pl : view.planes)
                    if (glm::dot(glm::vec3(pl), centre) + pl.w < -radius) {
                        inside = false;
                        break;
                    }
                if (!inside) continue;
            }
            const glm::vec2 now = sway_of(view.wind, view.time, p, h, phase);
            const glm::vec2 before = sway_of(view.wind, view.previous_time, p, h, phase);
            out.push_back({glm::vec4(p, h), glm::vec4(yaw, float(kind), width, bright), glm::vec4(now, before)});
            if (out.size() >= kMaxUndergrowthCards) return;
        }
}

}  // namespace sylva::model
