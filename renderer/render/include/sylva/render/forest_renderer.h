#pragma once
// ForestRenderer: the Vulkan renderer behind frame::Renderer. A facade over the resources,
// the pipelines (warmed at construction, cached in a file) and the list of passes a frame
// runs in order; they live in renderer/render/src/, one file each.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "sylva/frame/renderer.h"
#include "sylva/model/element_set.h"
#include "sylva/model/leaf_cloud.h"
#include "sylva/model/rule_set.h"
#include "sylva/texture/bark_library.h"
#include "sylva/vk/context.h"

namespace sylva::render {

// What constructing a renderer took.
struct StartupStats {
    double build_ms = 0.0;                  // uploads, pipelines and warm-up frames
    double warmup_ms = 0.0;                 // of which the warm-up frames
    std::size_t pipeline_cache_loaded = 0;  // bytes read from the pipeline cache file
    std::size_t pipeline_cache_saved = 0;   // bytes written back after warm-up
};

class ForestRenderer final : public frame::Renderer {
public:
    // Uploads the element meshes, creates and warms every pipeline. Throws VulkanError.
    // `elements` must outlive the renderer (the shadow pass sizes its casters by them).
    // `bark` (may be null: plain species colours; else it must outlive the renderer) is
    // uploaded as one texture array of Wang tiles with mipmaps per configuration; every
    // species' exemplar must be in it. `foliage` (may be null: no leaves drawn; else it
    // must outlive the renderer) is the leaf-cloud mesh and leaf texture. At most
    // SYLVA_MAX_SPECIES (16) species (std::invalid_argument). `pipeline_cache`: the file
    // the pipeline cache is loaded from and saved to (empty: none).
    ForestRenderer(vk::Context& ctx, const model::ElementSet& elements, const model::SpeciesLibrary& species,
                   const texture::BarkLibrary* bark = nullptr, const model::Foliage* foliage = nullptr,
                   const std::filesystem::path& pipeline_cache = {});
    ~ForestRenderer() override;
    ForestRenderer(const ForestRenderer&) = delete;
    ForestRenderer& operator=(const ForestRenderer&) = delete;

    const frame::DeviceCaps& caps() const override;
    const frame::BarkCatalogue& bark() const override;
    std::uint32_t leaf_triangles() const override;
    float cloud_radius() const override;
    const model::Foliage* foliage() const override;
    const texture::BarkLibrary* bark_library() const override;
    // Throws DeviceError (device lost included) or std::invalid_argument for frames over
    // the documented limits.
    frame::RenderedImage render(const model::FrameInstances& frame, const frame::FrameParams& params, frame::FrameStats& stats) override;
    void prepare_bark() override;

    // The impostor texture of one layer (direction × 4 + yaw variant) as baked by the last
    // frame: RGBA half floats (rgb lit colour, a depth offset; 4 where no leaf), for tests.
    std::vector<std::uint16_t> read_impostor(std::uint32_t layer, std::uint32_t& size);
    const StartupStats& startup() const;
    // Makes the renderer own the context it was built on (`ctx` must be that context); it
    // is destroyed after everything made from it.
    void take_ownership(std::unique_ptr<vk::Context> ctx);
    vk::Context& context() { return ctx_; }
    const vk::Context& context() const { return ctx_; }

private:
    struct Impl;
    std::unique_ptr<vk::Context> owned_;
    vk::Context& ctx_;
    std::unique_ptr<Impl> impl_;
};

// The device's caps as the renderer's policy reads them.
frame::DeviceCaps device_caps(const vk::DeviceInfo& info);

// The pipeline cache file of a device under `cache_dir` (one file per device name and
// driver, so devices do not overwrite each other's).
std::filesystem::path pipeline_cache_file(const std::filesystem::path& cache_dir, const vk::DeviceInfo& info);

// A Vulkan renderer over these assets (which must outlive it) on a context of its own for
// RendererOptions::device and validation; its bark is uploaded as frames ask for it. Vulkan
// failures are thrown as DeviceError. `cache_dir` empty: no persisted pipeline cache. The
// one way the CLI, the service and the tests get a renderer.
std::unique_ptr<ForestRenderer> make_forest_renderer(const model::ElementSet& elements, const model::SpeciesLibrary& species,
                                                     const texture::BarkLibrary* bark, const model::Foliage* foliage,
                                                     const std::filesystem::path& cache_dir, const frame::RendererOptions& options);

// A factory of make_forest_renderer's renderers with every bark configuration prepared (the
// service's). `fault_injection` (tests): each renderer is wrapped in a FaultInjection
// decorator and RendererOptions::fail_shader_load is honoured.
frame::RendererFactory vulkan_renderer_factory(const model::ElementSet& elements, const model::SpeciesLibrary& species,
                                               const texture::BarkLibrary* bark, const model::Foliage* foliage,
                                               std::filesystem::path cache_dir, bool fault_injection = false);

}  // namespace sylva::render
