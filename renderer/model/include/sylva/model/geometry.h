#pragma once
// Small geometry helpers shared by the model: the canonical root face, k·60° rotations,
// similarity checks. glm is column-major: M * v applies M to v.
#include <array>
#include <glm/glm.hpp>

namespace sylva::model {

// Every element is modelled with its root face at the origin, unit circumradius, in the
// y = 0 plane, growing along +Y. Vertex i sits at angle i·60° (x = cos, z = -sin), which
// makes the quads of a tube wound counter-clockwise seen from outside.
inline constexpr float kRootFaceRadius = 1.0f;
glm::vec3 canonical_root_vertex(int i);
std::array<glm::vec3, 6> canonical_root_face();
inline constexpr glm::vec3 kGrowthAxis{0.0f, 1.0f, 0.0f};

// Rotation by k·60° about the growth axis. It carries canonical root vertex i onto vertex
// (i + k) mod 6, so the rotated root face still matches a leaf face vertex to vertex.
glm::mat4 root_face_rotation(int k);

// Stretch along the growth axis only (the rule-chosen scale S of method §2). A uniform
// scale would shrink the root face and open the join.
glm::mat4 growth_stretch(float s);

// Inverse transpose of the linear part: how normals transform under m.
glm::mat3 normal_matrix(const glm::mat4& m);

// If the linear part of m is rotation × uniform positive scale, returns that scale, else
// a negative value. tolerance is relative.
float similarity_scale(const glm::mat4& m, float tolerance);

}  // namespace sylva::model
