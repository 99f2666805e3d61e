// Admission by cost: the device budget, the cost estimate of a frame and the admission
// check (see cost.h).
#include "sylva/frame/cost.h"

#include "sylva/model/far_trees.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace sylva::frame {

namespace {

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

}  // namespace

CostBudget default_budget(const DeviceCaps& device, double deadline_s) {
    CostBudget b;
    b.device_bytes = device.heap_bytes / 4 * 3;
    b.work_ms = deadline_s * 1000.0 / 3.0;
    b.primitives_per_ms = device.is_cpu ? 3000.0 : 900000.0;
    b.pixels_per_ms = device.is_cpu ? 60000.0 : 6000000.0;
    return b;
}

CostEstimate estimate_cost(const model::ElementSet& elements, const model::FrameInstances& frame, const FrameParams& p,
                           std::uint32_t frames, std::uint32_t leaf_triangles, const CostBudget& rates) {
    CostEstimate c;
    c.frames = frames;
    const std::uint64_t px = std::uint64_t(p.width) * p.height;
    const std::uint64_t s = p.msaa;
    // Colour RGBA16F and depth D32 per sample, the resolve, the aux targets (distance and
    // id, 4 bytes each; the normal and the motion, 8 each), the tone map target (RGBA8) and the host-visible
    // readback copies (8-bit colour; linear colour and aux only when read back).
    const bool linear = p.readback && p.linear;
    c.target_bytes = px * (s * (8 + 4) + (s > 1 ? 8 : 0) + (p.aux ? (p.ground_truth ? 24 : 8) : 0) + 4 + 4 + (linear ? 8 : 0) +
                           (p.aux ? (p.ground_truth ? 24 : 8) : 0));
    c.frame_bytes = frame.instances().size() * sizeof(model::InstanceData) + frame.palette().size() * sizeof(model::JointPose) +
                    frame.foliage().size() * sizeof(model::FoliageData) + frame.tree_data().size() * sizeof(model::TreeData);
    // Shadows: one D32 layer a cascade, the caster lists (at most every record and cloud in
    // every cascade); the ground occlusion map (RGBA16F).
    const std::uint64_t cascades = p.shadows.enabled ? p.shadows.cascades : 0u;
    // The bundle's per-tree coverage, host-visible: a bit a tree a pixel up to 64 MiB, else 6
    // tree ids a pixel (render::FrameResources::clear_coverage).
    if (p.ground_truth && p.aux) {
        const std::uint64_t bits = px * ((frame.trees() + 31) / 32) * 4;
        c.target_bytes += bits <= (64ull << 20) ? bits : px * 6 * 4;
    }
    c.target_bytes += cascades * std::uint64_t(p.shadows.resolution) * p.shadows.resolution * 4 + 512u * 512u * 8u;
    // The terrain's heights (R32F, a texel a sample) and the undergrowth's cards at most.
    if (p.terrain && !p.terrain->flat()) c.frame_bytes += std::uint64_t(p.terrain->nx()) * p.terrain->nz() * 4;
    if (p.undergrowth.density > 0.0f) {
        const double cards = std::min(double(model::kMaxUndergrowthCards), double(p.undergrowth.density) * 3.14159265 *
                                                                               double(p.undergrowth.distance_m) * p.undergrowth.distance_m);
        c.frame_bytes += std::uint64_t(cards) * sizeof(model::UndergrowthCard);
    }
    c.frame_bytes += cascades * (frame.instances().size() + frame.foliage().size()) * sizeof(std::uint32_t);
    // Trees drawn whole: a record each, and the bakes of their species (8 representatives ×
    // two 512 × 384 RGBA8 atlases, kept by the renderer).
    const std::uint64_t whole = frame.far_trees().size();
    c.frame_bytes += whole * sizeof(model::FarTreeData);
    if (whole) {
        std::uint32_t species_mask = 0;
        for (const auto& f : frame.far_trees()) species_mask |= 1u << std::min(f.meta.x >> 24, 31u);
        c.frame_bytes += std::uint64_t(__builtin_popcount(species_mask)) * model::kRepresentativesPerSpecies * 2 * 512 * 384 * 4;
    }
    const auto& far = frame.far_ranges();
    const auto& coarse = frame.coarse_ranges();
    const auto& near = frame.near_ranges();
    const double level = p.tessellate ? double(p.tess.max_level) : 1.0;
    for (std::size_t e = 0; e < elements.size() && e < far.size(); ++e) {
        const auto& el = elements[e];
        const std::uint64_t full = el.mesh.quads.size() * 2;
        c.primitives += far[e].count * full + coarse[e].count * (el.coarse_triangles.size() / 3);
        c.primitives +=
            p.tessellate ? std::uint64_t(double(near[e].count) * double(el.mesh.quads.size()) * 2.0 * level * level) : near[e].count * full;
    }
    if (p.foliage != scene::FoliageMode::None)
        c.primitives += frame.foliage().size() * (p.foliage == scene::FoliageMode::Geometry ? leaf_triangles : 2u);
    // The shadow pass draws the casters again, once a cascade (untessellated, some coarse:
    // the view's count is an upper bound), and fills every cascade's texels.
    std::uint64_t casters = 0;
    for (std::size_t e = 0; e < elements.size() && e < far.size(); ++e) {
        const auto& el = elements[e];
        casters += (far[e].count + near[e].count) * el.mesh.quads.size() * 2 + coarse[e].count * (el.coarse_triangles.size() / 3);
    }
    if (p.foliage != scene::FoliageMode::None)
        casters += frame.foliage().size() * (p.foliage == scene::FoliageMode::Geometry ? leaf_triangles : 2u);
    c.primitives += cascades * casters;
    c.primitives += whole * 2 * (1 + cascades);
    c.pixels = px * s + cascades * std::uint64_t(p.shadows.resolution) * p.shadows.resolution;
    c.geometry_ms = double(frames) * double(c.primitives) / rates.primitives_per_ms;
    c.fill_ms = double(frames) * double(c.pixels) / rates.pixels_per_ms;
    c.cpu_ms = double(frames) * (double(frame.instances().size()) * rates.pose_ms_per_element +
                                 double(frame.trees()) * rates.select_ms_per_tree + double(px) * rates.encode_ms_per_pixel);
    return c;
}

void admit(const CostEstimate& c, const CostBudget& b, const std::string& device) {
    if (b.device_bytes && c.device_bytes() > b.device_bytes) {
        const bool targets = c.target_bytes >= c.frame_bytes;
        throw OverBudget(targets ? "/image/width" : "/forest/trees",
                         "needs an estimated " + fmt("%.0f", double(c.device_bytes()) / 1048576.0) + " MiB of device memory (" +
                             fmt("%.0f", double(c.target_bytes) / 1048576.0) + " MiB of render targets, " +
                             fmt("%.0f", double(c.frame_bytes) / 1048576.0) + " MiB of instances), over the " +
                             fmt("%.0f", double(b.device_bytes) / 1048576.0) + " MiB a request may use on " + device + ": lower " +
                             (targets ? "/image/width, /image/height or /image/msaa" : "/forest/trees"));
    }
    if (b.work_ms > 0.0 && c.work_ms() > b.work_ms) {
        const bool geometry = c.geometry_ms >= c.fill_ms;
        const std::string field = c.frames > 1 ? "/output/frames" : geometry ? "/forest/trees" : "/image/width";
        throw OverBudget(field, "needs an estimated " + fmt("%.1f", c.work_ms() / 1000.0) + " s of device work (" +
                                    fmt("%.2f", double(c.primitives) / 1e6) + " M primitives and " + fmt("%.2f", double(c.pixels) / 1e6) +
                                    " M pixels a frame, " + std::to_string(c.frames) + (c.frames == 1 ? " frame" : " frames") +
                                    "), over the " + fmt("%.0f", b.work_ms / 1000.0) + " s a request may take on " + device + ": lower " +
                                    (c.frames > 1 ? "/output/frames, " : "") +
                                    (geometry ? "/forest/trees or /quality/tessellation/max_level" : "/image/width and /image/height"));
    }
}

}  // namespace sylva::frame
