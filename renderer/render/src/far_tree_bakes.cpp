// Whole-tree bakes (see far_tree_bakes.h).
#include "far_tree_bakes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/packing.hpp>

#include "gpu_types.h"
#include "sylva/model/far_trees.h"
#include "sylva/model/forest.h"
#include "sylva/vk/upload.h"

namespace sylva::render {

namespace {

constexpr std::uint32_t kReps = model::kRepresentativesPerSpecies;
constexpr std::uint32_t kAz = SYLVA_FAR_AZIMUTHS, kEl = SYLVA_FAR_ELEVATIONS;
constexpr std::uint32_t kCellW = SYLVA_FAR_CELL_W, kCellH = SYLVA_FAR_CELL_H;
constexpr float kElevations[kEl] = {0.1396263f, 0.6108652f, 1.1344640f};  // far_tree.glsl
static_assert(kReps == SYLVA_FAR_REPRESENTATIVES);
constexpr float kCameraDistanceM = 20000.0f;  // near-orthographic: 64 copies seen along one direction

std::uint8_t srgb8(float linear) {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return static_cast<std::uint8_t>(std::lround(s * 255.0f));
}
std::uint8_t unorm8(float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

vk::Image make_array(vk::Context& ctx, VkFormat format, std::uint32_t w, std::uint32_t h, std::uint32_t layers, const char* name) {
    vk::Image img(ctx, {format, w, h, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_SAMPLE_COUNT_1_BIT,
                        VK_IMAGE_ASPECT_COLOR_BIT, 1, layers, true, name});
    return img;
}

}  // namespace

FarTreeBakes::FarTreeBakes(vk::Context& ctx, vk::SamplerCache& samplers) : ctx_(ctx) {
    // Texels hold classes and depth offsets: never blended.
    sampler_ = samplers.request({false, false, 0.0f}, "far tree sampler");
    slot_of_.fill(-1);
    albedo_ = make_array(ctx, VK_FORMAT_R8G8B8A8_SRGB, 1, 1, 1, "far tree albedo");
    surface_ = make_array(ctx, VK_FORMAT_R8_UNORM, 1, 1, 1, "far tree depth");
    vk::make_sampleable(ctx, albedo_);
    vk::make_sampleable(ctx, surface_);
    entries_ =
        vk::Buffer(ctx, sizeof(FarBakeEntry) * SYLVA_MAX_SPECIES * kReps, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, "far tree bakes");
    std::vector<FarBakeEntry> init(SYLVA_MAX_SPECIES * kReps);
    std::memcpy(entries_.mapped(), init.data(), init.size() * sizeof(FarBakeEntry));
}

std::uint64_t FarTreeBakes::bytes() const {
    return std::uint64_t(slots_.size()) * kReps * kLayerWidth * kLayerHeight * (4 + 1) + entries_.size();
}

bool FarTreeBakes::ensure(const model::ElementSet& elements, const model::SpeciesLibrary& species, std::uint32_t mask,
                          const frame::FrameParams& frame, const RenderFn& render) {
    const int foliage = frame.foliage == scene::FoliageMode::Billboard ? int(scene::FoliageMode::Impostor) : int(frame.foliage);
    const std::array<int, 4> key{frame.bark_config, frame.bark_exemplar, foliage, int(frame.season)};
    bool remade = false;
    if (key != key_) {
        slots_.clear();
        slot_of_.fill(-1);
        key_ = key;
    }
    const auto t0 = std::chrono::steady_clock::now();
    bool added = false;
    for (int s = 0; s < SYLVA_MAX_SPECIES && s < int(species.species().size()); ++s) {
        if (!(mask & (1u << s)) || slot_of_[std::size_t(s)] >= 0) continue;
        Slot slot;
        slot.species = s;
        bake(elements, species.species()[std::size_t(s)], s, slot, static_cast<std::uint32_t>(slots_.size()), frame, render);
        slot_of_[std::size_t(s)] = static_cast<int>(slots_.size());
        slots_.push_back(std::move(slot));
        added = true;
    }
    if (added) {
        upload();
        remade = true;
        last_bake_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    return remade;
}

void FarTreeBakes::upload() {
    const auto layers = static_cast<std::uint32_t>(slots_.size() * kReps);
    albedo_ = make_array(ctx_, VK_FORMAT_R8G8B8A8_SRGB, kLayerWidth, kLayerHeight, layers, "far tree albedo");
    surface_ = make_array(ctx_, VK_FORMAT_R8_UNORM, kLayerWidth, kLayerHeight, layers, "far tree depth");
    std::vector<std::uint8_t> a, b;
    for (const auto& s : slots_) {
        a.insert(a.end(), s.albedo.begin(), s.albedo.end());
        b.insert(b.end(), s.surface.begin(), s.surface.end());
    }
    vk::upload_image(ctx_, albedo_, a.data(), a.size(), 4);
    vk::upload_image(ctx_, surface_, b.data(), b.size(), 1);
}

void FarTreeBakes::bake(const model::ElementSet& elements, const model::RuleSet& rules, int species, Slot& slot, std::uint32_t slot_index,
                        const frame::FrameParams& frame, const RenderFn& render) {
    // The representatives, each measured alone at the bake height: its reach from the
    // trunk's axis, its vertical extent, its crown.
    std::vector<model::Tree> trees(kReps);
    std::vector<model::RestPose> rest(kReps);
    for (std::uint32_t k = 0; k < kReps; ++k) {
        auto r = model::grow_representative(elements, rules, species, k, frame.season);
        trees[k] = std::move(r.tree);
        rest[k] = std::move(r.rest);
    }
    struct Extent {
        float reach, y_centre, half_v, half_w, depth, crown_y, crown_r;
    };
    std::vector<Extent> ext(kReps);
    float cell_half_w = 0.0f;
    for (std::uint32_t k = 0; k < kReps; ++k) {
        model::TreePlacement p;
        p.height_m = kBakeHeightM;
        model::size_tree(p, trees[k]);
        model::FrameInstances fi;
        model::PoseInput in{};
        in.trees = {&trees[k], 1};
        in.placements = {&p, 1};
        in.rest = {&rest[k], 1};
        in.threads = 1;
        fi.pose(elements, in);
        const glm::vec3 lo = fi.bounds_min(), hi = fi.bounds_max();
        Extent& e = ext[k];
        const float rx = std::max(std::abs(lo.x), std::abs(hi.x)), rz = std::max(std::abs(lo.z), std::abs(hi.z));
        e.reach = std::sqrt(rx * rx + rz * rz);
        const float y0 = std::min(lo.y, 0.0f), y1 = hi.y;
        e.y_centre = 0.5f * (y0 + y1);
        e.half_v = 0.5f * (y1 - y0);
        float half_h = 0.0f;
        for (const float el : kElevations) half_h = std::max(half_h, e.half_v * std::cos(el) + e.reach * std::sin(el));
        // Cells are twice as tall as wide (kCellW × kCellH texels, square texels).
        e.half_w = 1.03f * std::max(e.reach, 0.5f * half_h);
        e.depth = 1.02f * std::sqrt(e.reach * e.reach + e.half_v * e.half_v);
        e.crown_y = fi.tree_data()[0].crown.y;
        e.crown_r = fi.tree_data()[0].crown.w;
        cell_half_w = std::max(cell_half_w, e.half_w);
    }
    // The entries the far trees read (species · representatives + k).
    auto* entries = static_cast<FarBakeEntry*>(entries_.mapped());
    for (std::uint32_t k = 0; k < kReps; ++k) {
        FarBakeEntry& b = entries[std::uint32_t(species) * kReps + k];
        b.size = glm::vec4(ext[k].half_w, 2.0f * ext[k].half_w, ext[k].y_centre, kBakeHeightM);
        b.depth = glm::vec4(ext[k].depth, ext[k].crown_y, ext[k].crown_r, float(slot_index * kReps + k));
    }
    const std::size_t layer_bytes = std::size_t(kLayerWidth) * kLayerHeight * 4;
    slot.albedo.assign(layer_bytes * kReps, 0);
    const std::size_t depth_bytes = std::size_t(kLayerWidth) * kLayerHeight;
    slot.surface.assign(depth_bytes * kReps, 0);
    // One render an elevation: a grid of azimuth columns × representative rows, each copy
    // scaled so its cell fills the grid's, turned so the one camera sees it from that azimuth.
    const float cw = 2.0f * cell_half_w, ch = 2.0f * cw;
    const glm::vec3 grid(0.0f, 1000.0f, 0.0f);  // high above the ground: nothing else in view
    const std::uint32_t W = kCellW * kAz, H = kCellH * kReps;
    for (std::uint32_t ei = 0; ei < kEl; ++ei) {
        const float el = kElevations[ei];
        const glm::vec3 d(0.0f, -std::sin(el), std::cos(el));
        const glm::vec3 right = glm::normalize(glm::cross(d, glm::vec3(0.0f, 1.0f, 0.0f)));
        const glm::vec3 up = glm::cross(right, d);
        std::vector<model::TreePlacement> placements;
        std::vector<std::uint32_t> prototype;
        std::vector<float> sigma;
        for (std::uint32_t k = 0; k < kReps; ++k) {
            const float s = cell_half_w / ext[k].half_w;
            for (std::uint32_t a = 0; a < kAz; ++a) {
                model::TreePlacement p;
                const glm::vec3 cell =
                    grid + right * ((float(a) - 0.5f * float(kAz - 1)) * cw) + up * ((0.5f * float(kReps - 1) - float(k)) * ch);
                p.position = cell - glm::vec3(0.0f, s * ext[k].y_centre, 0.0f);
                p.yaw = -float(a) * (6.2831853f / float(kAz));
                p.height_m = kBakeHeightM * s;
                p.species = species;
                model::size_tree(p, trees[k]);
                placements.push_back(p);
                prototype.push_back(k);
            }
            sigma.push_back(s);
        }
        model::FrameInstances fi;
        model::PoseInput in{};
        in.trees = trees;
        in.placements = placements;
        in.rest = rest;
        in.prototype = prototype;
        fi.pose(elements, in);
        frame::FrameParams p = frame;
        p.width = W;
        p.height = H;
        p.msaa = 1;
        p.aux = true;
        p.ground_truth = false;
        p.impostor_directions = 1;  // one camera direction (the view is near-orthographic)
        p.readback = true;
        p.linear = true;
        p.colour8 = false;
        p.previous = nullptr;
        p.has_previous_camera = false;
        p.shadows.enabled = false;
        p.ambient_occlusion = false;
        p.tessellate = false;
        p.albedo_bake = true;
        p.terrain = nullptr;  // the bake's trees stand on level ground, with nothing about them
        p.undergrowth.density = 0.0f;
        p.bark_diagnostic = frame::BarkDiagnostic::None;
        if (p.foliage == scene::FoliageMode::Billboard) p.foliage = scene::FoliageMode::Impostor;
        const float tan_half_v = 0.5f * float(kReps) * ch / kCameraDistanceM;
        const float tan_half_h = 0.5f * float(kAz) * cw / kCameraDistanceM;
        p.camera.lens = scene::Lens{};  // a perspective bake whatever the scene's camera
        p.camera.lens.width = W;
        p.camera.lens.height = H;
        p.camera.position = grid - d * kCameraDistanceM;
        p.camera.target = grid;
        p.camera.view = glm::lookAt(p.camera.position, grid, glm::vec3(0.0f, 1.0f, 0.0f));
        p.camera.proj =
            glm::perspective(2.0f * std::atan(tan_half_v), tan_half_h / tan_half_v, kCameraDistanceM - 600.0f, kCameraDistanceM + 600.0f);
        p.camera.proj[1][1] *= -1.0f;
        glm::mat4 fix(1.0f);
        fix[2][2] = 0.5f;
        fix[3][2] = 0.5f;
        p.camera.proj = fix * p.camera.proj;
        p.far_m = kCameraDistanceM + 600.0f;
        // Element detail as a tree of the cell's size would get in a view.
        model::LodView lv = frame::lod_view(p);
        lv.frustum = false;
        lv.lod_distance = 0.0f;
        lv.tree_px = 0.0f;
        fi.cull(elements, lv);
        const frame::RenderedImage img = render(fi, p);
        if (img.id.size() != std::size_t(W) * H || img.rgba_half.size() != std::size_t(W) * H * 4 || img.depth.size() != std::size_t(W) * H)
            throw std::runtime_error("the whole-tree bake read back no depth and id targets");
        for (std::uint32_t k = 0; k < kReps; ++k)
            for (std::uint32_t a = 0; a < kAz; ++a) {
                std::uint32_t x0 = kCellW, y0 = kCellH, x1 = 0, y1 = 0;
                for (std::uint32_t y = 0; y < kCellH; ++y)
                    for (std::uint32_t x = 0; x < kCellW; ++x) {
                        const std::uint32_t px = a * kCellW + x, py = k * kCellH + y;
                        const std::size_t i = std::size_t(py) * W + px;
                        const std::size_t t = std::size_t(ei * kCellH + y) * kLayerWidth + a * kCellW + x;
                        const std::size_t o = layer_bytes * k + t * 4;
                        const std::uint32_t id = img.id[i];
                        if ((id & model::kTreeIndexMask) == 0) continue;  // alpha 0: nothing there
                        x0 = std::min(x0, x);
                        y0 = std::min(y0, y);
                        x1 = std::max(x1, x + 1);
                        y1 = std::max(y1, y + 1);
                        const std::uint8_t kind = (id & 0x80000000u) ? 255 : (id & 0x40000000u) ? 85 : 170;
                        for (int c = 0; c < 3; ++c) slot.albedo[o + c] = srgb8(glm::unpackHalf1x16(img.rgba_half[i * 4 + c]));
                        slot.albedo[o + 3] = kind;
                        // The depth offset from the cell's plane, along the direction.
                        const float tx = ((float(px) + 0.5f) / float(W) * 2.0f - 1.0f) * tan_half_h;
                        const float ty = ((float(py) + 0.5f) / float(H) * 2.0f - 1.0f) * tan_half_v;
                        const float planar = img.depth[i] / std::sqrt(1.0f + tx * tx + ty * ty);
                        const float offset = (planar - kCameraDistanceM) / sigma[k];
                        slot.surface[depth_bytes * k + t] = unorm8(0.5f + 0.5f * offset / ext[k].depth);
                    }
                // The covered texels' rectangle (none: an empty quad).
                entries[std::uint32_t(species) * kReps + k].rect[a + ei * kAz] =
                    x1 > x0 ? glm::vec4(float(x0) / kCellW, float(y0) / kCellH, float(x1) / kCellW, float(y1) / kCellH) : glm::vec4(0.0f);
            }
    }
}

}  // namespace sylva::render
