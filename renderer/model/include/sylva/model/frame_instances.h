#pragma once
// FrameInstances: what the renderer draws each frame, recomputed by pose() every frame —
// instance records, joint palettes, leaf clouds, far trees — and the view it is culled for.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "sylva/model/animation.h"
#include "sylva/model/forest.h"
#include "sylva/model/growth.h"

namespace sylva::model {

// 64 bytes, std430-compatible (shaders/include/instance.glsl).
// InstanceData::tree_species: trees are numbered within 23 bits (8 388 607 a frame).
inline constexpr std::uint32_t kTreeIndexMask = 0x7fffffu;
inline constexpr std::uint32_t kTrunkBit = 0x800000u;

struct InstanceData {
    glm::vec4 rows[3];  // rows of the 3×4 world matrix M·F (a similarity)
    // Tree index + 1 in the low 23 bits, bit 23 set on the trunk's elements (branch order
    // 0: the ground-truth class "trunk"), species in the high 8.
    std::uint32_t tree_species = 0;
    std::uint32_t seed = 0;     // per-instance tile / variety seed
    std::uint32_t palette = 0;  // first joint of this instance in the palette
    float stretch = 1.0f;       // S of the element along its axis

    std::uint32_t tree() const { return tree_species & kTreeIndexMask; }
    bool trunk() const { return (tree_species & kTrunkBit) != 0; }
    std::uint32_t species() const { return tree_species >> 24; }
};
static_assert(sizeof(InstanceData) == 64);

// One joint's animation transform in the stretched element space, 32 bytes (std430).
struct JointPose {
    glm::vec4 rotation{0.0f, 0.0f, 0.0f, 1.0f};  // quaternion x, y, z, w
    glm::vec4 translation{0.0f};                 // xyz
};
static_assert(sizeof(JointPose) == 32);

// One leaf cloud at a foliage anchor, 32 bytes, std430 (shaders/include/foliage.glsl).
struct FoliageData {
    glm::vec4 centre_radius{0.0f};   // world centre (xyz) and radius in metres (w)
    std::uint32_t tree_species = 0;  // like InstanceData::tree_species
    std::uint32_t seed = 0;          // per-cloud variety seed
    std::uint32_t variant = 0;       // yaw variant: the cloud turned by variant · 90° about +y
    float tint = 1.0f;               // leaf colour multiplier
};
static_assert(sizeof(FoliageData) == 32);
inline constexpr std::uint32_t kFoliageYawVariants = 4;

// One far tree, 48 bytes, std430 (shaders/include/far_tree.glsl): where it stands, how tall,
// how far through the switch (its impostor covers the pixels whose dither is under `fade`),
// the sway of its top, which bake it wears.
struct FarTreeData {
    glm::vec4 base_yaw{0.0f};  // trunk base xyz (metres), yaw (radians)
    glm::vec4 size{0.0f};      // x height (metres), y fade (0..1), zw the top's sway along x, z (metres)
    glm::uvec4 meta{0u};       // x tree index + 1 | species << 24, y bake (species · representatives + k), z seed, w 1: casts a shadow
};
static_assert(sizeof(FarTreeData) == 48);

// One tree as the lighting sees it, 48 bytes, std430 (shaders/include/lighting.glsl,
// TreeData): its crown as a sphere around its leaf clouds (posed: it sways with them) and
// its trunk base. Shaders use it for crown-shaped foliage normals and for occlusion: the
// inside of a crown and the bottom of a trunk are darker. `lod.x` is the tree's fade in
// this view (far_trees.h): its elements keep the pixels whose dither is at least the fade.
struct TreeData {
    glm::vec4 crown{0.0f};  // world centre (xyz), radius in metres (w): the clouds' bounding sphere about their mean
    glm::vec4 base{0.0f};   // world position of the trunk base (xyz), trunk radius in metres (w)
    // x fade (0: elements only, 1: impostor only), y species index, z the crown radius at rest
    // (the forest floor: its litter does not sway)
    glm::vec4 lod{0.0f};
};
static_assert(sizeof(TreeData) == 48);

// An element instance's bounding sphere in the world (its element's rest-pose bounds,
// stretched and transformed, the radius widened by a quarter: wind bends an element a
// little past them) and its scale (metres per element unit). What view culling and the
// shadow casters test.
struct InstanceSphere {
    glm::vec3 centre{0.0f};
    float radius = 0.0f;
    float scale = 0.0f;
};
struct Element;
InstanceSphere instance_sphere(const Element& element, const InstanceData& record);

struct ElementRange {
    std::uint32_t first = 0;
    std::uint32_t count = 0;
};

// What FrameInstances::cull needs of the view. All thresholds in pixels of the projected
// element diameter (its root ring's diameter at its bounding sphere's distance).
struct LodView {
    glm::vec3 camera{0.0f};
    // World-space frustum planes (xyz normal pointing inside, w offset); cull by bounding
    // sphere against them when `frustum` is set.
    bool frustum = false;
    glm::vec4 planes[6]{};
    float focal_px = 0.0f;  // pixels per unit of tan(angle): height / (2·tan(fovy/2)); 0: no size rules
    // > 0: an orthographic view, every point sized as if this far away (focal_px /
    // ortho_distance pixels a metre); 0: sizes fall off with the distance from the camera.
    float ortho_distance = 0.0f;
    float lod_distance = 0.0f;  // metres: tessellation reach (≤ 0: nothing is near)
    float coarse_px = 0.0f;     // thinner than this: the coarse mesh (0: never)
    float cull_px = 0.0f;       // thinner than this: not drawn, a trunk's elements coarse instead (0: never)
    // Tree level of detail (far_trees.h): trees shorter on screen than tree_px pixels are
    // drawn as impostors, across tree_px · (1 ± tree_band) both ways (0: never).
    float tree_px = 0.0f;
    float tree_band = 0.25f;
};

struct PoseInput {
    std::span<const Tree> trees;
    std::span<const TreePlacement> placements;
    std::span<const RestPose> rest;  // empty: no rest-pose variety
    Wind wind;
    float time = 0.0f;
    // Threads posing the trees: 0, OpenMP's (the render worker); 1, the calling thread
    // alone (the service's request threads, which are many already). Same result either way.
    int threads = 0;
    // Trees that share growth: tree t is trees[prototype[t]] (and rest[prototype[t]]) at its
    // own placement; empty: tree t is trees[t].
    std::span<const std::uint32_t> prototype{};
    // With `partial`, only the trees listed in `posed` (ascending) are posed element by
    // element; every other tree's crown and base come from `rest_trees` (its TreeData at
    // rest, one per tree), and it has no records.
    bool partial = false;
    std::span<const std::uint32_t> posed{};
    std::span<const TreeData> rest_trees{};
    // Per tree, the representative its impostor wears (far_trees.h; select_trees()).
    std::span<const std::uint32_t> representative{};
    // Tree-level detail is on: rest_bounds_min/max() come from rest_trees (the same whichever
    // trees are posed); off, they are the element bounds.
    bool tree_lod = false;
};

// What the renderer draws each frame, recomputed by pose() every frame. Per element mesh, a
// contiguous run of compact per-instance records; per instance, its joint palette
// (animation transforms A_j). The topology transforms are recomputed as the chain of
// (animation transform of the leaf face's joint, building transform) pairs, so joins stay
// sealed under any pose (method §3):
//     F_child = F_p · A_joint(k)(p) · B'_k(p) · R(k·60°),   T_child = F_child · S_child
// where B'_k = S_p·B_k·S_p⁻¹ is the building transform of the stretched parent and the A_j
// are computed in the stretched element space. Linear in the number of elements, and no
// allocation once the buffers have grown to the forest's size.
class FrameInstances {
public:
    void pose(const ElementSet& elements, const PoseInput& input);

    const std::vector<InstanceData>& instances() const { return instances_; }
    const std::vector<JointPose>& palette() const { return palette_; }
    const std::vector<ElementRange>& ranges() const { return ranges_; }  // one per element
    // Leaf clouds at the trees' foliage anchors, following the pose: each anchor moves with
    // its element's joint, the cloud's centre pushed out along the anchor normal by half
    // its radius (clouds hang on the branch, not around its core).
    const std::vector<FoliageData>& foliage() const { return foliage_; }
    // Per tree (indexed by tree index, i.e. InstanceData::tree() − 1), posed.
    const std::vector<TreeData>& tree_data() const { return tree_data_; }
    // Level of detail and culling, per instance per frame (see LodView). Reorders each
    // element's run of records into [near | far | coarse | culled]: near instances (any
    // part nearer than lod_distance: the tessellation pipeline), far ones (the plain
    // pipeline, full mesh), coarse ones (the element's simplified mesh) and culled ones
    // (outside the view frustum, or thinner on screen than cull_px and not the trunk: not
    // drawn; a trunk that thin takes the coarse mesh, so no crown floats). The culled
    // records keep their palettes, so foliage anchors stay where they were. No allocation
    // once the buffers have grown.
    void cull(const ElementSet& elements, const LodView& view);
    // Tree level of detail for one view (call before cull()): each tree's fade in it
    // (tree_data()[t].lod.x; 1 for a tree not posed), and the far trees' records: every tree
    // with a fade above 0 whose crown is in the view, swaying with the pose's wind. No
    // allocation once the buffers have grown.
    void select_trees(const PoseInput& input, const LodView& view);
    // Nearest first; the first far_exact() of them (taller on screen than kFarFlatPx) are drawn
    // with their baked depth, the rest as flat cards at their centre.
    const std::vector<FarTreeData>& far_trees() const { return far_trees_; }
    std::uint32_t far_exact() const { return far_exact_; }
    static constexpr float kFarFlatPx = 64.0f;
    // Trees posed element by element by the last pose().
    std::uint32_t posed_trees() const { return posed_count_; }
    const std::vector<ElementRange>& near_ranges() const { return near_; }
    const std::vector<ElementRange>& far_ranges() const { return far_; }
    const std::vector<ElementRange>& coarse_ranges() const { return coarse_; }
    std::uint32_t culled() const { return culled_; }
    std::uint32_t trees() const { return trees_; }
    // World-space bounds of the instanced geometry (element mesh bounds, transformed), and of
    // the trees not posed (their crowns and bases at rest).
    glm::vec3 bounds_min() const { return bounds_min_; }
    glm::vec3 bounds_max() const { return bounds_max_; }
    // Bounds of every tree's crown and base at rest (PoseInput::rest_trees; the element
    // bounds when none were given): the same whichever trees are posed, so what depends on
    // them (the shadow cascades) is too.
    glm::vec3 rest_bounds_min() const { return rest_min_; }
    glm::vec3 rest_bounds_max() const { return rest_max_; }

    // Writes the records of `previous` (a pose of the same forest, another time) in this
    // frame's record order to out[0 … instances().size()), for the motion channel; this
    // frame's own records when the two are not poses of one forest.
    void align_previous(const FrameInstances& previous, InstanceData* out) const;

    // Index of tree t's instance i in instances() (records are grouped by element).
    std::uint32_t record_of(std::size_t tree, std::size_t instance) const { return record_index_[tree_base_[tree] + instance]; }

private:
    struct PoseScratch {
        std::vector<glm::mat4> frames;  // each instance's frame F, for its children
        glm::vec3 lo{0.0f}, hi{0.0f};   // bounds of what this thread posed
    };
    void pose_tree(const ElementSet& elements, const PoseInput& input, std::size_t tree, PoseScratch& scratch);
    // Each element's joints, what posing takes from them every frame (made once a pose()):
    // the rotation of the joint transform and how far the joint's part reaches.
    struct JointConstants {
        glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
        float reach = 0.0f;
    };
    std::vector<JointConstants> joint_constants_;
    std::vector<std::uint32_t> element_joint_base_;  // per element: its first in joint_constants_

    std::vector<InstanceData> instances_;
    std::vector<JointPose> palette_;
    std::vector<ElementRange> ranges_;
    std::vector<FoliageData> foliage_;
    std::vector<TreeData> tree_data_;
    std::vector<FarTreeData> far_trees_, far_scratch_;
    std::vector<std::pair<float, std::uint32_t>> far_order_;
    std::uint32_t far_exact_ = 0;
    std::vector<TreeData> posed_tree_data_;  // the pose's own crowns (select_trees() swaps in the rest ones for trees drawn whole)
    glm::vec3 rest_min_{0.0f}, rest_max_{0.0f};
    std::vector<std::uint8_t> posed_;  // per tree: posed by elements
    std::vector<std::uint32_t> pose_order_;
    std::uint32_t posed_count_ = 0;
    std::vector<std::uint32_t> tree_cursor_;              // tree × element: next record
    std::vector<std::uint32_t> joint_base_, cloud_base_;  // per tree: first joint, first cloud
    std::vector<PoseScratch> scratch_threads_;
    std::vector<std::uint32_t> record_index_;
    std::vector<std::uint32_t> record_owner_;  // record → tree_base + instance
    std::vector<ElementRange> near_, far_, coarse_;
    std::vector<std::uint8_t> lod_class_;
    std::uint32_t culled_ = 0;
    bool sorted_ = false;  // cull() has reordered the records since the last pose()
    std::vector<InstanceData> scratch_;
    std::vector<std::uint32_t> scratch_owner_;
    std::vector<std::uint32_t> tree_base_;
    std::uint32_t trees_ = 0;
    glm::vec3 bounds_min_{0.0f};
    glm::vec3 bounds_max_{0.0f};
};

// CPU reference of the vertex shader's skinning: the world position and normal of vertex v
// of `element` drawn with `record` and `palette`.
glm::vec3 skinned_position(const Element& element, const InstanceData& record, const JointPose* palette, std::uint32_t v);
glm::vec3 skinned_normal(const Element& element, const InstanceData& record, const JointPose* palette, std::uint32_t v);

}  // namespace sylva::model
