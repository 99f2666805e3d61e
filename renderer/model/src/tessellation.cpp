// The tessellation level formula and Phong quads on the CPU, as the shaders use them (see
// tessellation.h).
#include "sylva/model/tessellation.h"

#include <algorithm>
#include <cmath>

namespace sylva::model {

float edge_level(const glm::vec3& a, const glm::vec3& b, const glm::vec3& camera, const TessellationParams& p) {
    const glm::vec3 mid = (a + b) * 0.5f;
    const float d = glm::length(mid - camera);
    if (d >= p.lod_distance) return 1.0f;
    const float level = p.max_level * std::exp2(-std::max(0.0f, d - p.full_detail_distance) / p.half_distance);
    return std::clamp(level, 1.0f, p.max_level);
}

glm::vec3 phong_quad(const std::array<glm::vec3, 4>& p, const std::array<glm::vec3, 4>& n, float u, float v, float alpha) {
    const glm::vec3 bottom = p[0] * (1.0f - u) + p[1] * u;
    const glm::vec3 top = p[3] * (1.0f - u) + p[2] * u;
    const glm::vec3 q = bottom * (1.0f - v) + top * v;
    const float w[4] = {(1.0f - u) * (1.0f - v), u * (1.0f - v), u * v, (1.0f - u) * v};
    glm::vec3 s(0.0f);
    for (int i = 0; i < 4; ++i) s += w[i] * (q - glm::dot(q - p[i], n[i]) * n[i]);
    return q * (1.0f - alpha) + s * alpha;
}

std::vector<float> edge_parameters(float level) {
    const float f = std::max(1.0f, level);
    int n = static_cast<int>(std::ceil(f));
    if (n % 2 == 0) ++n;
    std::vector<float> t{0.0f};
    if (n == 1) {
        t.push_back(1.0f);
        return t;
    }
    const float seg = 1.0f / f;
    const float end = 0.5f * (1.0f - static_cast<float>(n - 2) * seg);
    for (int i = 0; i <= n - 2; ++i) t.push_back(end + static_cast<float>(i) * seg);
    t.push_back(1.0f);
    return t;
}

}  // namespace sylva::model
