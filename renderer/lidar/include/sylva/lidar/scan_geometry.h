#pragma once
// ScanGeometry: the posed forest as rays see it, for LiDAR. The same surfaces the renderer
// draws, in Intel Embree's scenes on the CPU: every element instance's mesh skinned by its
// joint palette into world triangles (the full quad mesh, tessellation aside), the leaf
// cloud's triangles instanced at every cloud — one Embree instance a cloud, as the renderer
// instances it — with the leaf texture's alpha test in an intersection filter, and the
// terrain's grid triangles (with flat skirts beyond it, as the ground pass continues it).
#include <cstdint>
#include <memory>

#include <glm/glm.hpp>

#include "sylva/model/element_set.h"
#include "sylva/model/frame_instances.h"
#include "sylva/model/leaf_cloud.h"
#include "sylva/model/rule_set.h"
#include "sylva/model/terrain.h"

namespace sylva::lidar {

// What a surface is, numbered as the image's class channel (frame::SemanticClass).
enum class SurfaceClass : std::uint8_t { None = 0, Ground = 1, Trunk = 2, Branch = 3, Foliage = 4 };

// Diffuse reflectance at the scanner's near-infrared wavelength (about 1 µm): soil and
// litter 0.25, bark 0.35, leaves and needles 0.45 (typical values of the literature; the
// intensity is reflectance × cos(incidence) over the beam).
float reflectance(SurfaceClass c);

struct Surface {
    float t = 0.0f;             // along the ray, metres
    glm::vec3 normal{0.0f};     // unit, world, facing the ray
    std::uint32_t tree = 0;     // tree index + 1 (0: the ground)
    std::uint32_t species = 0;  // species index + 1 (0: none)
    SurfaceClass surface = SurfaceClass::None;
};

struct GeometryStats {
    std::uint64_t wood_triangles = 0;    // the elements' skinned triangles
    std::uint64_t clouds = 0;            // leaf-cloud instances
    std::uint64_t cloud_triangles = 0;   // of the one cloud mesh
    std::uint64_t ground_triangles = 0;  // the terrain's, skirts included
    double skin_ms = 0.0;                // skinning the elements
    double build_ms = 0.0;               // Embree's BVH builds
    std::uint64_t bytes = 0;             // the triangles' buffers (Embree's BVH not counted)
};

// Limits: the skinned triangles of one scan (about 64 bytes each with Embree's BVH).
inline constexpr std::uint64_t kMaxWoodTriangles = 60'000'000;

class ScanGeometry {
public:
    // `frame` is posed (FrameInstances::pose) with every tree to scan; its foliage() gives the
    // clouds. `foliage` may be null (no leaves). Throws std::runtime_error on an Embree error
    // and std::length_error over kMaxWoodTriangles.
    ScanGeometry(const model::ElementSet& elements, const model::SpeciesLibrary& species, const model::Foliage* foliage,
                 const model::FrameInstances& frame, const model::Terrain& terrain);
    ~ScanGeometry();
    ScanGeometry(const ScanGeometry&) = delete;
    ScanGeometry& operator=(const ScanGeometry&) = delete;

    // The nearest surface along origin + t·dir (dir unit) with t in (0, t_max]; false when
    // none. Thread-safe.
    bool intersect(const glm::vec3& origin, const glm::vec3& dir, float t_max, Surface& out) const;
    const GeometryStats& stats() const;

    // The wood triangles that skinning gives a posed frame (what kMaxWoodTriangles bounds).
    static std::uint64_t wood_triangles(const model::ElementSet& elements, const model::FrameInstances& frame);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace sylva::lidar
