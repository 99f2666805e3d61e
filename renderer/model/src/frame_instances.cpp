// Per-frame posing of every element instance, the joint palette, leaf clouds, and LOD
// culling into near / far / coarse ranges (see frame_instances.h).
#include "sylva/model/frame_instances.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "sylva/model/far_trees.h"
#include "sylva/model/geometry.h"
#include "sylva/model/prng.h"

namespace sylva::model {

namespace {

RigidTransform from_pose(const JointPose& p) {
    return {glm::quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z), glm::vec3(p.translation)};
}

JointPose to_pose(const RigidTransform& r) {
    return {glm::vec4(r.rotation.x, r.rotation.y, r.rotation.z, r.rotation.w), glm::vec4(r.translation, 0.0f)};
}

// Rotation part of a similarity.
glm::quat rotation_of(const glm::mat4& m) {
    glm::mat3 r(m);
    r[0] = glm::normalize(r[0]);
    r[1] = glm::normalize(r[1]);
    r[2] = glm::normalize(r[2]);
    return glm::normalize(glm::quat_cast(r));
}

// S(s) · B · S(1/s) · R(k·60°) (growth_stretch, root_face_rotation): how a child sits on its
// parent's leaf face B, in the parent's stretched space. The same products without them:
// the stretches scale B's row 1 and column 1, and R turns columns 0 and 2.
glm::mat4 attachment(const glm::mat4& b, float s, int k) {
    glm::mat4 x = b;
    for (int c = 0; c < 4; ++c) x[c][1] *= s;
    x[1] *= 1.0f / s;
    const glm::mat4 r = root_face_rotation(k);
    const glm::vec4 c0 = x[0] * r[0][0] + x[2] * r[0][2], c2 = x[0] * r[2][0] + x[2] * r[2][2];
    x[0] = c0;
    x[2] = c2;
    return x;
}

// How far joint j's part of the element reaches, in model units: to the leaf face it
// carries, else to its first child joint, else to the element's top.
float reach(const Element& e, std::size_t j) {
    const glm::vec3 p(e.joints[j].joint_transform[3]);
    for (const auto& f : e.leaf_faces)
        if (f.joint == j) return glm::length(f.centre - p);
    for (const auto& c : e.joints)
        if (c.parent == static_cast<int>(j)) return std::max(0.1f, glm::length(glm::vec3(c.joint_transform[3]) - p));
    return std::max(0.1f, e.bounds_max.y - p.y);
}

}  // namespace

void FrameInstances::pose(const ElementSet& elements, const PoseInput& in) {
    const std::size_t N = in.placements.size();
    const std::size_t E = elements.size();
    auto proto = [&](std::size_t t) -> std::size_t { return in.prototype.empty() ? t : in.prototype[t]; };
    ranges_.assign(E, ElementRange{});
    tree_base_.resize(N);
    joint_base_.resize(N);
    cloud_base_.resize(N);
    tree_cursor_.assign(N * E, 0);
    posed_.assign(N, in.partial ? 0 : 1);
    if (in.partial)
        for (const std::uint32_t t : in.posed)
            if (t < N) posed_[t] = 1;
    pose_order_.clear();
    std::size_t total = 0, joints = 0, clouds = 0, largest = 0;
    for (std::size_t t = 0; t < N; ++t) {
        tree_base_[t] = static_cast<std::uint32_t>(total);
        joint_base_[t] = static_cast<std::uint32_t>(joints);
        cloud_base_[t] = static_cast<std::uint32_t>(clouds);
        if (!posed_[t]) continue;
        pose_order_.push_back(static_cast<std::uint32_t>(t));
        const Tree& tree = in.trees[proto(t)];
        largest = std::max(largest, tree.instances.size());
        total += tree.instances.size();
        clouds += tree.foliage.size();
        for (const auto& i : tree.instances) {
            ++tree_cursor_[t * E + i.element];
            joints += elements[i.element].joints.size();
        }
    }
    posed_count_ = static_cast<std::uint32_t>(pose_order_.size());
    element_joint_base_.resize(E);
    joint_constants_.clear();
    for (std::size_t e = 0; e < E; ++e) {
        element_joint_base_[e] = static_cast<std::uint32_t>(joint_constants_.size());
        for (std::size_t j = 0; j < elements[e].joints.size(); ++j)
            joint_constants_.push_back({rotation_of(elements[e].joints[j].joint_transform), reach(elements[e], j)});
    }
    // Records are grouped by element, trees in order within each group: tree t's first
    // record of element e follows every earlier tree's.
    std::uint32_t first = 0;
    for (std::size_t e = 0; e < E; ++e) {
        ranges_[e].first = first;
        for (const std::uint32_t t : pose_order_) {
            const std::uint32_t n = tree_cursor_[t * E + e];
            tree_cursor_[t * E + e] = first;
            first += n;
            ranges_[e].count += n;
        }
    }
    instances_.resize(total);
    record_index_.resize(total);
    record_owner_.resize(total);
    palette_.resize(joints);
    foliage_.resize(clouds);
    tree_data_.resize(N);
    trees_ = static_cast<std::uint32_t>(N);

    // Trees are independent: posed in parallel (OpenMP; its threads persist, so no
    // allocation after the first frame), each thread with its own scratch and bounds.
    const int threads = pose_order_.size() < 16 ? 1 : in.threads > 0 ? in.threads : std::max(1, omp_get_max_threads());
    if (scratch_threads_.size() < std::size_t(threads)) scratch_threads_.resize(std::size_t(threads));
    for (auto& sc : scratch_threads_) {
        if (sc.frames.size() < largest) sc.frames.resize(largest);
        sc.lo = glm::vec3(std::numeric_limits<float>::max());
        sc.hi = glm::vec3(std::numeric_limits<float>::lowest());
    }
    const auto tree_count = static_cast<std::int64_t>(pose_order_.size());
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads) if (threads > 1)
    for (std::int64_t i = 0; i < tree_count; ++i)
        pose_tree(elements, in, pose_order_[std::size_t(i)], scratch_threads_[std::size_t(omp_get_thread_num())]);
    glm::vec3 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
    for (const auto& sc : scratch_threads_) {
        lo = glm::min(lo, sc.lo);
        hi = glm::max(hi, sc.hi);
    }
    // The trees not posed: their crowns and trunk bases at rest, drawn by their impostors.
    bool any = total > 0;
    for (std::size_t t = 0; t < N; ++t) {
        if (posed_[t]) continue;
        TreeData& td = tree_data_[t];
        td = t < in.rest_trees.size() ? in.rest_trees[t]
                                      : TreeData{glm::vec4(in.placements[t].position, 1e-3f), glm::vec4(in.placements[t].position, 0.0f)};
        td.lod = glm::vec4(1.0f, float(in.placements[t].species), td.crown.w, 0.0f);
        extend_by_crown(td, lo, hi);
        any = true;
    }
    bounds_min_ = any ? lo : glm::vec3(0.0f);
    bounds_max_ = any ? hi : glm::vec3(0.0f);
    rest_min_ = bounds_min_;
    rest_max_ = bounds_max_;
    if (in.tree_lod && in.rest_trees.size() >= N && N > 0) {
        glm::vec3 rl(std::numeric_limits<float>::max()), rh(std::numeric_limits<float>::lowest());
        for (std::size_t t = 0; t < N; ++t) extend_by_crown(in.rest_trees[t], rl, rh);
        rest_min_ = rl;
        rest_max_ = rh;
    }
    posed_tree_data_ = tree_data_;
    far_trees_.clear();
    near_.assign(ranges_.size(), ElementRange{});
    far_ = ranges_;
    coarse_.assign(ranges_.size(), ElementRange{});
    culled_ = 0;
    sorted_ = false;
}

void FrameInstances::select_trees(const PoseInput& in, const LodView& view) {
    far_trees_.clear();
    const std::size_t N = std::min<std::size_t>(trees_, in.placements.size());
    const bool windy = in.wind.strength > 0.0f;
    const glm::vec2 wind_dir = windy ? glm::normalize(in.wind.direction) : glm::vec2(0.0f);
    for (std::size_t t = 0; t < N; ++t) {
        TreeData& td = tree_data_[t];
        const TreePlacement& p = in.placements[t];
        const TreeData& rest = t < in.rest_trees.size() ? in.rest_trees[t] : posed_tree_data_[t];
        float fade = posed_[t] ? tree_fade(rest, p.height_m, view) : 1.0f;
        // A tree drawn whole is its rest crown, posed or not (so a view draws the same
        // whichever other views had it posed).
        td = fade >= 1.0f ? rest : posed_tree_data_[t];
        td.lod = glm::vec4(fade, float(p.species), rest.crown.w, 0.0f);
        if (fade <= 0.0f || !tree_in_view(rest, p.height_m, view)) continue;
        FarTreeData f;
        f.base_yaw = glm::vec4(p.position, p.yaw);
        glm::vec2 sway(0.0f);
        if (windy) {
            // The whole tree leans with the wind at its stem's own phase: the top's offset.
            const float a =
                wind_angle(in.wind, in.time, glm::radians(2.5f), rest.base.w, p.height_m, static_cast<std::uint32_t>(p.seed), p.position);
            sway = wind_dir * (p.height_m * std::sin(a));
        }
        f.size = glm::vec4(p.height_m, fade, sway.x, sway.y);
        const std::uint32_t k = t < in.representative.size() ? in.representative[t] : representative_of(p.seed);
        f.meta = glm::uvec4(static_cast<std::uint32_t>(t + 1) | (static_cast<std::uint32_t>(p.species) << 24),
                            static_cast<std::uint32_t>(p.species) * kRepresentativesPerSpecies + k,
                            static_cast<std::uint32_t>(p.seed ^ (p.seed >> 32)), fade >= 0.5f ? 1u : 0u);
        far_trees_.push_back(f);
    }
    // Front to back: nearer trees hide farther ones before they are shaded; the ones tall
    // on screen (baked depth) first.
    far_order_.resize(far_trees_.size());
    far_exact_ = 0;
    for (std::uint32_t i = 0; i < far_order_.size(); ++i) {
        const glm::vec3 d = glm::vec3(far_trees_[i].base_yaw) - view.camera;
        const float d2 = glm::dot(d, d);
        const float h = far_trees_[i].size.x;
        const float size_d2 = view.ortho_distance > 0.0f ? view.ortho_distance * view.ortho_distance : d2;
        const bool exact = view.focal_px <= 0.0f || h * h * view.focal_px * view.focal_px >= kFarFlatPx * kFarFlatPx * size_d2;
        far_exact_ += exact;
        far_order_[i] = {exact ? -d2 - 1.0f : d2, i};  // exact ones marked by a negative key
    }
    const auto split = std::partition(far_order_.begin(), far_order_.end(), [](const auto& o) { return o.first < 0.0f; });
    std::sort(far_order_.begin(), split,
              [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
    std::sort(split, far_order_.end());
    far_scratch_.resize(far_trees_.size());
    for (std::size_t i = 0; i < far_order_.size(); ++i) far_scratch_[i] = far_trees_[far_order_[i].second];
    far_trees_.swap(far_scratch_);
}

void FrameInstances::pose_tree(const ElementSet& elements, const PoseInput& in, std::size_t t, PoseScratch& scratch) {
    const auto& trees = in.trees;
    std::uint32_t* cursor = &tree_cursor_[t * elements.size()];
    std::uint32_t next_joint = joint_base_[t];
    std::size_t next_cloud = cloud_base_[t];
    glm::vec3& lo = scratch.lo;
    glm::vec3& hi = scratch.hi;
    const bool windy = in.wind.strength > 0.0f;
    const glm::vec3 wind_dir(in.wind.direction.x, 0.0f, in.wind.direction.y);
    const glm::vec3 bend_axis = windy ? glm::normalize(glm::cross(kGrowthAxis, wind_dir)) : glm::vec3(1, 0, 0);
    const std::size_t proto = in.prototype.empty() ? t : in.prototype[t];
    const Tree& tree = trees[proto];
    const glm::mat4 m = model_transform(in.placements[t], tree);
    const float metres = in.placements[t].scale * tree.trunk_radius_m;
    const RestPose* rest = in.rest.empty() ? nullptr : &in.rest[proto];
    std::vector<glm::mat4>& frames = scratch.frames;  // sized for the largest tree by pose()
    glm::vec3 tree_lo(std::numeric_limits<float>::max()), tree_hi(std::numeric_limits<float>::lowest());
    for (std::size_t i = 0; i < tree.instances.size(); ++i) {
        const ElementInstance& inst = tree.instances[i];
        const Element& e = elements[inst.element];
        glm::mat4 f(1.0f);
        if (inst.parent >= 0) {
            const auto p = static_cast<std::size_t>(inst.parent);
            const ElementInstance& pi = tree.instances[p];
            const Element& pe = elements[pi.element];
            const std::uint32_t jk = pe.leaf_faces[inst.parent_face].joint;
            const InstanceData& prec = instances_[record_index_[tree_base_[t] + p]];
            const RigidTransform a = from_pose(palette_[prec.palette + jk]);
            f = frames[p] * a.matrix() * attachment(pe.building_transforms[inst.parent_face], pi.stretch, inst.rotation);
        }
        frames[i] = f;
        const glm::mat4 w = m * f;
        const glm::quat w_rot = windy ? rotation_of(w) : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);  // only the wind needs it
        const float f_scale = glm::length(glm::vec3(f[0]));
        const float radius_m = metres * f_scale;

        // Joint palette: A_j = A_parent · (J'_j R_j J'_j⁻¹) in the stretched space.
        const std::uint32_t base = next_joint;
        next_joint += static_cast<std::uint32_t>(e.joints.size());
        for (std::size_t j = 0; j < e.joints.size(); ++j) {
            const Joint& joint = e.joints[j];
            glm::quat r = rest ? rest->rotations[rest->joint_base[i] + j] : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
            const glm::vec3 pj(joint.joint_transform[3].x, joint.joint_transform[3].y * inst.stretch, joint.joint_transform[3].z);
            const JointConstants& jc = joint_constants_[element_joint_base_[inst.element] + j];
            const glm::quat rj = jc.rotation;
            if (windy && joint.parent >= 0 && joint.max_bend_deg > 0.0f) {
                const glm::vec3 world_pos = glm::vec3(w * glm::vec4(pj, 1.0f));
                const float segment_m = jc.reach * inst.stretch * metres * f_scale;
                float angle =
                    wind_angle(in.wind, in.time, glm::radians(joint.max_bend_deg), radius_m, segment_m,
                               static_cast<std::uint32_t>(inst.seed >> 7) + static_cast<std::uint32_t>(j) * 0x9e3779b9u, world_pos);
                // The push falls off as the branch turns into the wind (drag torque ∝ sin φ
                // between branch and wind), and no joint turns it past the wind: chains of
                // many joints lean over, they never curl.
                const glm::quat parent_rot =
                    joint.parent >= 0 ? glm::quat(palette_[base + joint.parent].rotation.w, palette_[base + joint.parent].rotation.x,
                                                  palette_[base + joint.parent].rotation.y, palette_[base + joint.parent].rotation.z)
                                      : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
                const glm::vec3 axis_world = glm::normalize(w_rot * (parent_rot * (rj * (r * kGrowthAxis))));
                const float cos_phi = std::clamp(glm::dot(axis_world, wind_dir), -1.0f, 1.0f);
                const float phi = std::acos(cos_phi);
                angle = std::clamp(angle * std::sqrt(1.0f - cos_phi * cos_phi), -0.5f * phi, 0.5f * phi);  // sin φ
                const glm::vec3 axis_joint = glm::inverse(w_rot * rj) * bend_axis;
                r = r * glm::angleAxis(angle, axis_joint);
            }
            const glm::quat q = rj * r * glm::inverse(rj);
            const RigidTransform local{q, pj - q * pj};
            const RigidTransform a =
                joint.parent >= 0 ? from_pose(palette_[base + static_cast<std::uint32_t>(joint.parent)]) * local : local;
            palette_[base + j] = to_pose(a);
        }

        const std::uint32_t rec = cursor[inst.element]++;
        record_index_[tree_base_[t] + i] = rec;
        record_owner_[rec] = tree_base_[t] + static_cast<std::uint32_t>(i);
        InstanceData& d = instances_[rec];
        for (int row = 0; row < 3; ++row) d.rows[row] = glm::vec4(w[0][row], w[1][row], w[2][row], w[3][row]);
        d.tree_species =
            static_cast<std::uint32_t>(t + 1) | (static_cast<std::uint32_t>(tree.species) << 24) | (inst.order == 0 ? kTrunkBit : 0u);
        d.seed = static_cast<std::uint32_t>(inst.seed ^ (inst.seed >> 32));
        d.palette = base;
        d.stretch = inst.stretch;
        // The bounds' eight corners under w · S(stretch): the lowest corner's image plus, per
        // axis, the edge's image where it lowers (raises) a coordinate.
        const glm::vec3 corner = glm::vec3(w * glm::vec4(e.bounds_min.x, e.bounds_min.y * inst.stretch, e.bounds_min.z, 1.0f));
        const glm::vec3 size = e.bounds_max - e.bounds_min;
        const glm::vec3 ex = glm::vec3(w[0]) * size.x, ey = glm::vec3(w[1]) * (size.y * inst.stretch), ez = glm::vec3(w[2]) * size.z;
        const glm::vec3 zero(0.0f);
        tree_lo = glm::min(tree_lo, corner + glm::min(ex, zero) + glm::min(ey, zero) + glm::min(ez, zero));
        tree_hi = glm::max(tree_hi, corner + glm::max(ex, zero) + glm::max(ey, zero) + glm::max(ez, zero));
    }
    lo = glm::min(lo, tree_lo);
    hi = glm::max(hi, tree_hi);
    // Leaf clouds at the anchors, posed with their element's joint.
    for (std::size_t c = 0; c < tree.foliage.size(); ++c) {
        const FoliageInstance& fi = tree.foliage[c];
        const ElementInstance& inst = tree.instances[fi.instance];
        const FoliageAnchor& a = elements[inst.element].foliage_anchors[fi.anchor];
        const InstanceData& d = instances_[record_index_[tree_base_[t] + fi.instance]];
        const RigidTransform joint = from_pose(palette_[d.palette + a.joint]);
        const glm::vec4 p(joint.apply(glm::vec3(a.position.x, a.position.y * d.stretch, a.position.z)), 1.0f);
        const glm::vec3 n = joint.rotate(glm::normalize(glm::vec3(a.normal.x, a.normal.y / d.stretch, a.normal.z)));
        const glm::vec3 wp(glm::dot(d.rows[0], p), glm::dot(d.rows[1], p), glm::dot(d.rows[2], p));
        const glm::vec3 wn = glm::normalize(
            glm::vec3(glm::dot(glm::vec3(d.rows[0]), n), glm::dot(glm::vec3(d.rows[1]), n), glm::dot(glm::vec3(d.rows[2]), n)));
        const float radius = fi.size * metres;
        const glm::vec3 centre = wp + wn * (0.5f * radius);
        FoliageData& f = foliage_[next_cloud++];
        f.centre_radius = glm::vec4(centre, radius);
        f.tree_species = static_cast<std::uint32_t>(t + 1) | (static_cast<std::uint32_t>(tree.species) << 24);
        const std::uint64_t h = splitmix64(inst.seed ^ (std::uint64_t(fi.anchor) << 40) ^ (std::uint64_t(c) * 0x9e3779b97f4a7c15ull));
        f.seed = static_cast<std::uint32_t>(h);
        f.variant = static_cast<std::uint32_t>(h >> 32) % kFoliageYawVariants;
        f.tint = 0.85f + 0.3f * static_cast<float>((h >> 40) & 0xff) / 255.0f;
        lo = glm::min(lo, centre - glm::vec3(radius));
        hi = glm::max(hi, centre + glm::vec3(radius));
    }
    // The crown: the clouds' mean and the sphere about it that holds them all; a tree
    // without clouds, the upper two thirds of its element bounds.
    TreeData& td = tree_data_[t];
    const std::size_t first_cloud = cloud_base_[t];
    if (next_cloud > first_cloud) {
        glm::vec3 mean(0.0f);
        for (std::size_t c = first_cloud; c < next_cloud; ++c) mean += glm::vec3(foliage_[c].centre_radius);
        mean /= static_cast<float>(next_cloud - first_cloud);
        float r = 0.0f;
        for (std::size_t c = first_cloud; c < next_cloud; ++c)
            r = std::max(r, glm::length(glm::vec3(foliage_[c].centre_radius) - mean) + foliage_[c].centre_radius.w);
        td.crown = glm::vec4(mean, std::max(r, 1e-3f));
    } else if (!tree.instances.empty()) {
        const glm::vec3 a(tree_lo.x, tree_lo.y + (tree_hi.y - tree_lo.y) / 3.0f, tree_lo.z);
        td.crown = glm::vec4(0.5f * (a + tree_hi), std::max(0.5f * glm::length(tree_hi - a), 1e-3f));
    } else {
        td.crown = glm::vec4(in.placements[t].position, 1e-3f);
    }
    const float ring = tree.instances.empty() ? 1.0f : elements[tree.instances[0].element].root_face.radius;
    td.base = glm::vec4(in.placements[t].position, ring * metres);
    td.lod = glm::vec4(0.0f, float(in.placements[t].species), t < in.rest_trees.size() ? in.rest_trees[t].crown.w : td.crown.w, 0.0f);
}

void FrameInstances::cull(const ElementSet& elements, const LodView& view) {
    enum : std::uint8_t { Near = 0, Far = 1, Coarse = 2, Culled = 3 };
    near_.assign(ranges_.size(), ElementRange{});
    far_.assign(ranges_.size(), ElementRange{});
    coarse_.assign(ranges_.size(), ElementRange{});
    culled_ = 0;
    scratch_.resize(instances_.size());
    scratch_owner_.resize(instances_.size());
    lod_class_.resize(instances_.size());
    const bool sized = view.focal_px > 0.0f;
    // Culled again without a pose between (another camera): back to the pose's order first,
    // so a view's records come out the same whichever views were culled before it. In pose
    // order each element's records are sorted by owner (tree, then instance).
    if (sorted_)
        for (const auto& [first, count] : ranges_) std::sort(record_owner_.begin() + first, record_owner_.begin() + first + count);
    if (sorted_) {
        for (std::uint32_t r = 0; r < record_owner_.size(); ++r) scratch_[r] = instances_[record_index_[record_owner_[r]]];
        instances_.swap(scratch_);
        for (std::uint32_t r = 0; r < record_owner_.size(); ++r) record_index_[record_owner_[r]] = r;
    }
    sorted_ = true;
    for (std::size_t e = 0; e < ranges_.size(); ++e) {
        const Element& el = elements[e];
        const float ring = el.root_face.radius;
        const auto [first, count] = ranges_[e];
        std::uint32_t n[4] = {0, 0, 0, 0};
        for (std::uint32_t r = first; r < first + count; ++r) {
            const auto [wc, radius, scale] = instance_sphere(el, instances_[r]);
            const float distance = glm::length(wc - view.camera);
            std::uint8_t k = Far;
            const std::uint32_t tree = instances_[r].tree();
            if (tree && tree <= tree_data_.size() && tree_data_[tree - 1].lod.x >= 1.0f) k = Culled;
            if (k != Culled && view.frustum) {
                for (const auto& pl : view.planes)
                    if (glm::dot(glm::vec3(pl), wc) + pl.w < -radius) k = Culled;
            }
            if (k != Culled) {
                if (view.lod_distance > 0.0f && distance - radius < view.lod_distance) {
                    k = Near;
                } else if (sized) {
                    const float seen_at = view.ortho_distance > 0.0f ? view.ortho_distance : std::max(distance - radius, 1e-3f);
                    const float px = 2.0f * ring * scale * view.focal_px / seen_at;
                    // A trunk is never culled for its size (a crown would float): it takes
                    // the coarse mesh instead.
                    if (px < view.cull_px && !instances_[r].trunk()) k = Culled;
                    else if (px < view.coarse_px || px < view.cull_px) k = Coarse;
                }
            }
            lod_class_[r] = k;
            ++n[k];
        }
        std::uint32_t slot[4] = {first, first + n[0], first + n[0] + n[1], first + n[0] + n[1] + n[2]};
        near_[e] = {slot[Near], n[Near]};
        far_[e] = {slot[Far], n[Far]};
        coarse_[e] = {slot[Coarse], n[Coarse]};
        culled_ += n[Culled];
        for (std::uint32_t r = first; r < first + count; ++r) {
            const std::uint32_t s = slot[lod_class_[r]]++;
            scratch_[s] = instances_[r];
            scratch_owner_[s] = record_owner_[r];
        }
    }
    instances_.swap(scratch_);
    record_owner_.swap(scratch_owner_);
    for (std::uint32_t r = 0; r < record_owner_.size(); ++r) record_index_[record_owner_[r]] = r;
}

void FrameInstances::align_previous(const FrameInstances& previous, InstanceData* out) const {
    const std::size_t n = instances_.size();
    if (previous.instances_.size() != n || previous.palette_.size() != palette_.size()) {
        std::copy(instances_.begin(), instances_.end(), out);
        return;
    }
    for (std::size_t r = 0; r < n; ++r) out[r] = previous.instances_[previous.record_index_[record_owner_[r]]];
}

InstanceSphere instance_sphere(const Element& e, const InstanceData& d) {
    const glm::vec3 centre = 0.5f * (e.bounds_min + e.bounds_max);
    const glm::vec3 half = 0.5f * (e.bounds_max - e.bounds_min);
    const glm::vec4 c(centre.x, centre.y * d.stretch, centre.z, 1.0f);
    InstanceSphere s;
    s.centre = glm::vec3(glm::dot(d.rows[0], c), glm::dot(d.rows[1], c), glm::dot(d.rows[2], c));
    s.scale = glm::length(glm::vec3(d.rows[0].x, d.rows[1].x, d.rows[2].x));
    s.radius = 1.25f * s.scale * glm::length(glm::vec3(half.x, half.y * d.stretch, half.z));
    return s;
}

glm::vec3 skinned_position(const Element& e, const InstanceData& d, const JointPose* palette, std::uint32_t v) {
    const glm::vec3 p = e.mesh.positions[v];
    const glm::vec3 ps(p.x, p.y * d.stretch, p.z);
    glm::vec3 s(0.0f);
    for (int i = 0; i < 4; ++i) {
        const float wt = e.mesh.weights[v][i];
        if (wt > 0.0f) s += wt * from_pose(palette[d.palette + e.mesh.joints[v][i]]).apply(ps);
    }
    const glm::vec4 h(s, 1.0f);
    return {glm::dot(d.rows[0], h), glm::dot(d.rows[1], h), glm::dot(d.rows[2], h)};
}

glm::vec3 skinned_normal(const Element& e, const InstanceData& d, const JointPose* palette, std::uint32_t v) {
    const glm::vec3 n = e.mesh.normals[v];
    const glm::vec3 ns = glm::normalize(glm::vec3(n.x, n.y / d.stretch, n.z));
    glm::vec3 s(0.0f);
    for (int i = 0; i < 4; ++i) {
        const float wt = e.mesh.weights[v][i];
        if (wt > 0.0f) s += wt * from_pose(palette[d.palette + e.mesh.joints[v][i]]).rotate(ns);
    }
    return glm::normalize(
        glm::vec3(glm::dot(glm::vec3(d.rows[0]), s), glm::dot(glm::vec3(d.rows[1]), s), glm::dot(glm::vec3(d.rows[2]), s)));
}

}  // namespace sylva::model
