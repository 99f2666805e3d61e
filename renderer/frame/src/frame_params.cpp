// A scene's frame parameters over the device's defaults (frame_params, resolve_bark), the
// level-of-detail view of a frame, and the limits every renderer checks a frame against.
#include "sylva/frame/frame_params.h"

#include "sylva/model/prng.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sylva/model/far_trees.h"

namespace sylva::frame {

model::LodView lod_view(const FrameParams& p) {
    model::LodView v;
    v.camera = p.camera.position;
    v.lod_distance = p.tessellate ? p.tess.lod_distance : 0.0f;
    // Perspective: pixels per unit of tan(angle); orthographic: the same formula gives
    // pixels per metre, at the one distance 1; fisheye: pixels per radian.
    const scene::Lens& lens = p.camera.lens;
    v.focal_px = lens.projection == scene::Projection::Fisheye ? lens.focal_px() : 0.5f * float(p.height) * std::abs(p.camera.proj[1][1]);
    v.ortho_distance = lens.projection == scene::Projection::Orthographic ? 1.0f : 0.0f;
    v.coarse_px = p.lod.coarse_px;
    v.cull_px = p.lod.cull_px;
    v.frustum = p.lod.frustum;
    v.tree_px = p.lod.tree_px;
    v.tree_band = p.lod.tree_band;
    scene::view_planes(lens, p.camera.proj, p.camera.view, v.planes);
    return v;
}

void check_frame_limits(const model::FrameInstances& frame, const FrameParams& p, std::size_t bark_configs) {
    if (p.width == 0 || p.height == 0 || p.width > kMaxImageSide || p.height > kMaxImageSide)
        throw std::invalid_argument("image size must be 1 to " + std::to_string(kMaxImageSide) + " pixels a side");
    if (p.msaa != 1 && p.msaa != 4) throw std::invalid_argument("msaa must be 1 or 4");
    const ShadowSettings& s = p.shadows;
    if (s.enabled && (s.cascades < 1 || s.cascades > kMaxShadowCascades || s.resolution < kMinShadowResolution ||
                      s.resolution > kMaxShadowResolution || !(s.softness >= 0.0f && s.softness <= kMaxShadowSoftness)))
        throw std::invalid_argument("shadows: 1 to " + std::to_string(kMaxShadowCascades) + " cascades of " +
                                    std::to_string(kMinShadowResolution) + " to " + std::to_string(kMaxShadowResolution) +
                                    " texels, softness 0 to 8");
    if (p.bark_config < 0 || std::size_t(p.bark_config) >= bark_configs)
        throw std::invalid_argument("bark configuration " + std::to_string(p.bark_config) + " is not loaded");
    const auto& inst = frame.instances();
    const auto& pal = frame.palette();
    if (inst.size() > kMaxInstancesPerFrame || pal.size() > kMaxJointsPerFrame)
        throw std::invalid_argument("the frame has " + std::to_string(inst.size()) + " element instances and " +
                                    std::to_string(pal.size()) + " joints, more than the " + std::to_string(kMaxInstancesPerFrame) +
                                    " and " + std::to_string(kMaxJointsPerFrame) + " one frame can hold");
}

void resolve_bark(const BarkCatalogue& cat, const scene::SceneSpec::Bark& bark, FrameParams& p) {
    p.bark_config = 0;
    p.bark_exemplar = -1;
    if (!bark.exemplar.empty()) {
        const auto it = std::find(cat.exemplars.begin(), cat.exemplars.end(), bark.exemplar);
        if (it == cat.exemplars.end()) {
            std::string known;
            for (const auto& n : cat.exemplars) known += (known.empty() ? "" : ", ") + n;
            throw scene::SceneError("/bark/exemplar",
                                    "unknown bark exemplar '" + bark.exemplar + "' (loaded: " + (known.empty() ? "none" : known) + ")");
        }
        p.bark_exemplar = static_cast<int>(it - cat.exemplars.begin());
    }
    if (bark.tile_size == 0 && bark.edge_colours == 0) return;
    if (cat.configs.empty()) throw scene::SceneError(bark.tile_size ? "/bark/tile_size" : "/bark/edge_colors", "no bark tiles are loaded");
    const int size = bark.tile_size ? bark.tile_size : cat.configs[0].tile_size;
    const int colours = bark.edge_colours ? bark.edge_colours : cat.configs[0].colours;
    for (std::size_t i = 0; i < cat.configs.size(); ++i)
        if (cat.configs[i].tile_size == size && cat.configs[i].colours == colours) {
            p.bark_config = static_cast<int>(i);
            return;
        }
    std::string known;
    for (const auto& c : cat.configs)
        known += (known.empty() ? "" : ", ") + std::to_string(c.tile_size) + " px × " + std::to_string(c.colours);
    throw scene::SceneError(bark.tile_size ? "/bark/tile_size" : "/bark/edge_colors",
                            "no bark tiles of " + std::to_string(size) + " px with " + std::to_string(colours) +
                                " edge colours are loaded (loaded: " + known + ")");
}

Readback read_everything(const scene::SceneSpec& spec) {
    Readback r;
    r.ground_truth = spec.format == scene::OutputFormat::Tar || (spec.channels & (scene::kNormal | scene::kMotion));
    r.tree_boxes = spec.format == scene::OutputFormat::Tar;
    r.rasters = spec.lidar && spec.format == scene::OutputFormat::Tar;
    r.model = spec.format == scene::OutputFormat::Glb;
    return r;
}

FrameParams frame_params(const DeviceProfile& device, const scene::SceneSpec& spec, const Readback& readback) {
    const DeviceCaps& caps = device.caps;
    FrameParams p;
    p.light = spec.light;
    p.width = spec.image.width;
    p.height = spec.image.height;
    p.msaa = spec.image.msaa;
    p.batching = spec.batching;
    p.far_m = spec.camera.far_m;
    // Tessellation: the device's defaults, overridden field by field by the scene.
    p.tess = default_tessellation(caps);
    const auto& st = spec.tessellation;
    if (st.max_level >= 0.0f) {
        const std::uint32_t limit = caps.tessellation ? caps.max_tessellation_level : 1u;
        if (st.max_level > static_cast<float>(limit))
            throw scene::SceneError("/quality/tessellation/max_level", "must be at most " + std::to_string(limit) + " on " + caps.name +
                                                                           ", got " + std::to_string(st.max_level));
        p.tess.max_level = st.max_level;
    }
    p.tess.alpha = st.alpha;
    if (st.full_detail_distance >= 0.0f) p.tess.full_detail_distance = st.full_detail_distance;
    if (st.half_distance >= 0.0f) p.tess.half_distance = st.half_distance;
    if (st.lod_distance >= 0.0f) p.tess.lod_distance = st.lod_distance;
    p.tessellate = p.tess.max_level > 1.0f;
    p.lod = default_lod(caps);
    if (spec.lod.coarse_px >= 0.0f) p.lod.coarse_px = spec.lod.coarse_px;
    // Bare crowns (winter's, or any without foliage) are their twigs (in leaf, the clouds
    // hide them): the device's default culls a quarter as thick.
    if (spec.forest.season == scene::Season::Winter || spec.foliage == scene::FoliageMode::None) p.lod.cull_px *= 0.25f;
    if (spec.lod.cull_px >= 0.0f) p.lod.cull_px = spec.lod.cull_px;
    p.lod.frustum = spec.lod.frustum_cull;
    // The device's switch applies to forests of representatives; a forest of unique trees
    // (up to model::kUniqueTreeLimit) is drawn by its elements unless the scene asks.
    if (spec.lod.tree_px >= 0.0f) p.lod.tree_px = spec.lod.tree_px;
    else if (spec.forest.trees <= model::kUniqueTreeLimit) p.lod.tree_px = 0.0f;
    p.lod.tree_band = spec.lod.tree_band;
    resolve_bark(device.bark, spec.bark, p);
    p.foliage = spec.foliage;
    p.season = spec.forest.season;
    // Orthographic views look along one direction everywhere: the impostors' one.
    bool all_orthographic = true;
    for (const auto& c : spec.cameras) all_orthographic = all_orthographic && c.projection == scene::Projection::Orthographic;
    if (all_orthographic) p.impostor_directions = 1;
    p.shadows = default_shadows(caps);
    p.shadows.enabled = spec.shadows.enabled && spec.light.sky != scene::Sky::Overcast;  // an overcast sky has no sun
    if (spec.shadows.cascades > 0) p.shadows.cascades = static_cast<std::uint32_t>(spec.shadows.cascades);
    if (spec.shadows.resolution > 0) {
        if (caps.max_image_side > 0 && std::uint32_t(spec.shadows.resolution) > caps.max_image_side)
            throw scene::SceneError("/quality/shadows/resolution", "must be at most " + std::to_string(caps.max_image_side) + " on " +
                                                                       caps.name + ", got " + std::to_string(spec.shadows.resolution));
        p.shadows.resolution = static_cast<std::uint32_t>(spec.shadows.resolution);
    }
    if (spec.shadows.softness >= 0.0f) p.shadows.softness = spec.shadows.softness;
    p.ambient_occlusion = spec.ambient_occlusion;
    p.forest_floor = spec.forest_floor;
    p.undergrowth = {spec.undergrowth.density, spec.undergrowth.distance_m, model::derive_seed(spec.seed, 0x756e646572ull)};  // "under"
    p.wind = {spec.wind.direction, spec.wind.strength, spec.wind.gustiness, spec.wind.turbulence};
    p.time = spec.time;
    p.previous_time = spec.time - 1.0f / spec.fps;
    p.aux = readback.aux;
    p.linear = readback.linear || readback.aux;
    p.colour8 = readback.colour8;
    p.ground_truth = readback.ground_truth;
    p.exposure = spec.image.exposure;
    return p;
}

}  // namespace sylva::frame
