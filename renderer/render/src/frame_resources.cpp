// Frame uniforms, growable per-frame buffers and set 0 (see frame_resources.h).
#include "frame_resources.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace sylva::render {

namespace {
// Grows a host-visible storage buffer to hold `count` records (at least one) by doubling
// from 64 KiB, capped at cap_count records; false when it already held them.
bool grow_storage(const vk::Context& ctx, vk::Buffer& buf, std::size_t count, std::size_t stride, std::size_t cap_count, const char* name) {
    const VkDeviceSize need = std::max<std::size_t>(count, 1) * stride;
    if (buf.get() && buf.size() >= need) return false;
    VkDeviceSize cap = buf.get() ? buf.size() : 0;
    while (cap < need) cap = std::max<VkDeviceSize>(cap * 2, 64 * 1024);
    cap = std::min<VkDeviceSize>(cap, cap_count * stride);
    buf = vk::Buffer(ctx, cap, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, name);
    return true;
}
}  // namespace

FrameResources::FrameResources(const vk::Context& ctx, VkDescriptorSetLayout layout, const vk::Buffer& quads) : ctx_(ctx) {
    pool_ = vk::DescriptorPool(
        ctx, 1,
        {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 15}, {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 6}},
        "frame set");
    set_ = pool_.allocate(layout, "set 0: frame");
    uniforms_ = vk::Buffer(ctx, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true, "frame uniforms");
    coverage_ =
        vk::Buffer(ctx, 4 * (SYLVA_COVERAGE_SLOTS + 1), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::HostAccess::Readback, "tree coverage");
    vk::write_buffers(ctx, set_, {{SYLVA_BINDING_COVERAGE, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, coverage_.get(), VK_WHOLE_SIZE}});
    ensure(1024, 4096, 256, 16, 1024);
    upload_terrain_patches({});
    upload_undergrowth({});
    vk::write_buffers(ctx, set_, {{SYLVA_BINDING_QUADS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, quads.get(), VK_WHOLE_SIZE}});
}

void FrameResources::ensure(std::size_t instance_count, std::size_t joint_count, std::size_t cloud_count, std::size_t tree_count,
                            std::size_t caster_count, bool motion, std::size_t far_count) {
    auto grow = [&](vk::Buffer& buf, std::size_t count, std::size_t stride, std::size_t cap_count, const char* name) {
        return grow_storage(ctx_, buf, count, stride, cap_count, name);
    };
    const bool a = grow(instances_, instance_count, sizeof(model::InstanceData), frame::kMaxInstancesPerFrame, "instances");
    const bool b = grow(palette_, joint_count, sizeof(model::JointPose), frame::kMaxJointsPerFrame, "joint palette");
    const bool c = grow(clouds_, cloud_count, sizeof(model::FoliageData), frame::kMaxCloudsPerFrame, "leaf clouds");
    const bool co = grow(cloud_order_, cloud_count, sizeof(std::uint32_t), frame::kMaxCloudsPerFrame, "leaf cloud order");
    const bool d = grow(trees_, tree_count, sizeof(model::TreeData), frame::kMaxTreesPerFrame, "trees");
    const bool f = grow(far_trees_, far_count, sizeof(model::FarTreeData), frame::kMaxTreesPerFrame, "far trees");
    const bool s = grow(casters_, caster_count, sizeof(std::uint32_t), frame::kMaxCastersPerFrame, "shadow casters");
    const bool pa =
        grow(prev_instances_, motion ? instance_count : 1, sizeof(model::InstanceData), frame::kMaxInstancesPerFrame, "previous instances");
    const bool pb =
        grow(prev_palette_, motion ? joint_count : 1, sizeof(model::JointPose), frame::kMaxJointsPerFrame, "previous joint palette");
    const bool pc =
        grow(prev_clouds_, motion ? cloud_count : 1, sizeof(model::FoliageData), frame::kMaxCloudsPerFrame, "previous leaf clouds");
    if (!a && !b && !c && !co && !d && !f && !s && !pa && !pb && !pc) return;
    vk::write_buffers(ctx_, set_,
                      {{SYLVA_BINDING_FRAME, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, uniforms_.get(), sizeof(gpu::FrameUniforms)},
                       {SYLVA_BINDING_INSTANCES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, instances_.get(), VK_WHOLE_SIZE},
                       {SYLVA_BINDING_PALETTE, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, palette_.get(), VK_WHOLE_SIZE},
                       {SYLVA_BINDING_CLOUDS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, clouds_.get(), VK_WHOLE_SIZE},
                       {SYLVA_BINDING_CLOUD_ORDER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cloud_order_.get(), VK_WHOLE_SIZE},
                       {SYLVA_BINDING_TREES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, trees_.get(), VK_WHOLE_SIZE},
                       {SYLVA_BINDING_FAR_TREES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, far_trees_.get(), VK_WHOLE_SIZE},
                       {SYLVA_BINDING_CASTERS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, casters_.get(), VK_WHOLE_SIZE},
                       {SYLVA_BINDING_PREV_INSTANCES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, prev_instances_.get(), VK_WHOLE_SIZE},
                       {SYLVA_BINDING_PREV_PALETTE, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, prev_palette_.get(), VK_WHOLE_SIZE},
                       {SYLVA_BINDING_PREV_CLOUDS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, prev_clouds_.get(), VK_WHOLE_SIZE}});
}

// A bit a tree while the bit set takes at most this much; else the slots.
constexpr VkDeviceSize kCoverageBitSetBytes = 64ull << 20;

std::uint32_t FrameResources::clear_coverage(std::uint32_t w, std::uint32_t h, std::size_t trees) {
    const VkDeviceSize px = VkDeviceSize(w) * h;
    const auto words = static_cast<std::uint32_t>((trees + 31) / 32);
    coverage_words_ = words > 0 && px * words * 4 <= kCoverageBitSetBytes ? words : 0u;
    const VkDeviceSize need = (px * (coverage_words_ ? coverage_words_ : SYLVA_COVERAGE_SLOTS) + 1) * 4;
    if (coverage_.size() < need) {
        coverage_ = vk::Buffer(ctx_, need, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::HostAccess::Readback, "tree coverage");
        vk::write_buffers(ctx_, set_, {{SYLVA_BINDING_COVERAGE, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, coverage_.get(), VK_WHOLE_SIZE}});
    }
    std::memset(coverage_.mapped(), 0, need);
    return coverage_words_;
}

void FrameResources::coverage_counts(std::uint32_t w, std::uint32_t h, std::size_t trees, std::vector<std::uint32_t>& counts,
                                     std::uint64_t& overflow) const {
    const auto* v = static_cast<const std::uint32_t*>(coverage_.mapped());
    overflow = v[0];
    counts.assign(trees + 1, 0);
    const std::size_t px = std::size_t(w) * h;
    if (coverage_words_) {
        for (std::size_t i = 0; i < px * coverage_words_; ++i)
            for (std::uint32_t bits = v[1 + i]; bits; bits &= bits - 1) {
                const std::size_t tree = (i % coverage_words_) * 32 + std::size_t(__builtin_ctz(bits)) + 1;
                if (tree <= trees) ++counts[tree];
            }
        return;
    }
    for (std::size_t i = 1; i <= px * SYLVA_COVERAGE_SLOTS; ++i)
        if (v[i] && v[i] <= trees) ++counts[v[i]];
}

void FrameResources::upload_previous(const model::FrameInstances& frame, const model::FrameInstances* previous) {
    const model::FrameInstances& prev =
        previous && previous->palette().size() == frame.palette().size() && previous->foliage().size() == frame.foliage().size() ? *previous
                                                                                                                                 : frame;
    frame.align_previous(prev, static_cast<model::InstanceData*>(prev_instances_.mapped()));
    const auto& pal = prev.palette();
    if (!pal.empty()) std::memcpy(prev_palette_.mapped(), pal.data(), pal.size() * sizeof(model::JointPose));
    const auto& fol = prev.foliage();
    if (!fol.empty()) std::memcpy(prev_clouds_.mapped(), fol.data(), fol.size() * sizeof(model::FoliageData));
}

void FrameResources::bind_far(const vk::Buffer& entries, VkImageView albedo, VkImageView surface, VkSampler sampler) {
    vk::write_buffers(ctx_, set_, {{SYLVA_BINDING_FAR_BAKES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, entries.get(), VK_WHOLE_SIZE}});
    vk::write_images(ctx_, set_, {{SYLVA_BINDING_FAR_ALBEDO, sampler, albedo}, {SYLVA_BINDING_FAR_SURFACE, sampler, surface}});
}

void FrameResources::upload_terrain_patches(const std::vector<model::TerrainPatch>& patches) {
    const std::size_t n = std::min(patches.size(), kMaxTerrainPatches);
    if (grow_storage(ctx_, terrain_patches_, n, sizeof(glm::ivec4), kMaxTerrainPatches, "terrain patches"))
        vk::write_buffers(ctx_, set_,
                          {{SYLVA_BINDING_TERRAIN_PATCHES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, terrain_patches_.get(), VK_WHOLE_SIZE}});
    auto* out = static_cast<glm::ivec4*>(terrain_patches_.mapped());
    for (std::size_t i = 0; i < n; ++i) out[i] = glm::ivec4(patches[i].origin, int(patches[i].level), int(patches[i].coarser));
}

void FrameResources::upload_undergrowth(const std::vector<model::UndergrowthCard>& cards) {
    if (grow_storage(ctx_, undergrowth_, cards.size(), sizeof(model::UndergrowthCard), model::kMaxUndergrowthCards, "undergrowth"))
        vk::write_buffers(ctx_, set_, {{SYLVA_BINDING_UNDERGROWTH, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, undergrowth_.get(), VK_WHOLE_SIZE}});
    if (!cards.empty()) std::memcpy(undergrowth_.mapped(), cards.data(), cards.size() * sizeof(model::UndergrowthCard));
}

void FrameResources::bind_undergrowth_art(VkImageView art, VkSampler sampler) {
    vk::write_images(ctx_, set_, {{SYLVA_BINDING_UNDERGROWTH_ART, sampler, art}});
}

void FrameResources::bind_terrain(VkImageView heights, VkSampler sampler) {
    vk::write_images(ctx_, set_, {{SYLVA_BINDING_TERRAIN_HEIGHTS, sampler, heights}});
}

void FrameResources::bind_maps(VkImageView shadow_map, VkSampler shadow_sampler, VkImageView ground_ao, VkSampler ground_sampler) {
    vk::write_images(ctx_, set_,
                     {{SYLVA_BINDING_SHADOW_MAP, shadow_sampler, shadow_map}, {SYLVA_BINDING_GROUND_AO, ground_sampler, ground_ao}});
}

void FrameResources::upload(const model::FrameInstances& frame, bool clouds, const std::vector<std::uint32_t>* cloud_order,
                            const std::vector<std::uint32_t>* casters) {
    const auto& inst = frame.instances();
    const auto& pal = frame.palette();
    if (!inst.empty()) std::memcpy(instances_.mapped(), inst.data(), inst.size() * sizeof(model::InstanceData));
    if (!pal.empty()) std::memcpy(palette_.mapped(), pal.data(), pal.size() * sizeof(model::JointPose));
    if (clouds) std::memcpy(clouds_.mapped(), frame.foliage().data(), frame.foliage().size() * sizeof(model::FoliageData));
    if (cloud_order && !cloud_order->empty())
        std::memcpy(cloud_order_.mapped(), cloud_order->data(), cloud_order->size() * sizeof(std::uint32_t));
    const auto& trees = frame.tree_data();
    if (!trees.empty()) std::memcpy(trees_.mapped(), trees.data(), trees.size() * sizeof(model::TreeData));
    if (casters && !casters->empty()) std::memcpy(casters_.mapped(), casters->data(), casters->size() * sizeof(std::uint32_t));
    const auto& far = frame.far_trees();
    if (!far.empty()) std::memcpy(far_trees_.mapped(), far.data(), far.size() * sizeof(model::FarTreeData));
}

glm::mat3 bake_rotation(const glm::mat4& view) {
    const glm::mat3 to_world = glm::transpose(glm::mat3(view));  // columns: right, up, back
    const glm::vec3 f = -to_world[2];
    // Whole steps, a turn being a whole number of them (so ±180° are one step, one key).
    const float step = glm::radians(kBakeStepDegrees);
    const long turn = std::lround(360.0f / kBakeStepDegrees);
    auto snap = [&](float a) { return float((std::lround(a / step) % turn + turn) % turn) * step; };
    const float pitch = float(std::lround(std::asin(std::clamp(f.y, -1.0f, 1.0f)) / step)) * step;
    const float yaw = snap(std::atan2(f.x, -f.z));
    const glm::vec3 fs(std::cos(pitch) * std::sin(yaw), std::sin(pitch), -std::cos(pitch) * std::cos(yaw));
    glm::vec3 right;
    if (std::abs(fs.y) < 0.999f) {
        right = glm::normalize(glm::cross(fs, glm::vec3(0.0f, 1.0f, 0.0f)));
    } else {
        const float r = snap(std::atan2(to_world[0].z, to_world[0].x));
        right = glm::vec3(std::cos(r), 0.0f, std::sin(r));
    }
    return glm::mat3(right, glm::cross(right, fs), -fs);
}

BakeKey FrameResources::write_uniforms(const frame::FrameParams& p, const UniformInputs& in) {
    gpu::FrameUniforms u{};
    const scene::Lens& lens = p.camera.lens;
    u.view_proj = p.camera.proj * p.camera.view;  // a fisheye's: its view (proj is identity)
    u.inv_view_proj = glm::inverse(u.view_proj);
    u.camera_pos = glm::vec4(p.camera.position, 1.0f);
    u.sun_dir = glm::vec4(p.light.sun_direction, p.light.sun_intensity);
    u.sun_colour = glm::vec4(p.light.sun_colour, 0.0f);
    u.sky_colour = glm::vec4(p.light.sky_colour, p.light.ambient);
    u.horizon_colour = glm::vec4(p.light.horizon_colour, p.light.haze);
    u.ground = glm::vec4(p.light.ground_colour, p.far_m * 0.9f);
    for (int i = 0; i < 5; ++i) u.sky_perez[i] = glm::vec4(p.light.clear.perez[i], 0.0f);
    u.sky_zenith = glm::vec4(p.light.clear.zenith, 0.0f);
    u.sky_params = glm::vec4(p.light.sky_scale, p.light.sky == scene::Sky::Overcast ? 1.0f : 0.45f, 0.0f, 0.0f);
    u.horizon_sun = glm::vec4(p.light.horizon_sun_colour, 0.0f);
    // Bark: the scene's configuration, and per species the first layer of its exemplar
    // (or of the scene's exemplar for every species).
    const std::vector<int>& exemplars = *in.species_exemplar;
    for (std::size_t i = 0; i < gpu::kMaxSpecies; ++i) {
        int ex = p.bark_exemplar >= 0 ? p.bark_exemplar : (i < exemplars.size() ? exemplars[i] : 0);
        if (in.exemplar_position && ex >= 0 && static_cast<std::size_t>(ex) < in.exemplar_position->size())
            ex = (*in.exemplar_position)[static_cast<std::size_t>(ex)];
        u.bark[i] = glm::vec4(glm::vec3(in.bark_tint[i]), static_cast<float>(std::uint32_t(std::max(ex, 0)) * in.bark_layers_per_set));
    }
    u.bark_params = in.bark_params;
    u.bark_params.w = static_cast<std::uint32_t>(p.bark_diagnostic);
    const auto& season_leaf = in.season_leaf[std::min<std::size_t>(static_cast<std::size_t>(p.season), in.season_leaf.size() - 1)];
    for (std::size_t i = 0; i < gpu::kMaxSpecies; ++i) u.leaf[i] = glm::vec4(season_leaf[i], in.leaf_colour[i].w);
    // Impostor bake directions: the camera's central direction, or the directions through
    // a 3×3 grid of points across the view (NDC ±2/3 and 0), turned by the view's snapped
    // orientation (bake_rotation) instead of its own.
    const std::uint32_t dirs = p.impostor_directions == 1 ? 1u : gpu::kMaxImpostorDirections;
    const glm::mat3 bake_to_world = bake_rotation(p.camera.view);
    const glm::mat4 inv_proj = glm::inverse(p.camera.proj);
    for (std::uint32_t i = 0; i < dirs; ++i) {
        const glm::vec2 ndc = dirs == 1 ? glm::vec2(0.0f) : glm::vec2(float(i % 3) - 1.0f, float(i / 3) - 1.0f) * (2.0f / 3.0f);
        glm::vec3 dir;  // in view space
        if (lens.projection == scene::Projection::Perspective) {
            const glm::vec4 far_point = inv_proj * glm::vec4(ndc, 1.0f, 1.0f);
            dir = glm::vec3(far_point) / far_point.w;
        } else {
            // Orthographic: the view direction everywhere. Fisheye: the grid across the
            // image circle's square, so every direction is one the circle shows.
            const float side = float(std::min(lens.width, lens.height));
            const glm::vec2 grid = lens.projection == scene::Projection::Fisheye
                                       ? ndc * glm::vec2(side / float(lens.width), side / float(lens.height))
                                       : glm::vec2(0.0f);
            glm::vec3 origin;
            scene::ray_at(lens, grid, origin, dir);
        }
        u.impostor_dirs[i] = glm::vec4(glm::normalize(bake_to_world * dir), 0.0f);
    }
    // Then the sun's: the shadow pass's clouds are seen from the sun.
    u.impostor_dirs[dirs] = glm::vec4(-glm::normalize(p.light.sun_direction), 0.0f);
    u.impostor_params = glm::uvec4(dirs, model::kFoliageYawVariants, p.foliage == scene::FoliageMode::Billboard ? 1u : 0u, in.sun_layer);
    u.cloud = glm::vec4(in.cloud_radius, 0.0f, 0.0f, 0.0f);
    const std::uint32_t cascades = in.cascades ? in.cascades->count : 0u;
    for (std::uint32_t i = 0; i < cascades; ++i) {
        u.shadow_vp[i] = in.cascades->cascade[i].view_proj;
        u.shadow_cascade[i] = glm::vec4(in.cascades->cascade[i].texel_m, 0.0f, 0.0f, 0.0f);
    }
    u.shadow_params =
        glm::vec4(float(cascades), p.shadows.softness, 1.0f / float(std::max(p.shadows.resolution, 1u)), p.ambient_occlusion ? 1.0f : 0.0f);
    u.ground_ao = in.ground_ao;  // the ground map's rectangle when its pass ran (its occlusion only with ambient_occlusion)
    u.floor_params = glm::uvec4(in.needle_species, p.forest_floor ? 1u : 0u, 0u, 0u);
    u.terrain_lattice = in.terrain_lattice;
    u.terrain_grid = in.terrain_grid;
    const scene::CameraMatrices& pc = p.has_previous_camera ? p.previous_camera : p.camera;
    u.prev_view_proj = pc.proj * pc.view;
    auto projection = [](const scene::Lens& l) {
        if (l.projection != scene::Projection::Fisheye) return glm::vec4(l.projection == scene::Projection::Orthographic ? 2.0f : 0.0f);
        const float f = l.focal_px();
        // Clipped 10° beyond the circle (at most 120° off the axis; the mapping holds to
        // 180°): what the clip leaves outside the circle is masked on the host.
        return glm::vec4(1.0f, 2.0f * f / float(l.width), -2.0f * f / float(l.height),
                         std::cos(std::min(l.half_angle_rad() + 0.17453293f, 2.0943951f)));
    };
    u.projection = projection(lens);
    u.projection_depth = glm::vec4(lens.near_m, 1.0f / (lens.far_m - lens.near_m), lens.half_angle_rad(), 0.0f);
    u.prev_projection = projection(pc.lens);
    u.view_axis = glm::vec4(-p.camera.view[0][2], -p.camera.view[1][2], -p.camera.view[2][2], 0.0f);
    u.tone = glm::vec4(p.exposure, 0.0f, 0.0f, 0.0f);
    u.viewport = glm::vec4(float(p.width), float(p.height), p.ground_truth && p.aux ? 1.0f : 0.0f, float(coverage_words_));
    u.bake = glm::vec4(p.albedo_bake ? 1.0f : 0.0f, 0.0f, 0.0f, 0.0f);
    BakeKey key;
    std::memset(&key, 0, sizeof key);
    for (std::size_t i = 0; i <= gpu::kMaxImpostorDirections; ++i) key.dirs[i] = u.impostor_dirs[i];
    key.params = glm::uvec4(u.impostor_params.x, u.impostor_params.y, in.impostor_size, in.impostor_layers);
    for (std::uint32_t s = 0; s < in.slots && s < kMaxLeafSlots; ++s) key.slot_leaf[s] = in.slot_leaf[s];
    std::memcpy(uniforms_.mapped(), &u, sizeof u);
    return key;
}

}  // namespace sylva::render
