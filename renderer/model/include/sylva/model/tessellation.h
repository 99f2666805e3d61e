#pragma once
// CPU reference of the tessellation shaders (method §4): the same formulas, constants and
// order of operations as shaders/branch.tesc and branch.tese, for tests and CPU counts.
#include <array>
#include <vector>

#include <glm/glm.hpp>

namespace sylva::model {

struct TessellationParams {
    float max_level = 4.0f;             // ≤ 64 and the device limit; 1: never tessellate
    float alpha = 0.75f;                // Phong shape factor
    float full_detail_distance = 2.0f;  // metres: edges nearer get max_level
    float half_distance = 3.0f;         // metres: the level halves every half_distance beyond
    float lod_distance = 15.0f;         // metres: beyond, level 1 and the plain pipeline
};

// Level of the edge a–b (world positions) seen from `camera`:
//   d = |(a + b)/2 − camera|;  d ≥ lod_distance → 1;
//   else clamp(max_level · 2^(−max(0, d − full_detail_distance) / half_distance), 1, max_level).
// It depends on the two end points only, symmetrically (a + b = b + a exactly).
float edge_level(const glm::vec3& a, const glm::vec3& b, const glm::vec3& camera, const TessellationParams& p);

// Phong tessellation of a quad (Boubekeur & Alexa, adapted to quads): corners in the patch
// order (0,0), (1,0), (1,1), (0,1); the bilinear point p is projected onto each corner's
// tangent plane, the projections blended bilinearly and mixed with p by alpha.
glm::vec3 phong_quad(const std::array<glm::vec3, 4>& p, const std::array<glm::vec3, 4>& n, float u, float v, float alpha);

// The edge parameters the tessellator generates at `level` with fractional_odd_spacing:
// n = the level rounded up to an odd integer, n − 2 segments of length 1/level in the
// middle and two equal shorter ones at the ends; continuous in the level.
std::vector<float> edge_parameters(float level);

}  // namespace sylva::model
