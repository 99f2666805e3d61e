// ForestRenderer: builds the resources, pipelines and the list of passes (each frame runs
// them in order: frame_runner.cpp); Vulkan errors leave here as frame::DeviceError.
#include "sylva/render/forest_renderer.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>

#include "fault_injecting_renderer.h"
#include "forest_pass.h"
#include "forest_renderer_impl.h"
#include "impostor_bake_pass.h"
#include "readback_pass.h"
#include "sylva/texture/mip_chain.h"
#include "sylva/texture/undergrowth_cards.h"
#include "sylva/vk/upload.h"
#include "tone_map_pass.h"

namespace sylva::render {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

frame::DeviceErrorKind kind_of(VkResult r) {
    switch (r) {
        case VK_ERROR_DEVICE_LOST: return frame::DeviceErrorKind::DeviceLost;
        case VK_ERROR_OUT_OF_DEVICE_MEMORY: return frame::DeviceErrorKind::OutOfDeviceMemory;
        case VK_ERROR_OUT_OF_HOST_MEMORY: return frame::DeviceErrorKind::OutOfHostMemory;
        default: return frame::DeviceErrorKind::Other;
    }
}

// Runs `f`, turning a Vulkan failure into the interface's DeviceError.
template <class F>
auto translating(F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const vk::VulkanError& e) {
        throw frame::DeviceError(kind_of(e.result()), e.what());
    }
}

}  // namespace

namespace {

// What the renderer cannot do without: gl_ClipDistance, which every view's vertex stages
// write (a fisheye's back hemisphere).
const vk::DeviceInfo& required_features(const vk::DeviceInfo& info) {
    if (!info.clip_distance)
        throw std::runtime_error("Vulkan device '" + info.name + "' lacks shaderClipDistance, which the renderer needs");
    return info;
}

}  // namespace

frame::DeviceCaps device_caps(const vk::DeviceInfo& info) {
    frame::DeviceCaps c;
    c.name = info.name;
    c.driver = info.driver;
    c.type = info.type;
    c.is_cpu = info.is_cpu;
    c.tessellation = info.tessellation;
    c.max_tessellation_level = info.tessellation ? info.limits.maxTessellationGenerationLevel : 1u;
    c.pipeline_statistics = info.pipeline_statistics;
    c.timestamps = info.limits.timestampComputeAndGraphics;
    c.anisotropy = info.anisotropy;
    c.max_anisotropy = info.limits.maxSamplerAnisotropy;
    c.heap_bytes = info.heap_bytes;
    c.max_image_side = info.limits.maxImageDimension2D;
    return c;
}

// Depth comparison with bilinear filtering (2×2 PCF in one lookup) where the device
// filters the shadow format linearly, else nearest.
vk::SamplerDesc shadow_sampler_desc(const vk::Context& ctx) {
    const bool linear = (ctx.optimal_tiling_features(gpu::kShadowFormat) & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT) != 0;
    vk::SamplerDesc d{linear, false, 0.0f};
    d.compare = true;
    return d;
}

ForestRenderer::Impl::Impl(vk::Context& c, const model::ElementSet& elements, const model::SpeciesLibrary& species,
                           const texture::BarkLibrary* lib, const model::Foliage* f, const std::filesystem::path& cache_file)
    : ctx(c),
      element_set(elements),
      species_lib(species),
      foliage_assets(f),
      bark_library(lib),
      caps(device_caps(required_features(c.info()))),
      layouts(c),
      samplers(c),
      tone_sampler(samplers.request({false, false, 0.0f}, "tone map input")),
      passes(c),
      cache(c, cache_file),
      meshes(c, elements),
      bark(c, samplers, layouts.bark.get(), lib, species),
      foliage(c, samplers, layouts.foliage.get(), f),
      far_bakes(c, samplers),
      frame(c, layouts.frame.get(), meshes.quads),
      pipelines(c, &cache, passes, layouts.pipeline.get(), layouts.tone_pipeline.get(), c.info().tessellation, !foliage.empty()) {
    shadow_sampler = samplers.request(shadow_sampler_desc(c), "shadow sampler");
    ground_sampler = samplers.request({true, false, 0.0f}, "ground occlusion sampler");
    shadow_map.ensure(c, 1, 1, pipelines.shadow_pass());
    ground_ao.create(c, pipelines.ground_occlusion_pass());
    frame.bind_maps(shadow_map.image.view(), shadow_sampler, ground_ao.image.view(), ground_sampler);
    terrain_sampler = samplers.request({false, false, 0.0f}, "terrain heights");
    ensure_terrain(nullptr);
    {
        constexpr std::uint32_t n = SYLVA_TERRAIN_PATCH_CELLS;
        std::vector<std::uint32_t> idx;
        const std::uint32_t corners[6][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}};
        for (std::uint32_t k = 0; k < n; ++k)
            for (std::uint32_t i = 0; i < n; ++i)
                for (const auto& corner : corners) idx.push_back((k + corner[1]) * (n + 1) + i + corner[0]);
        terrain_indices = std::move(vk::upload_buffers(
            c, {{idx.data(), idx.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT, "terrain patch indices"}})[0]);
    }
    {
        // The undergrowth's card art, with its mips.
        constexpr std::uint32_t kArt = 128;
        const auto art = texture::undergrowth_cards(kArt);
        const auto chain = texture::srgb_mip_chain(art.data(), kArt, model::kUndergrowthKinds);
        vk::ImageDesc d;
        d.format = VK_FORMAT_R8G8B8A8_SRGB;
        d.width = kArt;
        d.height = kArt;
        d.mips = texture::mip_levels(kArt);
        d.layers = model::kUndergrowthKinds;
        d.array = true;
        d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
        d.name = "undergrowth art";
        undergrowth_art = vk::Image(c, d);
        vk::upload_image(c, undergrowth_art, chain.data(), chain.size(), 4);
        frame.bind_undergrowth_art(undergrowth_art.view(), samplers.request({}, "undergrowth art"));
    }
    frame.bind_far(far_bakes.entries(), far_bakes.albedo_view(), far_bakes.surface_view(), far_bakes.sampler());
    startup.pipeline_cache_loaded = cache.loaded_bytes();
    if (species.species().size() > gpu::kMaxSpecies)
        throw std::invalid_argument("the renderer draws at most " + std::to_string(gpu::kMaxSpecies) + " species; the library has " +
                                    std::to_string(species.species().size()));
    for (std::size_t i = 0; i < species.species().size(); ++i) {
        uniforms.bark_tint[i] = glm::vec4(species.species()[i].bark_colour, 0.0f);
        uniforms.leaf_colour[i] = glm::vec4(species.species()[i].leaf_colour, 0.0f);
        if (species.species()[i].needle_litter) uniforms.needle_species |= 1u << i;
        for (const auto season : {model::Season::Spring, model::Season::Summer, model::Season::Autumn, model::Season::Winter})
            uniforms.season_leaf[static_cast<std::size_t>(season)][i] = species.species()[i].leaf_colour_in(season);
        int leaf = 0;
        if (f && !f->leaf_names.empty()) {
            leaf = f->find(species.species()[i].leaf);
            if (leaf < 0)
                throw std::invalid_argument("species '" + species.species()[i].name + "' names leaf texture '" + species.species()[i].leaf +
                                            "', which is not loaded");
        }
        species_leaf[i] = static_cast<std::uint32_t>(leaf);
    }
    uniforms.species_exemplar = &bark.species_exemplar();
    uniforms.cloud_radius = foliage.cloud_radius;
    if (!foliage.empty()) foliage.ensure_impostors(128, kImpostorBlock, pipelines.bake_pass());
    make_passes();
}

void ForestRenderer::Impl::ensure_terrain(const std::shared_ptr<const model::Terrain>& terrain) {
    if (terrain_heights.get() && terrain == terrain_shown) return;
    if (terrain_heights.get() && terrain && terrain_shown && terrain->flat() && terrain_shown->flat()) return;
    const bool flat = !terrain || terrain->flat();
    const std::uint32_t nx = flat ? 1u : terrain->nx(), nz = flat ? 1u : terrain->nz();
    vk::ImageDesc d;
    d.format = VK_FORMAT_R32_SFLOAT;
    d.width = nx;
    d.height = nz;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    d.name = "terrain heights";
    terrain_heights = vk::Image(ctx, d);
    const float zero = 0.0f;
    const auto* texels =
        flat ? reinterpret_cast<const std::uint8_t*>(&zero) : reinterpret_cast<const std::uint8_t*>(terrain->heights().data());
    vk::upload_image(ctx, terrain_heights, texels, std::size_t(nx) * nz * sizeof(float), sizeof(float));
    frame.bind_terrain(terrain_heights.view(), terrain_sampler);
    terrain_shown = terrain;
}

// The leaf kinds this frame's clouds wear, each a slot of kImpostorBlock impostor layers;
// species i's leaf colour carries its texture layer + 256 × its slot in w.
std::uint32_t ForestRenderer::Impl::assign_leaf_slots(const model::FrameInstances& fi) {
    std::array<bool, gpu::kMaxSpecies> present{};
    for (const auto& c : fi.foliage()) present[std::min<std::size_t>(c.tree_species >> 24, gpu::kMaxSpecies - 1)] = true;
    std::uint32_t slots = 0;
    for (std::size_t i = 0; i < gpu::kMaxSpecies; ++i) {
        std::uint32_t slot = 0;
        if (present[i]) {
            while (slot < slots && uniforms.slot_leaf[slot] != species_leaf[i]) ++slot;
            if (slot == slots) {
                if (slots == kMaxLeafSlots)
                    throw std::invalid_argument("a frame draws at most " + std::to_string(kMaxLeafSlots) + " leaf kinds");
                uniforms.slot_leaf[slots++] = species_leaf[i];
            }
        }
        uniforms.leaf_colour[i].w = static_cast<float>(species_leaf[i] + 256u * slot);
    }
    uniforms.slots = std::max(slots, 1u);
    return uniforms.slots;
}

// The frame's passes in the order they run, each reading only what an earlier one writes.
void ForestRenderer::Impl::make_passes() {
    auto bake_frame = [this](const model::FrameInstances& fi, const frame::FrameParams& p, frame::FrameStats& s) {
        frame::check_frame_limits(fi, p, bark.configs());
        FrameContext f{fi, p, s};
        return draw(f, {});
    };
    auto far = std::make_unique<FarTreeBakePass>(far_bakes, frame, element_set, species_lib, bake_frame);
    far_pass = far.get();
    frame_passes.push_back(std::move(far));
    frame_passes.push_back(std::make_unique<ImpostorBakePass>(pipelines, foliage, kImpostorBlock));
    frame_passes.push_back(std::make_unique<ShadowPass>(pipelines, shadow_map, casters, meshes, foliage));
    frame_passes.push_back(std::make_unique<GroundOcclusionPass>(pipelines, ground_ao));
    frame_passes.push_back(std::make_unique<ForestPass>(ctx, targets, meshes, foliage));
    frame_passes.push_back(std::make_unique<ToneMapPass>(pipelines, layouts.tone_pipeline.get(), targets));
    frame_passes.push_back(std::make_unique<ReadbackPass>(targets, frame));
    if (frame_passes.size() > kMaxPasses) throw std::logic_error("more passes than the frame's timestamps hold");
    std::uint32_t written = 0, timed = 0;
    for (const auto& pass : frame_passes) {
        if (pass->reads() & ~written) throw std::logic_error(std::string("pass ") + pass->name() + " reads what no earlier pass writes");
        written |= pass->writes();
        if (pass->kind() == FramePass::Kind::InFrame) timed += 2;
    }
    if (ctx.info().limits.timestampComputeAndGraphics) timestamps = vk::TimestampQueries(ctx, timed, "pass timestamps");
}

ForestRenderer::ForestRenderer(vk::Context& ctx, const model::ElementSet& elements, const model::SpeciesLibrary& species,
                               const texture::BarkLibrary* bark, const model::Foliage* foliage, const std::filesystem::path& pipeline_cache)
    : ctx_(ctx) {
    const auto t0 = Clock::now();
    translating([&] {
        impl_ = std::make_unique<Impl>(ctx, elements, species, bark, foliage, pipeline_cache);
        const auto t1 = Clock::now();
        impl_->warm_up(elements);
        impl_->startup.warmup_ms = ms_since(t1);
        impl_->startup.pipeline_cache_saved = impl_->cache.save();
    });
    impl_->startup.build_ms = ms_since(t0);
}

ForestRenderer::~ForestRenderer() = default;

void ForestRenderer::take_ownership(std::unique_ptr<vk::Context> ctx) {
    if (ctx.get() != &ctx_) throw std::invalid_argument("take_ownership: not the renderer's context");
    owned_ = std::move(ctx);
}

const frame::DeviceCaps& ForestRenderer::caps() const { return impl_->caps; }
const frame::BarkCatalogue& ForestRenderer::bark() const { return impl_->bark.catalogue(); }
std::uint32_t ForestRenderer::leaf_triangles() const { return impl_->foliage.index_count / 3; }
float ForestRenderer::cloud_radius() const { return impl_->foliage.cloud_radius; }
const model::Foliage* ForestRenderer::foliage() const { return impl_->foliage_assets; }
const texture::BarkLibrary* ForestRenderer::bark_library() const { return impl_->bark_library; }
const StartupStats& ForestRenderer::startup() const { return impl_->startup; }

frame::RenderedImage ForestRenderer::render(const model::FrameInstances& frame, const frame::FrameParams& params,
                                            frame::FrameStats& stats) {
    return translating([&] { return impl_->render(frame, params, stats); });
}

void ForestRenderer::prepare_bark() {
    translating([&] { impl_->bark.prepare_all(); });
}

std::vector<std::uint16_t> ForestRenderer::read_impostor(std::uint32_t layer, std::uint32_t& size) {
    const FoliageResources& f = impl_->foliage;
    size = f.impostor_size;
    if (!f.impostors.get() || layer >= f.impostor_layers) throw std::invalid_argument("no such impostor layer");
    const auto bytes = translating([&] { return vk::read_layer(ctx_, f.impostors, layer, 8); });
    std::vector<std::uint16_t> out(bytes.size() / 2);
    std::memcpy(out.data(), bytes.data(), bytes.size());
    return out;
}

std::filesystem::path pipeline_cache_file(const std::filesystem::path& cache_dir, const vk::DeviceInfo& info) {
    std::string key = info.name + "-" + info.driver;
    for (char& c : key)
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-')) c = '_';
    if (key.size() > 120) key.resize(120);
    return cache_dir / "pipelines" / (key + ".bin");
}

std::unique_ptr<ForestRenderer> make_forest_renderer(const model::ElementSet& elements, const model::SpeciesLibrary& species,
                                                     const texture::BarkLibrary* bark, const model::Foliage* foliage,
                                                     const std::filesystem::path& cache_dir, const frame::RendererOptions& o) {
    std::unique_ptr<vk::Context> ctx;
    try {
        ctx = vk::Context::create({o.device, o.validation});
        // The renderer about to be built loads its shaders: the first module fails.
        if (o.fail_shader_load) ctx->inject_fault(vk::FaultCall::CreateShaderModule, VK_ERROR_INVALID_SHADER_NV);
        const auto file = cache_dir.empty() ? std::filesystem::path{} : pipeline_cache_file(cache_dir, ctx->info());
        auto renderer = std::make_unique<ForestRenderer>(*ctx, elements, species, bark, foliage, file);
        renderer->take_ownership(std::move(ctx));
        return renderer;
    } catch (const vk::VulkanError& e) {
        throw frame::DeviceError(kind_of(e.result()), std::string(e.what()) + (ctx && ctx->faults_fired() > 0 ? " [injected fault]" : ""));
    } catch (const frame::DeviceError& e) {
        throw frame::DeviceError(e.kind(), std::string(e.what()) + (ctx && ctx->faults_fired() > 0 ? " [injected fault]" : ""));
    }
}

frame::RendererFactory vulkan_renderer_factory(const model::ElementSet& elements, const model::SpeciesLibrary& species,
                                               const texture::BarkLibrary* bark, const model::Foliage* foliage,
                                               std::filesystem::path cache_dir, bool fault_injection) {
    return [&elements, &species, bark, foliage, cache_dir,
            fault_injection](const frame::RendererOptions& o) -> std::unique_ptr<frame::Renderer> {
        frame::RendererOptions options = o;
        options.fail_shader_load = fault_injection && o.fail_shader_load;
        auto renderer = make_forest_renderer(elements, species, bark, foliage, cache_dir, options);
        renderer->prepare_bark();
        if (!fault_injection) return renderer;
        return std::make_unique<FaultInjectingRenderer>(std::move(renderer));
    };
}

}  // namespace sylva::render
