#pragma once
// ForestRenderer::Impl: the renderer's resources and its list of passes (forest_renderer.cpp
// builds them, frame_runner.cpp runs a frame, warm_up.cpp warms the pipelines).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "bark_textures.h"
#include "element_meshes.h"
#include "far_tree_bake_pass.h"
#include "far_tree_bakes.h"
#include "foliage_resources.h"
#include "frame_pass.h"
#include "frame_resources.h"
#include "gpu_types.h"
#include "ground_occlusion_pass.h"
#include "layouts.h"
#include "pipelines.h"
#include "render_targets.h"
#include "shadow_pass.h"
#include "sylva/frame/cloud_order.h"
#include "sylva/render/forest_renderer.h"
#include "sylva/vk/query_pool.h"

namespace sylva::render {

struct ForestRenderer::Impl {
    vk::Context& ctx;
    const model::ElementSet& element_set;
    const model::SpeciesLibrary& species_lib;
    const model::Foliage* foliage_assets = nullptr;
    const texture::BarkLibrary* bark_library = nullptr;
    frame::DeviceCaps caps;
    Layouts layouts;
    vk::SamplerCache samplers;
    VkSampler tone_sampler;
    vk::RenderPassCache passes;
    vk::PipelineCache cache;
    ElementMeshes meshes;
    BarkTextures bark;
    FoliageResources foliage;
    FarTreeBakes far_bakes;
    FrameResources frame;
    Pipelines pipelines;
    RenderTargets targets;
    UniformInputs uniforms;
    BakeKey last_bake{};
    bool bake_valid = false;
    StartupStats startup;
    VkSampler shadow_sampler = VK_NULL_HANDLE, ground_sampler = VK_NULL_HANDLE;
    ShadowMap shadow_map;
    GroundOcclusionMap ground_ao;
    // The terrain's heights (R32F, a texel a sample; 1 × 1 of 0 for level ground), the terrain
    // they are of, and the view's ground patches.
    vk::Image terrain_heights;
    std::shared_ptr<const model::Terrain> terrain_shown;
    model::TerrainLod terrain_lod;
    // The undergrowth: its card art (a layer a kind) and the view's cards.
    vk::Image undergrowth_art;
    std::vector<model::UndergrowthCard> undergrowth_cards;
    VkSampler terrain_sampler = VK_NULL_HANDLE;
    vk::Buffer terrain_indices;  // a patch's grid: two triangles a cell, split from (i, k) to (i + 1, k + 1)
    // Uploads the frame's terrain's heights when it is not the one shown (a submission that
    // waits: once a forest).
    void ensure_terrain(const std::shared_ptr<const model::Terrain>& terrain);
    frame::ShadowCascades cascades;
    frame::ShadowCasters casters;
    frame::CloudOrder cloud_order;
    std::array<std::uint32_t, gpu::kMaxSpecies> species_leaf{};  // leaf texture layer per species
    static constexpr std::uint32_t kImpostorBlock = (gpu::kMaxImpostorDirections + 1) * model::kFoliageYawVariants;

    // The frame's passes in the order they run (and are listed in FrameStats::passes).
    static constexpr std::size_t kMaxPasses = vk::TimestampQueries::kMaxCount / 2;
    std::vector<std::unique_ptr<FramePass>> frame_passes;
    FarTreeBakePass* far_pass = nullptr;
    vk::TimestampQueries timestamps;  // a pair a pass (where the device has timestamps)

    Impl(vk::Context& c, const model::ElementSet& elements, const model::SpeciesLibrary& species, const texture::BarkLibrary* lib,
         const model::Foliage* f, const std::filesystem::path& cache_file);
    std::uint32_t assign_leaf_slots(const model::FrameInstances& fi);
    void make_passes();

    // A frame: the passes that make frames of their own (far-tree bakes), then draw().
    frame::RenderedImage render(const model::FrameInstances& fi, const frame::FrameParams& p, frame::FrameStats& stats);
    // The frame's setup and in-frame passes: prepared, recorded into one submission, finished.
    frame::RenderedImage draw(FrameContext& frame, const std::array<bool, kMaxPasses>& own_ran);
    // What every in-frame pass reads of the frame: targets, uploads, uniforms, the bake key.
    void set_up(FrameContext& frame);
    void warm_up(const model::ElementSet& elements);
};

}  // namespace sylva::render
