#include "sylva/model/frame_instances.h"

#include <limits>

namespace sylva::model {

void FrameInstances::build(const ElementSet& elements, std::span<const Tree> trees,
                           std::span<const TreePlacement> placements) {
    ranges_.assign(elements.size(), ElementRange{});
    cursor_.assign(elements.size(), 0);
    std::size_t total = 0;
    for (const auto& t : trees) {
        total += t.instances.size();
        for (const auto& i : t.instances) ++ranges_[i.element].count;
    }
    std::uint32_t first = 0;
    for (std::size_t e = 0; e < ranges_.size(); ++e) {
        ranges_[e].first = first;
        cursor_[e] = first;
        first += ranges_[e].count;
    }
    instances_.resize(total);
    trees_ = static_cast<std::uint32_t>(trees.size());
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
    for (std::size_t t = 0; t < trees.size(); ++t) {
        const glm::mat4 m = model_transform(placements[t], trees[t]);
        for (const auto& inst : trees[t].instances) {
            const glm::mat4 w = m * inst.topology;
            InstanceData& d = instances_[cursor_[inst.element]++];
            for (int r = 0; r < 3; ++r) d.rows[r] = glm::vec4(w[0][r], w[1][r], w[2][r], w[3][r]);
            d.tree = static_cast<std::uint32_t>(t + 1);
            d.seed = static_cast<std::uint32_t>(inst.seed ^ (inst.seed >> 32));
            d.species = static_cast<std::uint32_t>(trees[t].species);
            d.stretch = inst.stretch;
            // Bounds from the element's box corners (cheap, slightly loose).
            const Element& e = elements[inst.element];
            for (int c = 0; c < 8; ++c) {
                const glm::vec3 p((c & 1) ? e.bounds_max.x : e.bounds_min.x, (c & 2) ? e.bounds_max.y : e.bounds_min.y,
                                  (c & 4) ? e.bounds_max.z : e.bounds_min.z);
                const glm::vec3 wp = glm::vec3(w * glm::vec4(p, 1.0f));
                lo = glm::min(lo, wp);
                hi = glm::max(hi, wp);
            }
        }
    }
    bounds_min_ = total ? lo : glm::vec3(0.0f);
    bounds_max_ = total ? hi : glm::vec3(0.0f);
}

}  // namespace sylva::model
