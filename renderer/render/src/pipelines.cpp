// The forest and bake pipelines (see pipelines.h).
#include "pipelines.h"

#include <cstddef>

#include "forest_pass.h"
#include "ground_occlusion_pass.h"
#include "impostor_bake_pass.h"
#include "shaders.h"
#include "tone_map_pass.h"

namespace sylva::render {

namespace {

enum class Vertices { None, Element, Leaf };

void vertex_layout(vk::GraphicsPipelineDesc& d, Vertices kind) {
    if (kind == Vertices::None) return;
    d.vertex_stride = kind == Vertices::Leaf ? std::uint32_t(sizeof(gpu::LeafVertex)) : std::uint32_t(sizeof(gpu::Vertex));
    d.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(gpu::Vertex, position)},
                    {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(gpu::Vertex, normal)},
                    {2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(gpu::Vertex, uv)}};
    if (kind == Vertices::Element) {
        d.attributes.push_back({3, 0, VK_FORMAT_R16G16B16A16_UINT, offsetof(gpu::Vertex, joints)});
        d.attributes.push_back({4, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(gpu::Vertex, weights)});
    }
    // Element quads are wound counter-clockwise seen from outside; the projection flips y
    // for Vulkan, which keeps that winding counter-clockwise on screen. Leaves: both sides.
    d.cull = kind == Vertices::Element ? VK_CULL_MODE_BACK_BIT : VK_CULL_MODE_NONE;
}

#define SYLVA_CODE(symbol) \
    vk::ShaderCode { symbol, symbol##_size }
// A forest fragment shader's four variants, in Pipelines::forest's order of kinds: colour,
// aux, ground truth, tone-mapped (renderer/render/CMakeLists.txt compiles them).
#define SYLVA_FRAGMENTS(symbol) \
    { SYLVA_CODE(symbol), SYLVA_CODE(symbol##Aux), SYLVA_CODE(symbol##Gt), SYLVA_CODE(symbol##Tone) }

// A pass that covers its target without depth (the tone map, the ground occlusion map):
// no vertex input, no depth test, written or multiplied in.
vk::Unique<VkPipeline> target_pipeline(const vk::Context& ctx, const vk::PipelineCache* cache, const char* name, vk::ShaderCode vs,
                                       vk::ShaderCode fs, VkPipelineLayout layout, VkRenderPass pass, bool multiply) {
    vk::GraphicsPipelineDesc d;
    d.name = name;
    d.vertex = vs;
    d.fragment = fs;
    d.layout = layout;
    d.pass = pass;
    d.depth_write = false;
    d.depth_test = false;
    d.multiply_blend = multiply;
    return vk::create_graphics_pipeline(ctx, cache, d);
}

}  // namespace

Pipelines::Pipelines(const vk::Context& ctx, const vk::PipelineCache* cache, vk::RenderPassCache& passes, VkPipelineLayout layout,
                     VkPipelineLayout tone_layout, bool tessellation, bool foliage)
    : ctx_(ctx), cache_(cache), passes_(passes), layout_(layout), tessellation_(tessellation), foliage_(foliage) {
    tone_pass_ = passes.request(ToneMapPass::attachments(), "tone map");
    tone_ = target_pipeline(ctx, cache, "tone map", SYLVA_CODE(kToneVert), SYLVA_CODE(kToneFrag), tone_layout, tone_pass_, false);
    // Shadow casters: depth only, both faces (element tubes are open where they join),
    // slope-biased so a surface does not shadow itself.
    shadow_pass_ = passes.request(ShadowPass::attachments(), "shadow");
    auto shadow_pipeline = [&](const char* name, vk::ShaderCode vs, vk::ShaderCode fs, Vertices kind, bool biased) {
        vk::GraphicsPipelineDesc d;
        d.name = name;
        d.vertex = vs;
        d.fragment = fs;
        vertex_layout(d, kind);
        d.cull = VK_CULL_MODE_NONE;
        d.colour_attachments = 0;
        if (biased) {
            d.depth_bias_constant = 4.0f;
            d.depth_bias_slope = 2.0f;
        }
        d.layout = layout;
        d.pass = shadow_pass_;
        return vk::create_graphics_pipeline(ctx, cache, d);
    };
    shadow_branch_ = shadow_pipeline("shadow branches", SYLVA_CODE(kBranchShadowVert), {}, Vertices::Element, true);
    shadow_.branch = shadow_branch_.get();
    shadow_far_tree_ =
        shadow_pipeline("shadow far trees", SYLVA_CODE(kFarTreeShadowVert), SYLVA_CODE(kFarTreeShadowFrag), Vertices::None, true);
    shadow_.far_tree = shadow_far_tree_.get();
    ground_occlusion_pass_ = passes.request(GroundOcclusionPass::attachments(), "ground occlusion");
    ground_occlusion_ = target_pipeline(ctx, cache, "ground occlusion", SYLVA_CODE(kGroundOcclusionVert), SYLVA_CODE(kGroundOcclusionFrag),
                                        layout, ground_occlusion_pass_, true);
    if (!foliage) return;
    // Impostors write their depth in the fragment stage (no rasterizer bias: the shader
    // pushes it back itself).
    shadow_impostor_ =
        shadow_pipeline("shadow impostors", SYLVA_CODE(kImpostorShadowVert), SYLVA_CODE(kImpostorShadowFrag), Vertices::None, false);
    shadow_leaves_ = shadow_pipeline("shadow leaves", SYLVA_CODE(kLeavesShadowVert), SYLVA_CODE(kLeavesShadowFrag), Vertices::Leaf, true);
    shadow_.impostor = shadow_impostor_.get();
    shadow_.leaves = shadow_leaves_.get();
    bake_pass_ = passes.request(ImpostorBakePass::attachments(), "impostor bake");
    vk::GraphicsPipelineDesc d;
    d.name = "impostor bake";
    d.vertex = SYLVA_CODE(kLeavesBakeVert);
    d.fragment = SYLVA_CODE(kLeavesBakeFrag);
    vertex_layout(d, Vertices::Leaf);
    d.layout = layout;
    d.pass = bake_pass_;
    bake_ = vk::create_graphics_pipeline(ctx, cache, d);
}

const ForestPipelines& Pipelines::forest(gpu::Config c) {
    auto it = forest_.find(c);
    if (it != forest_.end()) return it->second;
    ForestPipelines p;
    p.pass = passes_.request(ForestPass::attachments(c), "forest");
    // Four kinds of frame: colour only; with the aux outputs (distance, tree id); the
    // ground-truth frames, which add the normal, the motion (the vertex stages carry the
    // previous pose) and the per-tree coverage; and colour only, tone-mapped by the
    // fragments themselves into the 8-bit target (Config::tone: the colour kind's vertex
    // stages, the fragment stages with SYLVA_TONE).
    const int kind = c.gt ? 2 : c.aux ? 1 : c.tone ? 3 : 0;
    struct Stages {
        vk::ShaderCode vs[3], fs[4];
    };
    auto make = [&](const char* name, const Stages& st, Vertices vertices, bool depth_write, bool tessellated = false) {
        vk::GraphicsPipelineDesc d;
        d.name = name;
        d.vertex = st.vs[kind == 3 ? 0 : kind];
        d.fragment = st.fs[kind];
        if (tessellated) {
            d.tess_control = c.gt ? SYLVA_CODE(kBranchTescGt) : SYLVA_CODE(kBranchTesc);
            d.tess_evaluation = c.gt ? SYLVA_CODE(kBranchTeseGt) : SYLVA_CODE(kBranchTese);
        }
        vertex_layout(d, vertices);
        d.samples = c.samples;
        // Without depth writes: the background (the sky, at the far plane), drawn last and
        // shaded only where nothing else is.
        d.depth_write = depth_write;
        d.colour_attachments = c.colour_attachments();
        d.specialization = {c.fisheye ? 1u : 0u};  // SYLVA_SPEC_FISHEYE
        d.layout = layout_;
        d.pass = p.pass;
        return vk::create_graphics_pipeline(ctx_, cache_, d);
    };
    const auto sky_vs = SYLVA_CODE(kSkyVert), ground_vs = SYLVA_CODE(kGroundVert);
    p.sky = make("sky", {{sky_vs, sky_vs, sky_vs}, SYLVA_FRAGMENTS(kSkyFrag)}, Vertices::None, false);
    p.ground = make("ground", {{ground_vs, ground_vs, ground_vs}, SYLVA_FRAGMENTS(kGroundFrag)}, Vertices::None, true);
    const auto under_vs = SYLVA_CODE(kUndergrowthVert);
    p.undergrowth = make("undergrowth", {{under_vs, under_vs, under_vs}, SYLVA_FRAGMENTS(kUndergrowthFrag)}, Vertices::None, true);
    const Stages branch{{SYLVA_CODE(kBranchVert), SYLVA_CODE(kBranchVert), SYLVA_CODE(kBranchVertGt)}, SYLVA_FRAGMENTS(kBranchFrag)};
    p.branch = make("branches", branch, Vertices::Element, true);
    if (tessellation_) {
        const Stages tess{{SYLVA_CODE(kBranchTessVert), SYLVA_CODE(kBranchTessVert), SYLVA_CODE(kBranchTessVertGt)},
                          {branch.fs[0], branch.fs[1], branch.fs[2], branch.fs[3]}};
        p.branch_tess = make("branches tessellated", tess, Vertices::Element, true, true);
    }
    const auto far_vs = SYLVA_CODE(kFarTreeVert);
    p.far_tree = make("far trees", {{far_vs, far_vs, far_vs}, SYLVA_FRAGMENTS(kFarTreeFrag)}, Vertices::None, true);
    p.far_tree_flat = make("far trees, flat", {{far_vs, far_vs, far_vs}, SYLVA_FRAGMENTS(kFarTreeFlatFrag)}, Vertices::None, true);
    if (foliage_) {
        p.leaves =
            make("leaves", {{SYLVA_CODE(kLeavesVert), SYLVA_CODE(kLeavesVert), SYLVA_CODE(kLeavesVertGt)}, SYLVA_FRAGMENTS(kLeavesFrag)},
                 Vertices::Leaf, true);
        p.impostor =
            make("impostors",
                 {{SYLVA_CODE(kImpostorVert), SYLVA_CODE(kImpostorVert), SYLVA_CODE(kImpostorVertGt)}, SYLVA_FRAGMENTS(kImpostorFrag)},
                 Vertices::None, true);
        p.impostor_flat =
            make("impostors, flat",
                 {{SYLVA_CODE(kImpostorVert), SYLVA_CODE(kImpostorVert), SYLVA_CODE(kImpostorVertGt)}, SYLVA_FRAGMENTS(kImpostorFlatFrag)},
                 Vertices::None, true);
    }
    return forest_.emplace(c, std::move(p)).first->second;
}

}  // namespace sylva::render
