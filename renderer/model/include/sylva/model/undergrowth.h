#pragma once
// Undergrowth: grass tufts, ferns, bramble and seedlings on the forest floor, drawn as
// instanced crossed cards. The cards of a view are chosen from a seeded jittered lattice in
// the world (a card stays where it is when the camera moves), within `distance_m` of the
// camera, growing in from nothing over the last fifth of that distance (no popping); their
// density and kind follow the canopy over them (grass in the open, ferns and seedlings in
// the shade, fewer plants under a closed canopy, none on a trunk or a slope over 40°), and
// their tops sway in the wind's gust field (animation.h), as the trees do.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "sylva/model/animation.h"
#include "sylva/model/frame_instances.h"
#include "sylva/model/terrain.h"

namespace sylva::model {

enum class UndergrowthKind : std::uint32_t { Grass = 0, Fern = 1, Bramble = 2, Seedling = 3 };
inline constexpr std::uint32_t kUndergrowthKinds = 4;
inline constexpr float kMaxUndergrowthDensity = 6.0f;  // plants a square metre
inline constexpr std::uint32_t kMaxUndergrowthCards = 1u << 17;

struct UndergrowthSpec {
    float density = 1.2f;      // plants a square metre in the open (0: none)
    float distance_m = 30.0f;  // drawn this far from the camera
    std::uint64_t seed = 1;
};

// The canopy over the ground: per point the cover of the crowns about it (each crown a disc
// of its rest radius, cover 1 − (d / r)² at distance d from its centre, summed, at most 1),
// and whether a trunk stands there. A hashed grid of the trees, made once a forest.
class CanopyCover {
public:
    CanopyCover() = default;
    explicit CanopyCover(const std::vector<TreeData>& rest_trees);
    float cover(float x, float z) const;
    bool near_trunk(float x, float z, float clearance_m) const;
    bool empty() const { return trees_.empty(); }

private:
    std::vector<glm::vec4> trees_;  // crown centre x, z, crown radius, trunk radius; trunk base x, z in bases_
    std::vector<glm::vec2> bases_;
    float cell_ = 8.0f;
    std::vector<std::uint32_t> start_, items_;  // grid cells: items_[start_[c] … start_[c + 1])
    glm::ivec2 lo_{0}, size_{0};
    void cells_of(glm::vec2 lo, glm::vec2 hi, glm::ivec2& a, glm::ivec2& b) const;
};

// One card pair (std430, shaders/undergrowth.vert).
struct UndergrowthCard {
    glm::vec4 base_height{0.0f};  // xyz where it stands on the ground, w height (metres)
    glm::vec4 shape{0.0f};        // x yaw (radians), y kind, z width (metres), w brightness
    glm::vec4 sway{0.0f};         // xy the top's offset along x, z now (metres), zw a frame before (motion)
};
static_assert(sizeof(UndergrowthCard) == 48);

struct UndergrowthView {
    glm::vec3 camera{0.0f};
    bool frustum = false;
    glm::vec4 planes[6]{};
    Wind wind;
    float time = 0.0f;
    float previous_time = 0.0f;  // the motion channel's frame before
};

// The view's cards into `out` (cleared; at most kMaxUndergrowthCards, nearest first kept).
void select_undergrowth(const UndergrowthSpec& spec, const Terrain& terrain, const CanopyCover& canopy, const UndergrowthView& view,
                        std::vector<UndergrowthCard>& out);

}  // namespace sylva::model
