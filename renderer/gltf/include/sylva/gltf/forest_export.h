#pragma once
// The forest itself as glTF 2.0 binary (output.format glb, POST /v1/export, `sylva export`):
// every tree where it stands, with the scene's bark and leaves, the terrain, the camera and
// the sun, optionally with its wind. What is shared and how:
//   - Trees that share growth (forests over model::kUniqueTreeLimit trees grow
//     model::kRepresentativesPerSpecies representatives a species) are one mesh each,
//     placed with EXT_mesh_gpu_instancing (one node a representative, a translation,
//     rotation and scale an instance): the renderer's whole-tree instancing.
//   - Every leaf cloud of the trees grown one by one is an instance of the one cloud mesh
//     (a node a species, EXT_mesh_gpu_instancing), placed exactly as leaves.vert places it.
//   - The elements' meshes are skinned into each tree's bark mesh: each element instance has
//     its own joint palette (rest-pose variety, wind) with blended weights, which the
//     extension's rigid per-instance transforms cannot express.
//   - Animated (output.frames > 1, output.gltf.animation): the trees nearest the camera,
//     up to kMaxAnimatedJoints, are skinned meshes whose joints are their elements' joints
//     (the method's skeletons: joint j of a record at the record's world similarity · A_j,
//     its inverse bind matrix the record's stretch), their leaf clouds nodes of the shared
//     cloud mesh; joints and clouds have translation and rotation channels over the
//     frames, sampled from the same poses the renderer draws.
//   - flat (output.gltf.flat): no extension; every tree and every leaf cloud is a node
//     (meshes still shared between nodes).
#include <cstdint>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "sylva/model/element_set.h"
#include "sylva/model/leaf_cloud.h"
#include "sylva/model/rule_set.h"
#include "sylva/scene/forest_builder.h"
#include "sylva/scene/scene.h"
#include "sylva/texture/bark_library.h"

namespace sylva::gltf {

// Limits: the joints and leaf clouds of the animated trees together (each a node with two
// animation channels, about 600 bytes of the file's JSON besides its keyframes).
inline constexpr std::uint32_t kMaxAnimatedJoints = 40'000;
// The terrain's mesh: its height grid, every k-th sample so that neither side has more.
inline constexpr std::uint32_t kMaxTerrainSide = 513;

struct ForestSource {
    const model::ElementSet& elements;
    const model::SpeciesLibrary& species;
    const scene::Forest& forest;
    const scene::SceneSpec& spec;
    std::span<const scene::CameraMatrices> cameras;  // every view (the first is the file's default camera); not empty
    const model::Foliage* foliage = nullptr;         // null: no leaves
    const texture::BarkLibrary* bark = nullptr;      // null or empty: bark of the species' colour
    int bark_config = 0;                             // the tile configuration (BarkLibrary::configs)
    int bark_exemplar = -1;                          // ≥ 0: every species wears this exemplar
    // Per placement, the tree's truth for its node's extras (frame::tree_truth); may be empty.
    std::span<const nlohmann::json> truth{};
};

struct ExportStats {
    std::uint32_t trees = 0;
    std::uint32_t tree_meshes = 0;      // distinct static tree meshes
    std::uint32_t tree_instances = 0;   // EXT_mesh_gpu_instancing instances of tree meshes
    std::uint64_t cloud_instances = 0;  // EXT_mesh_gpu_instancing instances of the cloud mesh
    std::uint64_t cloud_nodes = 0;      // clouds as nodes of their own (flat, animated trees)
    std::uint32_t animated_trees = 0;
    std::uint32_t joints = 0;
    std::uint32_t frames = 1;
    std::uint32_t nodes = 0;
    std::uint64_t triangles = 0;  // of the meshes stored (not of the instances)
    std::uint64_t bytes = 0;
    double pose_ms = 0.0, build_ms = 0.0, write_ms = 0.0;
    bool instanced = true;
};

// The file's size as export_forest will make it, within a few per cent, from the counts
// alone (nothing is posed or built): what the output.gltf.max_mb admission compares.
std::uint64_t estimate_bytes(const model::ElementSet& elements, const scene::Forest& forest, const scene::SceneSpec& spec,
                             const scene::CameraMatrices& camera, std::uint32_t cloud_vertices, std::uint32_t cloud_triangles);

struct ExportedForest {
    std::vector<std::uint8_t> glb;
    ExportStats stats;
};

// Throws std::runtime_error when the container cannot be written.
ExportedForest export_forest(const ForestSource& source);

}  // namespace sylva::gltf
