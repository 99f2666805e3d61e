#pragma once
// Ground truth for training data, from a frame as it was drawn: per-pixel channels, the
// camera, per tree its measurements and boxes, and COCO instance annotations. No Vulkan:
// it reads RenderedImage, the forest and the posed frame.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "sylva/frame/rendered_image.h"
#include "sylva/model/element_set.h"
#include "sylva/model/frame_instances.h"
#include "sylva/model/rule_set.h"
#include "sylva/model/tree_measure.h"
#include "sylva/scene/forest_builder.h"
#include "sylva/scene/scene.h"

namespace sylva::frame {

// The id target's bits (shaders: branch.frag, leaves.frag, impostor.frag).
inline constexpr std::uint32_t kIdTreeMask = 0x7fffffu;          // tree index + 1 (0: ground, sky)
inline constexpr std::uint32_t kIdFoliageBit = 0x80000000u;      // leaves, leaf clouds
inline constexpr std::uint32_t kIdTrunkBit = 0x40000000u;        // the trunk's elements (branch order 0)
inline constexpr std::uint32_t kIdUndergrowthBit = 0x20000000u;  // undergrowth (no tree: shaders/undergrowth.frag)

enum class SemanticClass : std::uint8_t { Sky = 0, Ground = 1, Trunk = 2, Branch = 3, Foliage = 4, Undergrowth = 5 };
inline constexpr const char* kSemanticNames[] = {"sky", "ground", "trunk", "branch", "foliage", "undergrowth"};
SemanticClass semantic_class(std::uint32_t id, float depth);

// A camera in both conventions, OpenCV (K, R, t) and OpenGL (view, projection).
// OpenCV: x right, y down, z forward; pixel (0, 0) is the centre of the top-left pixel.
// A pinhole projects a world point X to K (R X + t); a fisheye is OpenCV's fisheye model
// (equidistant, k1 … k4 = 0): (x, y, z) = R X + t, θ = atan2(√(x² + y²), z), pixel
// K (θ·x/√(x² + y²), θ·y/√(x² + y²), 1); an orthographic camera projects to K (x, y, 1),
// K's focal lengths in pixels per metre. OpenGL: the view matrix (camera looks along −z,
// y up) and the projection to clip space with depth in [−1, 1] and y up (none for a
// fisheye); matrices row-major in JSON.
struct CameraModel {
    scene::Projection kind = scene::Projection::Perspective;
    glm::dmat3 K{1.0};
    glm::dmat3 R{1.0};
    glm::dvec3 t{0.0};
    glm::dmat4 view{1.0};
    glm::dmat4 projection{1.0};
    std::uint32_t width = 0, height = 0;
    // Pixel coordinates (OpenCV) of a world point, and its depth along the view axis
    // (a fisheye's pixel of a point behind the camera is meaningless: depth ≤ 0).
    glm::dvec2 project(const glm::dvec3& world, double* depth = nullptr) const;
};
CameraModel camera_model(const scene::CameraMatrices& camera, const scene::SceneSpec::Camera& spec, std::uint32_t width,
                         std::uint32_t height);

// A fisheye's image outside its circle (pixel centres farther than circle_radius_px from
// the image's centre): transparent black colour (rgba8, rgba_half), depth +inf, id, normal
// and motion 0, whatever the device drew there (its triangles are straight, the circle is
// not). Nothing for other projections.
void mask_outside_image_circle(const scene::Lens& lens, RenderedImage& img);

// Per-pixel channels derived from a frame's aux outputs (img.has_aux), row 0 at the top:
// made from the id and normal targets (semantic class, species, camera-space normal).
struct DerivedChannels {
    std::vector<std::uint32_t> id;       // tree index + 1, bits cleared (0: ground, sky)
    std::vector<std::uint32_t> cls;      // SemanticClass
    std::vector<std::uint32_t> species;  // species index + 1 (the asset set's order; 0: no tree)
    std::vector<std::uint16_t> normal;   // camera-space normal (OpenCV axes), half floats, xyz interleaved
};
// `tree_species`: species index of each tree (placement order).
DerivedChannels derive_channels(const RenderedImage& img, const std::vector<int>& tree_species, const CameraModel& camera);

// One tree in one view, from the id channel: its 2D box and visible pixels.
struct TreeInView {
    std::uint64_t pixels = 0;
    std::array<std::uint32_t, 4> box{0, 0, 0, 0};  // x0, y0, x1, y1: inclusive pixel bounds (pixels > 0)
};
std::vector<TreeInView> trees_in_view(const std::vector<std::uint32_t>& id, std::uint32_t width, std::uint32_t height, std::size_t trees);

// Each tree's measurements from its grown structure (model::measure_tree: at rest, still
// air), in parallel; once a forest, whatever the views.
std::vector<model::TreeDimensions> measure_forest(const scene::Forest& forest, const model::ElementSet& elements,
                                                  const model::SpeciesLibrary& species, float cloud_radius);

// Each tree's world (3D) box as posed in `frame` (element bounds and leaf clouds).
struct Box3 {
    glm::vec3 min{0.0f}, max{0.0f};
};
std::vector<Box3> tree_boxes(const model::FrameInstances& frame, const model::ElementSet& elements, float cloud_radius);

// Everything the metadata of one view needs.
struct ViewContext {
    std::uint32_t frame = 0, view = 0;
    float time = 0.0f;
    const scene::SceneSpec* spec = nullptr;
    const scene::Forest* forest = nullptr;
    const model::SpeciesLibrary* species = nullptr;
    const std::vector<model::TreeDimensions>* dimensions = nullptr;
    const std::vector<Box3>* boxes = nullptr;
    CameraModel camera;
    model::LodView lod;                                    // the view's level-of-detail settings in force
    std::string foliage;                                   // how leaves were drawn
    const std::vector<std::uint32_t>* coverage = nullptr;  // RenderedImage::coverage of the view
    std::uint64_t coverage_overflow = 0;
};
// The view's JSON metadata (docs/training-data.md): camera, light, level of detail, and per tree.
// One tree's truth as every output writes it — the bundle's metadata, the scan's truth, the
// glTF nodes' extras: id (its index + 1, as the id channel), species and its index + 1,
// trunk-base position (in the output's axes), suppressed, and with `d` its measured height,
// dbh, crown width and base, and leaf area.
nlohmann::json tree_truth(const scene::Forest& forest, std::size_t t, const model::SpeciesLibrary& species, const model::TreeDimensions* d,
                          const glm::vec3& position);

nlohmann::json view_metadata(const ViewContext& view, const std::vector<TreeInView>& in_view);
// COCO instance annotations of the view: one image, one annotation per visible tree (its
// species as category, mask as uncompressed column-major RLE, bbox [x, y, w, h], area).
nlohmann::json coco_annotations(const ViewContext& view, const DerivedChannels& ch, const std::vector<TreeInView>& in_view);

}  // namespace sylva::frame
