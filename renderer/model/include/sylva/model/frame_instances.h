#pragma once
// FrameInstances: what the renderer draws each frame — per element mesh, a contiguous run of
// compact per-instance records (world transform M·T as 3×4, tree id, tile seed, species,
// stretch). Rebuilt every frame into the same storage: no allocation once capacity is
// reached.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "sylva/model/forest.h"
#include "sylva/model/growth.h"

namespace sylva::model {

// 64 bytes, std430-compatible (shaders/include/instance.glsl).
struct InstanceData {
    glm::vec4 rows[3];        // rows of the 3×4 world matrix M·T
    std::uint32_t tree = 0;   // tree index + 1 (0 = no tree)
    std::uint32_t seed = 0;   // per-instance tile / variety seed
    std::uint32_t species = 0;
    float stretch = 1.0f;     // S of the element, for normals (n' ∝ F·S⁻¹·n)
};
static_assert(sizeof(InstanceData) == 64);

struct ElementRange {
    std::uint32_t first = 0;
    std::uint32_t count = 0;
};

class FrameInstances {
public:
    // Fills the records of every element instance of every tree, grouped by element mesh.
    void build(const ElementSet& elements, std::span<const Tree> trees,
               std::span<const TreePlacement> placements);

    const std::vector<InstanceData>& instances() const { return instances_; }
    const std::vector<ElementRange>& ranges() const { return ranges_; }  // one per element
    std::uint32_t trees() const { return trees_; }
    // World-space bounds of the instanced geometry (element mesh bounds, transformed).
    glm::vec3 bounds_min() const { return bounds_min_; }
    glm::vec3 bounds_max() const { return bounds_max_; }

private:
    std::vector<InstanceData> instances_;
    std::vector<ElementRange> ranges_;
    std::vector<std::uint32_t> cursor_;
    std::uint32_t trees_ = 0;
    glm::vec3 bounds_min_{0.0f};
    glm::vec3 bounds_max_{0.0f};
};

}  // namespace sylva::model
